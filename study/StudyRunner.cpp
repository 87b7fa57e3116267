#include "study/StudyRunner.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/JsonReader.hpp"
#include "io/RunRecord.hpp"

extern char** environ;

namespace dlm::study {

using io::Json;
using io::utc_now;
using io::write_file_atomically;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_study_stop = 0;
extern "C" void study_request_stop(int sig) {
  g_study_stop = sig;
}

/// SIGINT/SIGTERM set a flag (no SA_RESTART, so wait4 returns EINTR); restored on exit.
class StudySignals {
 public:
  StudySignals() {
    g_study_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = study_request_stop;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StudySignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StudySignals(const StudySignals&) = delete;
  StudySignals& operator=(const StudySignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The environment of a child: ours, with OMP_NUM_THREADS set and OMP_WAIT_POLICY=passive
/// unless the user set it (spinning OpenMP waits slow a shared machine several times over).
std::vector<std::string> child_environment(int threads) {
  std::vector<std::string> env;
  bool has_wait_policy = false;
  for (char** e = environ; e && *e; ++e) {
    const std::string s = *e;
    if (s.rfind("OMP_NUM_THREADS=", 0) == 0) continue;
    if (s.rfind("OMP_WAIT_POLICY=", 0) == 0) has_wait_policy = true;
    env.push_back(s);
  }
  env.push_back("OMP_NUM_THREADS=" + std::to_string(threads));
  if (!has_wait_policy) env.emplace_back("OMP_WAIT_POLICY=passive");
  return env;
}

std::vector<char*> c_strings(std::vector<std::string>& v) {
  std::vector<char*> out;
  for (auto& s : v) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

std::string fmt(double x, const char* f = "%.3g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

}  // namespace

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
}

StudyRunner::StudyRunner(const StudyConfig& study, std::string dir, int jobs, bool force,
                         bool quiet)
    : study_(study), dir_(std::move(dir)), jobs_(std::max(1, jobs)), force_(force), quiet_(quiet) {}

std::string StudyRunner::run_dir(std::size_t i) const {
  return (fs::path(dir_) / "runs" / study_.runs.at(i).id).string();
}

bool StudyRunner::reusable(std::size_t i, RunOutcome& o) const {
  const fs::path d = run_dir(i);
  std::error_code ec;
  if (force_ || !fs::exists(d / "run.json", ec)) return false;
  const Json record = Json::parse(slurp(d / "run.json"), nullptr, false);
  if (record.is_discarded() || record.value("status", "") != "done" || !record.contains("scene"))
    return false;
  if (record["scene"] != Json::parse(study_.runs[i].resolved_json)) return false;
  o.status = "done";
  o.exit_code = 0;
  o.reused = true;
  o.steps = record.value("steps", 0LL);
  o.t_end = record.value("t_end", o.t_end);
  o.wall_seconds = record.value("wall_seconds", o.wall_seconds);
  const Json side = Json::parse(slurp(d / "study_run.json"), nullptr, false);
  if (!side.is_discarded() && side.is_object()) {  // measured by the study that ran it
    o.wall_seconds = side.value("wall_seconds", o.wall_seconds);
    o.peak_rss_mb = side.value("peak_rss_mb", o.peak_rss_mb);
  }
  o.message = "reused (same resolved scene, made by " +
              record.value("dlmfd_version", std::string("?")) + ")";
  return true;
}

void StudyRunner::finish(std::size_t i, int wait_status, double wall, long max_rss_kib,
                         RunOutcome& o) const {
  o.exit_code = WIFEXITED(wait_status)     ? WEXITSTATUS(wait_status)
                : WIFSIGNALED(wait_status) ? 128 + WTERMSIG(wait_status)
                                           : -1;
  o.wall_seconds = wall;
  o.peak_rss_mb = static_cast<double>(max_rss_kib) / 1024.0;  // Linux: ru_maxrss in KiB
  const fs::path d = run_dir(i);
  const Json record = Json::parse(slurp(d / "run.json"), nullptr, false);
  if (!record.is_discarded() && record.is_object()) {
    o.status = record.value("status", std::string("error"));
    o.steps = record.value("steps", 0LL);
    o.t_end = record.value("t_end", o.t_end);
    o.message = record.value("message", std::string());
  } else {
    o.status = "error";
  }
  if (o.exit_code != 0 && o.status == "done") o.status = "error";
  if (o.exit_code != 0 && o.message.empty()) {
    // the last line of the child's log says why (bad input, exec failure, crash)
    std::ifstream log(fs::path(dir_) / "runs" / (study_.runs[i].id + ".log"));
    std::string line, last;
    while (std::getline(log, line))
      if (!line.empty()) last = line;
    o.message = last.empty() ? "exit code " + std::to_string(o.exit_code) : last;
  }
  Json side = Json::object();
  side["exit_code"] = o.exit_code;
  side["wall_seconds"] = o.wall_seconds;
  side["peak_rss_mb"] = o.peak_rss_mb;
  side["finished"] = utc_now();
  std::error_code ec;
  if (fs::is_directory(d, ec))
    write_file_atomically((d / "study_run.json").string(), side.dump(2) + "\n");
}

std::vector<RunOutcome> StudyRunner::run() {
  const std::size_t n = study_.runs.size();
  std::vector<RunOutcome> out(n);
  fs::create_directories(fs::path(dir_) / "runs");
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < n; ++i) {
    if (reusable(i, out[i])) {
      if (!quiet_) std::cerr << "study: " << study_.runs[i].id << ": " << out[i].message << "\n";
    } else {
      todo.push_back(i);
    }
  }
  if (!quiet_)
    std::cerr << "study " << study_.name << ": " << n << " runs, " << todo.size() << " to run, "
              << jobs_ << " at a time, " << study_.threads << " thread(s) each; output in " << dir_
              << "\n";

  std::vector<std::string> env = child_environment(study_.threads);
  std::vector<char*> envp = c_strings(env);
  struct Running {
    std::size_t index;
    Clock::time_point start;
  };
  std::map<pid_t, Running> running;
  StudySignals signals;
  std::size_t next = 0, done = 0;
  bool forwarded = false;
  while (next < todo.size() || !running.empty()) {
    while (g_study_stop == 0 && next < todo.size() && static_cast<int>(running.size()) < jobs_) {
      const std::size_t i = todo[next++];
      const auto& r = study_.runs[i];
      std::vector<std::string> args = {"dlmfd",   "run",   study_.scene_file, "--quiet",
                                       "--force", "--out", run_dir(i)};
      for (const auto& o : r.overrides) {
        args.emplace_back("--set");
        args.push_back(o);
      }
      std::vector<char*> argv = c_strings(args);
      const std::string log = (fs::path(dir_) / "runs" / (r.id + ".log")).string();
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd < 0) throw std::runtime_error("cannot write " + log + ": " + std::strerror(errno));
      const auto start = Clock::now();
      const pid_t pid = fork();
      if (pid < 0) {
        close(fd);
        throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
      }
      if (pid == 0) {  // child: only async-signal-safe calls until exec
        dup2(fd, 1);
        dup2(fd, 2);
        execve("/proc/self/exe", argv.data(), envp.data());
        _exit(127);
      }
      close(fd);
      running[pid] = {i, start};
      if (!quiet_) std::cerr << "study: started " << r.id << "\n";
    }
    if (running.empty()) break;
    if (g_study_stop != 0 && !forwarded) {  // ask the running children to stop cleanly
      for (const auto& [pid, info] : running) kill(pid, SIGTERM);
      forwarded = true;
    }
    int status = 0;
    struct rusage ru {};
    const pid_t pid = wait4(-1, &status, 0, &ru);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("wait4 failed: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second.index;
    const double wall = std::chrono::duration<double>(Clock::now() - it->second.start).count();
    running.erase(it);
    finish(i, status, wall, ru.ru_maxrss, out[i]);
    ++done;
    if (!quiet_) {
      const auto& o = out[i];
      std::cerr << "study: [" << done << "/" << todo.size() << "] " << study_.runs[i].id << " "
                << o.status << " (exit " << o.exit_code << "), " << fmt(o.wall_seconds) << " s, "
                << o.steps << " steps, " << fmt(o.peak_rss_mb) << " MB"
                << (o.message.empty() ? "" : ": " + o.message) << "\n";
    }
  }
  if (g_study_stop != 0) {
    interrupted_ = true;
    for (std::size_t k = next; k < todo.size(); ++k)
      out[todo[k]].message = "not started: the study was stopped by a signal";
  }
  return out;
}

}  // namespace dlm::study
