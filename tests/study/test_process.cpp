// Unit tests of the child-process helper (study/Process.hpp) and the CSV reader
// (study/Csv.hpp) shared by `dlmfd study` and bench_stability.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "study/Csv.hpp"
#include "study/Process.hpp"
#include "tests/TempDir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace dlm::study;

class Files : public dlm::test::TempDirTest {
 protected:
  Files() : TempDirTest("process") {}
  std::string slurp(const std::string& name) const {
    std::ifstream in(dir_ / name);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
};

TEST_F(Files, ChildExitCodeOutputFilesAndEnvironment) {
  ChildSpec spec;
  spec.argv = {"sh", "-c", "echo out $DLMFD_A $DLMFD_B; echo err >&2; exit 3"};
  spec.search_path = true;
  setenv("DLMFD_B", "mine", 1);
  spec.environment = environment_with({{"DLMFD_A", "set"}}, {{"DLMFD_B", "default"}});
  spec.stdout_file = (dir_ / "out.txt").string();
  spec.stderr_file = (dir_ / "err.txt").string();
  const ChildExit e = wait_child(spawn(spec));
  unsetenv("DLMFD_B");
  EXPECT_EQ(e.exit_code, 3);
  EXPECT_EQ(e.code(), 3);
  EXPECT_EQ(e.signal, 0);
  EXPECT_FALSE(e.timed_out);
  EXPECT_GT(e.peak_rss_mb, 0.0);
  EXPECT_EQ(slurp("out.txt"), "out set mine\n");  // a default does not replace a set variable
  EXPECT_EQ(slurp("err.txt"), "err\n");
}

TEST_F(Files, OneFileForBothStreamsAndAProgramThatCannotRun) {
  ChildSpec spec;
  spec.argv = {"/bin/sh", "-c", "echo a; echo b >&2"};
  spec.stdout_file = spec.stderr_file = (dir_ / "log").string();
  EXPECT_EQ(wait_child(spawn(spec)).exit_code, 0);
  EXPECT_EQ(slurp("log"), "a\nb\n");
  ChildSpec missing;
  missing.argv = {"dlmfd-no-such-program"};
  missing.search_path = true;
  missing.stdout_file = missing.stderr_file = (dir_ / "log2").string();
  EXPECT_EQ(wait_child(spawn(missing)).exit_code, 127);
  ChildSpec unwritable = spec;
  unwritable.stdout_file = (dir_ / "no" / "such" / "folder").string();
  EXPECT_THROW(spawn(unwritable), std::runtime_error);
}

TEST_F(Files, ATimeoutKillsTheChildAndItsProcessGroup) {
  ChildSpec spec;
  const std::string pid_file = (dir_ / "background.pid").string();
  spec.argv = {"/bin/sh", "-c", "sleep 30 & echo $! > " + pid_file + "; sleep 30; wait"};
  spec.own_process_group = true;
  const Child child = spawn(spec);
  const ChildExit e = wait_child(child, 0.5);
  EXPECT_TRUE(e.timed_out);
  EXPECT_EQ(e.signal, SIGKILL);
  EXPECT_EQ(e.exit_code, -1);
  EXPECT_EQ(e.code(), 128 + SIGKILL);
  EXPECT_LT(e.wall_seconds, 10.0);
  // the child's own child got the SIGKILL too: gone, or a zombie waiting for its new parent
  const std::string background = slurp("background.pid");
  ASSERT_FALSE(background.empty());
  std::ifstream stat("/proc/" + std::to_string(std::stol(background)) + "/stat");
  std::string pid, name, state = "gone";
  stat >> pid >> name >> state;
  for (int i = 0; i < 100 && state != "gone" && state != "Z"; ++i) {
    usleep(20000);
    std::ifstream again("/proc/" + std::to_string(std::stol(background)) + "/stat");
    state = "gone";
    again >> pid >> name >> state;
  }
  EXPECT_TRUE(state == "gone" || state == "Z") << "state " << state;
}

TEST(Process, WaitAnyChildReapsWithItsMemoryAndStopSignalsRecordTheSignal) {
  ChildSpec spec;
  spec.argv = {"/bin/sh", "-c", "exit 5"};
  const Child child = spawn(spec);
  std::optional<Reaped> r;
  while (!(r = wait_any_child())) {
  }
  EXPECT_EQ(r->pid, child.pid);
  EXPECT_EQ(exit_of(child, *r).exit_code, 5);
  EXPECT_GT(exit_of(child, *r).peak_rss_mb, 0.0);
  {
    StopSignals stop(StopSignals::Restart::none);
    EXPECT_EQ(stop.signal(), 0);
    std::raise(SIGTERM);  // caught: the test goes on
    EXPECT_EQ(stop.signal(), SIGTERM);
  }
  StopSignals again(StopSignals::Restart::syscalls);
  EXPECT_EQ(again.signal(), 0);  // a new catcher starts clean
  EXPECT_GE(available_cpus(), 1);
}

TEST_F(Files, CsvStrictAndLenient) {
  std::ofstream(dir_ / "a.csv") << "t,x,y\r\n0,1,2\r\n\n0.5,nan,3\n1,inf,x\n2,3\n";
  const CsvTable lenient = read_csv(dir_ / "a.csv");
  EXPECT_EQ(lenient.header, (std::vector<std::string>{"t", "x", "y"}));
  ASSERT_EQ(lenient.rows.size(), 4u);
  EXPECT_EQ(lenient.rows[0], (std::vector<double>{0, 1, 2}));
  EXPECT_TRUE(std::isnan(lenient.rows[1][1]));
  EXPECT_EQ(lenient.rows[3].size(), 2u);  // a short row is kept as it is
  EXPECT_EQ(lenient.non_finite, 3);       // nan, inf, x
  EXPECT_EQ(lenient.column("y"), 2);
  EXPECT_EQ(lenient.column("z"), -1);
  try {
    read_csv(dir_ / "a.csv", "t,x,y");
    FAIL() << "strict reading accepted a bad row";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a.csv: line 5 has 2 numbers, expected 3"),
              std::string::npos)
        << e.what();
  }
  try {
    read_csv(dir_ / "a.csv", "t,x,z");
    FAIL() << "strict reading accepted another header";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("header 't,x,y', expected 't,x,z'"), std::string::npos);
  }
  EXPECT_THROW(read_csv(dir_ / "none.csv"), std::runtime_error);
}

}  // namespace
