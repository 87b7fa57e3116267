// End-to-end tests of the `dlmfd` command line: every kind of bad input is refused with exit
// code 2, a message naming the file, the JSON path and the rule, and nothing written; good
// scenes (every configs/*.json) pass `dlmfd check`.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/Checkpoint.hpp"
#include "tests/cli/Shell.hpp"

namespace {

namespace fs = std::filesystem;

using dlm::test::Result;
using dlm::test::shell;

Result run(const std::string& args) {
  return shell(std::string(DLMFD_BINARY) + " " + args);
}

// A small valid scene with fluid and two disks; each bad case edits it.
const std::string kBase = R"({
  "name": "base",
  "domain": {"lx": 2.0, "ly": 8.0},
  "time": {"start": 0.0, "end": 0.1, "dt": 0.01},
  "fluid": {"h": 0.0625, "density": 1.0, "viscosity": 0.01},
  "particles": {
    "mesh_h": 0.0625,
    "list": [{"x": 1.0, "y": 7.2, "radius": 0.1}, {"x": 1.0, "y": 6.8, "radius": 0.1}],
    "collision": {"model": "glowinski", "range": 0.09}
  }
})";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dlmfd_cli_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& text, const std::string& name = "scene.json") {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }

  /// Runs `dlmfd run` on the scene and expects a refusal: exit 2, a message naming the file,
  /// `path` and `rule`, and no output folder.
  void expect_refused(const std::string& scene_file, const std::string& path,
                      const std::string& rule, const std::string& extra = "") {
    const fs::path out = dir_ / "out";
    const Result r = run("run " + scene_file + " --out " + out.string() + " " + extra);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(fs::path(scene_file).filename().string()), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find(path), std::string::npos)
        << "expected path " << path << " in: " << r.output;
    EXPECT_NE(r.output.find(rule), std::string::npos)
        << "expected rule '" << rule << "' in: " << r.output;
    EXPECT_FALSE(fs::exists(out)) << "something was written for a refused scene";
  }
  void expect_refused_text(const std::string& text, const std::string& path,
                           const std::string& rule) {
    expect_refused(write(text), path, rule);
  }

  fs::path dir_;
};

TEST_F(Cli, BaseSceneIsValid) {
  const Result r = run("check " + write(kBase));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"stiffness_particles\""), std::string::npos);  // defaults printed
}

TEST_F(Cli, MissingFile) {
  expect_refused((dir_ / "nope.json").string(), "nope.json", "no such file");
}

TEST_F(Cli, UnreadableFileIsAFolder) {
  fs::create_directories(dir_ / "folder.json");
  expect_refused((dir_ / "folder.json").string(), "folder.json", "is a folder");
}

TEST_F(Cli, UnreadableFileWithoutPermission) {
  if (geteuid() == 0) GTEST_SKIP() << "root reads files whatever their mode";
  const std::string f = write(kBase);
  chmod(f.c_str(), 0);
  expect_refused(f, "scene.json", "cannot be read");
}

TEST_F(Cli, NotJson) {
  expect_refused_text("name = base\n", "(scene)", "not valid JSON");
}
TEST_F(Cli, EmptyFile) {
  expect_refused_text("", "(scene)", "not valid JSON");
}
TEST_F(Cli, TrailingGarbage) {
  expect_refused_text(kBase + "\n}", "(scene)", "not valid JSON");
}
TEST_F(Cli, NotAnObject) {
  expect_refused_text("[1, 2]", "(scene)", "must be a JSON object");
}
TEST_F(Cli, DuplicateKey) {
  expect_refused_text(replace(kBase, "\"name\": \"base\",", "\"name\": \"a\", \"name\": \"b\","),
                      "(scene)", "appears twice");
}
TEST_F(Cli, WrongTypeString) {
  expect_refused_text(replace(kBase, "\"density\": 1.0", "\"density\": \"1.0\""), "/fluid/density",
                      "must be a number, got string");
}
TEST_F(Cli, WrongTypeBoolForInteger) {
  expect_refused(write(kBase), "/output/every", "must be an integer", "--set output.every=true");
}
TEST_F(Cli, WrongTypeObject) {
  expect_refused_text(
      replace(kBase, "\"time\": {\"start\": 0.0, \"end\": 0.1, \"dt\": 0.01}", "\"time\": 5"),
      "/time", "must be an object");
}
TEST_F(Cli, NaNLiteral) {
  expect_refused_text(replace(kBase, "\"viscosity\": 0.01", "\"viscosity\": NaN"), "(scene)",
                      "not valid JSON");
}
TEST_F(Cli, InfinityLiteral) {
  expect_refused_text(replace(kBase, "\"viscosity\": 0.01", "\"viscosity\": Infinity"), "(scene)",
                      "not valid JSON");
}
TEST_F(Cli, NumberOverflow) {
  expect_refused_text(replace(kBase, "\"viscosity\": 0.01", "\"viscosity\": 1e400"), "(scene)",
                      "overflow");
}
TEST_F(Cli, HugeNumber) {
  expect_refused_text(replace(kBase, "\"lx\": 2.0", "\"lx\": 1e300"), "/domain/lx",
                      "must be > 0 and <= 10000");
}
TEST_F(Cli, ZeroMeshSize) {
  expect_refused_text(replace(kBase, "\"h\": 0.0625", "\"h\": 0"), "/fluid/h", "must be > 0");
}
TEST_F(Cli, NegativeDomain) {
  expect_refused_text(replace(kBase, "\"ly\": 8.0", "\"ly\": -8.0"), "/domain/ly", "must be > 0");
}
TEST_F(Cli, ZeroRadius) {
  expect_refused_text(replace(kBase, "\"radius\": 0.1}, {", "\"radius\": 0}, {"),
                      "/particles/list/0/radius", "must be > 0");
}
TEST_F(Cli, NegativeFluidDensity) {
  expect_refused_text(replace(kBase, "\"density\": 1.0", "\"density\": -1"), "/fluid/density",
                      "must be > 0");
}
TEST_F(Cli, ZeroParticleDensity) {
  expect_refused(write(kBase), "/particles/list/1/density", "must be > 0",
                 "--set particles.list.1.density=0");
}
TEST_F(Cli, ZeroViscosity) {
  expect_refused_text(replace(kBase, "\"viscosity\": 0.01", "\"viscosity\": 0"), "/fluid/viscosity",
                      "must be > 0");
}
TEST_F(Cli, ZeroTimeStep) {
  expect_refused_text(replace(kBase, "\"dt\": 0.01", "\"dt\": 0"), "/time/dt", "must be > 0");
}
TEST_F(Cli, NegativeTimeStep) {
  expect_refused_text(replace(kBase, "\"dt\": 0.01", "\"dt\": -0.01"), "/time/dt", "must be > 0");
}
TEST_F(Cli, DomainNotDivisibleByH) {
  expect_refused_text(replace(kBase, "\"h\": 0.0625", "\"h\": 0.3"), "/fluid/h",
                      "must be an even integer");
}
TEST_F(Cli, OddNumberOfCells) {
  // lx / h = 2 / (2/3) = 3 cells: not even, so no 2h pressure mesh.
  expect_refused_text(replace(kBase, "\"h\": 0.0625", "\"h\": 0.6666666666666666"), "/fluid/h",
                      "must be an even integer");
}
TEST_F(Cli, ParticleOutsideTheDomain) {
  expect_refused(write(kBase), "/particles/list/0", "crosses a wall", "--set particles.list.0.x=5");
}
TEST_F(Cli, ParticleOverlappingAWall) {
  expect_refused(write(kBase), "/particles/list/1", "crosses a wall",
                 "--set particles.list.1.x=0.05");
}
TEST_F(Cli, ParticlesOverlapping) {
  expect_refused(write(kBase), "/particles/list/1", "overlaps body 0",
                 "--set particles.list.1.y=7.05");
}
TEST_F(Cli, ParticlesTouchingAreAllowed) {
  const Result r = run("check " + write(kBase) + " --set particles.list.1.y=7.0");
  EXPECT_EQ(r.code, 0) << r.output;
}
TEST_F(Cli, EllipsesOverlapping) {
  const std::string scene =
      replace(kBase, "{\"x\": 1.0, \"y\": 6.8, \"radius\": 0.1}",
              "{\"shape\": \"ellipse\", \"x\": 1.0, \"y\": 7.0, \"theta\": 1.5707963, "
              "\"semi_major\": 0.15, \"semi_minor\": 0.07}");
  expect_refused_text(scene, "/particles/list/1", "overlaps body 0");
}
TEST_F(Cli, EllipseWithoutAxes) {
  expect_refused(write(kBase), "/particles/list/0", "an ellipse needs semi_major > 0",
                 "--set particles.list.0.shape=ellipse");
}
TEST_F(Cli, BadBodyFileIsRefusedByCheckAndRun) {
  // The bodies of kBase in a body file, the second with the first one's id.
  const std::string scene = write(replace(kBase,
                                          R"("list": [{"x": 1.0, "y": 7.2, "radius": 0.1}, )"
                                          R"({"x": 1.0, "y": 6.8, "radius": 0.1}])",
                                          R"("file": "bodies.csv")"));
  const std::string body_file =
      write("id,x,y,radius\n0,1.0,7.2,0.1\n0,1.0,6.8,0.1\n", "bodies.csv");
  const std::string message =
      "error: " + body_file + ": line 3/id: id '0' is also on line 2: ids must be unique";
  const fs::path out = dir_ / "out";
  for (const std::string command : {"check ", "run "}) {
    const Result r = run(command + scene + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << command << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << command << r.output;
    EXPECT_FALSE(fs::exists(out)) << command << "wrote something for a refused scene";
  }
  write("id,x,y,radius\n0,1.0,7.2,0.1\n1,1.0,6.8,0.1\n", "bodies.csv");
  EXPECT_EQ(run("check " + scene).code, 0);  // the same file with distinct ids
}
TEST_F(Cli, UnknownModelName) {
  expect_refused_text(replace(kBase, "\"model\": \"glowinski\"", "\"model\": \"glowinsky\""),
                      "/particles/collision/model",
                      "unknown value 'glowinsky'; valid: 'glowinski'");
}
TEST_F(Cli, UnknownRheology) {
  expect_refused(write(kBase), "/fluid/rheology", "valid: 'newtonian'",
                 "--set fluid.rheology=herschel-bulkley");
}
TEST_F(Cli, FixedBodyWithAVelocityOrOutsideTheBox) {
  expect_refused_text(replace(kBase, R"({"x": 1.0, "y": 7.2, "radius": 0.1})",
                              R"({"x": 1.0, "y": 7.2, "radius": 0.1, "motion": "fixed", "u": 1})"),
                      "/particles/list/0/motion", "a fixed body has u = v = omega = 0");
  expect_refused_text(replace(kBase, R"({"x": 1.0, "y": 7.2, "radius": 0.1})",
                              R"({"x": 1.0, "y": 7.95, "radius": 0.1, "motion": "fixed"})"),
                      "/particles/list/0", "crosses a wall of the domain");
}
TEST_F(Cli, UnknownKeyWithSuggestion) {
  expect_refused_text(replace(kBase, "\"viscosity\": 0.01", "\"viscosty\": 0.01"),
                      "/fluid/viscosty", "did you mean 'viscosity'?");
}
TEST_F(Cli, EndBeforeStart) {
  expect_refused_text(replace(kBase, "\"end\": 0.1", "\"end\": -1"), "/time/end",
                      "must be after /time/start");
}
TEST_F(Cli, MemoryBeyondTheMachine) {
  expect_refused_text(replace(kBase, "\"h\": 0.0625", "\"h\": 0.0001"), "/fluid/h",
                      "more than the");
}
TEST_F(Cli, ParticleMeshFinerThanFluidMesh) {
  expect_refused(write(kBase), "/particles/mesh_h", "must not be finer than the fluid mesh",
                 "--set particles.mesh_h=0.03");
}
TEST_F(Cli, SplittingSharesMustSumToOne) {
  expect_refused(write(kBase), "/fluid/beta", "alpha + beta must be 1", "--set fluid.alpha=0.7");
}
TEST_F(Cli, NoFluidAndNoParticles) {
  expect_refused_text(R"({"time": {"end": 1, "dt": 0.1}})", "(scene)",
                      "needs a 'fluid' or a 'particles'");
}
TEST_F(Cli, ProbeOutsideDomain) {
  expect_refused(write(kBase), "/output/probes/0/to", "outside the domain",
                 R"(--set 'output.probes=[{"name": "c", "from": [1, 0], "to": [1, 9]}]')");
}
TEST_F(Cli, OverrideIntoANumberIsRefused) {
  expect_refused(write(kBase), "/fluid/h/x", "--set cannot apply", "--set fluid.h.x=1");
}
TEST_F(Cli, UnknownOption) {
  const Result r = run("run " + write(kBase) + " --frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("unknown option"), std::string::npos);
}
TEST_F(Cli, UnknownCommand) {
  const Result r = run("frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("unknown command"), std::string::npos);
}

TEST_F(Cli, RunWritesRunJsonAndRefusesToOverwrite) {
  const std::string scene = write(kBase);
  const fs::path out = dir_ / "out";
  const Result r = run("run " + scene + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out / "run.json"));
  std::ifstream in(out / "run.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"dlmfd_version\""), std::string::npos);
  EXPECT_NE(text.find("\"wall_seconds\""), std::string::npos);
  EXPECT_NE(text.find("\"scene\""), std::string::npos);
  const Result again = run("run " + scene + " --out " + out.string());
  EXPECT_EQ(again.code, 2) << again.output;
  EXPECT_NE(again.output.find("--force"), std::string::npos);
  EXPECT_EQ(run("run " + scene + " --out " + out.string() + " --force").code, 0);
}

TEST(Configs, EveryShippedSceneChecks) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(std::string(DLMFD_SOURCE_DIR) + "/configs")) {
    if (e.path().extension() != ".json") continue;
    const Result r = run("check " + e.path().string());
    EXPECT_EQ(r.code, 0) << e.path() << ": " << r.output;
    ++n;
  }
  EXPECT_GE(n, 3);
}

TEST(Configs, CheckListsWhatARunBuildsAndLeavesOut) {
  const std::string dir = std::string(DLMFD_SOURCE_DIR) + "/configs/";
  const Result fluid = run("check " + dir + "poiseuille.json");
  ASSERT_EQ(fluid.code, 0) << fluid.output;
  EXPECT_NE(fluid.output.find("a run builds:"), std::string::npos);
  EXPECT_NE(fluid.output.find("not built: particles, collisions, rigidity step (no bodies)"),
            std::string::npos);
  EXPECT_NE(fluid.output.find("not built: polymer stress and conformation field (newtonian)"),
            std::string::npos);
  const Result viscoelastic = run("check " + dir + "oldroyd_b_pair.json");
  EXPECT_NE(viscoelastic.output.find("conformation tensor (3 per node)"), std::string::npos);
  EXPECT_NE(viscoelastic.output.find("rigidity: uzawa-cg"), std::string::npos);
  EXPECT_EQ(viscoelastic.output.find("not built"), std::string::npos) << viscoelastic.output;
  // The coupling of the rigidity step, and why (coupler/Scene.hpp): auto holds the bodies of a
  // creeping settling; the seed's cases keep its split step by name.
  const Result stokes = run("check " + dir + "stokes_settling.json");
  EXPECT_NE(stokes.output.find("rigidity: uzawa-cg, auto coupling: held (the fluid inside each "
                               "free body held rigid in Eq. 28;"),
            std::string::npos)
      << stokes.output;
  EXPECT_NE(
      stokes.output.find("every free body settles creeping (Archimedes number <= 0.062784 < 200)"),
      std::string::npos)
      << stokes.output;
  EXPECT_NE(stokes.output.find("\"alpha\": 1.0"), std::string::npos);
  EXPECT_EQ(stokes.output.find("warning"), std::string::npos) << stokes.output;
  const Result seed = run("check " + dir + "dkt_case_a.json");
  EXPECT_NE(seed.output.find("rigidity: uzawa-cg, split coupling, traction share 0"),
            std::string::npos)
      << seed.output;
  const Result forced = run("check " + dir + "stokes_settling.json --set rigidity.coupling=split");
  EXPECT_NE(forced.output.find("warning: /rigidity/coupling = split with body 0"),
            std::string::npos)
      << forced.output;
  const Result single = run("check " + dir + "single_disk_settling.json");
  EXPECT_NE(single.output.find("one body: walls only, no neighbour search"), std::string::npos);
  const Result dry = run("check " + dir + "dry_head_on.json");
  EXPECT_NE(dry.output.find("not built: fluid, projection, rigidity step (dry particles)"),
            std::string::npos);
}

}  // namespace

namespace {

/// Rows of particles.csv: t,id,x,y,theta,u,v,omega,fx,fy,torque.
std::vector<std::array<double, 11>> read_trajectories(const fs::path& file) {
  std::vector<std::array<double, 11>> rows;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,id,x,y,theta,u,v,omega,fx,fy,torque");
  while (std::getline(in, line)) {
    std::array<double, 11> r{};
    std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &r[0], &r[1], &r[2],
                &r[3], &r[4], &r[5], &r[6], &r[7], &r[8], &r[9], &r[10]);
    rows.push_back(r);
  }
  return rows;
}

fs::path run_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("dlmfd_run_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

TEST(Runs, DryHeadOnCollisionConservesMomentumAndRebounds) {
  const fs::path out = run_dir("head_on");
  const Result r = run("run " + std::string(DLMFD_SOURCE_DIR) +
                       "/configs/dry_head_on.json --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = read_trajectories(out / "particles.csv");
  ASSERT_GE(rows.size(), 4u);
  const auto& a = rows[rows.size() - 2];
  const auto& b = rows[rows.size() - 1];
  EXPECT_NEAR(a[5] + b[5], 0.0, 1e-12);  // equal masses: total momentum stays 0
  EXPECT_LT(a[5], 0.0);                  // the left disk came back
  EXPECT_NEAR(-a[5], 2.0, 0.02);         // nearly elastic: the repulsive force is conservative
  double min_gap = 1e9;
  for (std::size_t i = 0; i + 1 < rows.size(); i += 2)
    min_gap = std::min(min_gap, rows[i + 1][2] - rows[i][2] - 0.2);
  EXPECT_GT(min_gap, 0.0);   // never touched
  EXPECT_LT(min_gap, 0.02);  // but came within the safety range
  fs::remove_all(out);
}

TEST(Runs, DryDropReboundsWithTheRestitutionCoefficient) {
  // configs/dry_drop.json: from 1 cm above the floor, e = 0.8: the first rebound peaks at
  // e^2 = 0.64 cm above the contact height (y = 0.1).
  const fs::path out = run_dir("drop");
  const Result r =
      run("run " + std::string(DLMFD_SOURCE_DIR) + "/configs/dry_drop.json --quiet --out " +
          out.string() + " --set output.every=10");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = read_trajectories(out / "particles.csv");
  bool bounced = false;
  double peak = 0.0;
  for (const auto& row : rows) {
    if (!bounced && row[6] > 0.0) bounced = true;
    if (bounced && row[6] < 0.0) break;
    if (bounced) peak = std::max(peak, row[3]);
  }
  ASSERT_TRUE(bounced);
  EXPECT_NEAR(peak - 0.1, 0.64, 0.02) << "peak y = " << peak;
  fs::remove_all(out);
}

/// Checks that fields.h5 holds every dataset fields.xdmf points at; returns their number.
int expect_xdmf_references_exist(const fs::path& out) {
  const Result ls = shell("h5ls -r " + (out / "fields.h5").string());
  EXPECT_EQ(ls.code, 0) << ls.output;
  std::ifstream xdmf(out / "fields.xdmf");
  const std::string text((std::istreambuf_iterator<char>(xdmf)), std::istreambuf_iterator<char>());
  int n_refs = 0;
  for (std::size_t at = 0; (at = text.find("fields.h5:", at)) != std::string::npos; ++n_refs) {
    const std::size_t end = text.find('<', at);
    const std::string path = text.substr(at + 10, end - at - 10);
    EXPECT_NE(ls.output.find(path + " "), std::string::npos) << path << " missing in fields.h5";
    at = end;
  }
  return n_refs;
}

TEST(Runs, PoiseuilleWritesFieldsXdmfAndAProbeOnTheExactProfile) {
  const fs::path out = run_dir("poiseuille");
  const Result r = run("run " + std::string(DLMFD_SOURCE_DIR) +
                       "/configs/poiseuille.json --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  // Probe at x = 2 at the last time: u = 4 y (1 - y) (exact plane Poiseuille profile); the
  // split scheme's steady state carries an O(dt) error (tests/fluid measure its convergence).
  std::ifstream probe(out / "probes" / "mid_channel.csv");
  std::string line;
  std::getline(probe, line);
  EXPECT_EQ(line, "t,x,y,u,v,p");
  double t_last = 0.0, err = 0.0;
  int n = 0;
  while (std::getline(probe, line)) {
    double t, x, y, u, v, p;
    std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &t, &x, &y, &u, &v, &p);
    if (t > t_last + 1e-12) {
      t_last = t;
      err = 0.0;
      n = 0;
    }
    err = std::max(err, std::abs(u - 4 * y * (1 - y)));
    ++n;
  }
  EXPECT_DOUBLE_EQ(t_last, 2.0);
  EXPECT_EQ(n, 33);
  EXPECT_LT(err, 0.01);
  EXPECT_GT(expect_xdmf_references_exist(out), 8);
  fs::remove_all(out);
}

TEST(Runs, FixedCylinderDragAgainstSchaeferTurek2D1) {
  // configs/cylinder_2d1.json (a fixed body, issue 16) to t = 2 s at its h = D/20: the drag
  // coefficient 2 F_x / (rho U_mean^2 D) = 500 F_x of the hydrodynamic load in particles.csv
  // against the benchmark's 5.5795 (John & Matthies 2001; Schaefer & Turek 1996: 5.57-5.59).
  // Measured with the fluid inside the body held in the viscous sub-steps (coupler/Scene.hpp):
  // 5.6733 at t = 2 s and 5.6627 at the steady state, +1.5 %; before the hold 5.882 and 5.869
  // (+5.2 %). The band [0, +4 %] was set after measuring (it was [0, +7 %] before the hold); it
  // catches a sign error, a lost factor, the fluid leaking through the body again and a drag
  // off by more than the first-order boundary error of the fictitious domain at this mesh.
  const fs::path out = run_dir("cylinder_2d1");
  const Result r = run("run " + std::string(DLMFD_SOURCE_DIR) +
                       "/configs/cylinder_2d1.json --quiet --set time.end=2 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = read_trajectories(out / "particles.csv");
  ASSERT_FALSE(rows.empty());
  const auto& last = rows.back();
  EXPECT_DOUBLE_EQ(last[0], 2.0);
  EXPECT_EQ(last[2], 0.2);  // the body has not moved
  EXPECT_EQ(last[3], 0.2);
  const double cd = 500.0 * last[8];
  std::printf("cylinder 2D-1, h = D/20, t = 2 s: C_D = %.4f (benchmark 5.5795)\n", cd);
  EXPECT_GT(cd, 5.5795);
  EXPECT_LT(cd, 5.5795 * 1.04);
  // lift: 0.0106 in the benchmark, -0.0195 at the steady state here (-0.107 before the hold)
  EXPECT_LT(std::abs(500.0 * last[9]), 0.2);
  fs::remove_all(out);
}

TEST(Runs, ConfinedCylinderAtLowWeissenbergHasNearlyTheNewtonianDrag) {
  // configs/oldroyd_b_confined_cylinder.json (R/20) at Wi = 0.1 (lambda = 0.05 s) to t = 1 s,
  // beside its Newtonian fluid of the same total viscosity: at Wi -> 0 an Oldroyd-B fluid is
  // that Newtonian fluid, so the drag coefficients K = F_x / (eta U) must nearly agree (1.5 %
  // apart at Wi = 0.1 in the benchmark tables, Hulsen, Fattal & Kupferman 2005, as recalled).
  // Measured on this mesh: 0.967 of the Newtonian K in the log form, whose stress load carries
  // the fluid's polymer stress to the body's surface (ConformationRheology.hpp); 0.930 before
  // that. The bound 5 % was set after measuring. The Newtonian K itself: 123.49 (132.36 in the
  // tables; the held body's first-order boundary error, docs/validation.md).
  const std::string scene =
      std::string(DLMFD_SOURCE_DIR) + "/configs/oldroyd_b_confined_cylinder.json";
  const auto drag = [&](const std::string& name, const std::string& sets) {
    const fs::path out = run_dir(name);
    const Result r = run("run " + scene + " --quiet --set 'output.fields=[]' " + sets + " --out " +
                         out.string());
    EXPECT_EQ(r.code, 0) << r.output;
    const auto rows = read_trajectories(out / "particles.csv");
    fs::remove_all(out);
    return rows.empty() ? 0.0 : rows.back()[8];
  };
  const double newtonian =
      drag("confined_newtonian", "--set fluid.rheology=newtonian --set time.end=0.3");
  const double elastic = drag("confined_wi01", "--set fluid.relaxation_time=0.05 --set time.end=1");
  std::printf(
      "confined cylinder R/20: K newtonian %.3f, Oldroyd-B Wi = 0.1 (log) %.3f, ratio %.4f\n",
      newtonian, elastic, elastic / newtonian);
  EXPECT_NEAR(newtonian, 123.49, 0.5);
  EXPECT_NEAR(elastic / newtonian, 1.0, 0.05);
}

TEST(Runs, EveryShippedSceneRunsTwoSteps) {
  for (const auto& e : fs::directory_iterator(std::string(DLMFD_SOURCE_DIR) + "/configs")) {
    if (e.path().extension() != ".json") continue;
    const fs::path out = run_dir(e.path().stem().string());
    // two steps from the scene's own start, whatever its dt
    const Result check = run("check " + e.path().string());
    const auto dt_at = check.output.find("\"dt\": ");
    ASSERT_NE(dt_at, std::string::npos) << e.path();
    const double dt = std::stod(check.output.substr(dt_at + 6));
    const auto start_at = check.output.find("\"start\": ");
    const double start = std::stod(check.output.substr(start_at + 9));
    char end[64];
    std::snprintf(end, sizeof end, "%.17g", start + 2 * dt);
    const Result r = run("run " + e.path().string() + " --quiet --out " + out.string() +
                         " --set time.end=" + end);
    EXPECT_EQ(r.code, 0) << e.path() << ": " << r.output;
    EXPECT_TRUE(fs::exists(out / "run.json")) << e.path();
    fs::remove_all(out);
  }
}

TEST(Runs, DktRegressionOnACoarseMeshMatchesTheDocumentedRun) {
  // docs/validation.md, "Regression": configs/dkt_case_a.json on the 1/48 mesh (particle mesh
  // and range 1/32) to t = 1.2 s, through drafting into kissing. Numbers of that run (x, y, u, v
  // of both disks at t = 1.2 s) with the default solvers, which on this mesh solve the velocity
  // blocks by CG with the diagonal (condition bound 1.6); tolerance 1e-6 relative. This guards
  // the solver path, not the physics: fluid.solver_tol = 1e-8 itself leaves 1.8e-4 cm/s in v
  // here (against a 1e-10 run), and multigrid-CG at 1e-8 (the numbers before the diagonal-CG
  // path, commit c62d6b8+) differs from these by 3.3e-6 cm/s; at 1e-10 the two paths agree to
  // 5e-9. The scene's own solver_tol (1e-7) is pinned back to 1e-8, the tolerance of these
  // numbers. 1 and 2 threads agree bit for bit.
  const fs::path out = run_dir("dkt_regression");
  const Result r =
      run("run " + std::string(DLMFD_SOURCE_DIR) + "/configs/dkt_case_a.json --quiet --out " +
          out.string() +
          " --set fluid.h=0.020833333333333332 --set particles.mesh_h=0.03125"
          " --set particles.collision.range=0.03125 --set time.end=1.2 --set output.every=10"
          " --set fluid.solver_tol=1e-8");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = read_trajectories(out / "particles.csv");
  ASSERT_GE(rows.size(), 2u);
  const auto& a = rows[rows.size() - 2];
  const auto& b = rows[rows.size() - 1];
  EXPECT_DOUBLE_EQ(a[0], 1.2);
  const double expected[2][4] = {
      {0.98545835962943762, 5.9153223112034317, -0.025638373646096009, -1.5598950330521428},
      {0.97605564248379195, 5.6839901688206558, -0.055297521180005006, -1.4054518208330253}};
  for (int k = 0; k < 2; ++k) {
    const auto& row = k == 0 ? a : b;
    const double got[4] = {row[2], row[3], row[5], row[6]};
    for (int q = 0; q < 4; ++q)
      EXPECT_NEAR(got[q], expected[k][q], 1e-6 * std::max(1.0, std::abs(expected[k][q])))
          << "body " << k << " quantity "
          << "xyuv"[q];
  }
  // steps.csv logs every step; the velocity inside the bodies is rigid to solver tolerance
  std::ifstream steps(out / "steps.csv");
  std::string line;
  std::getline(steps, line);
  EXPECT_EQ(line,
            "step,t,stokes_iterations,stokes_residual,rigidity_residual,rigidity_iterations,wall_"
            "seconds");
  int n_lines = 0;
  while (std::getline(steps, line)) {
    long step, stokes_it, rigid_it;
    double t, stokes_res, rigid_res, wall;
    ASSERT_EQ(std::sscanf(line.c_str(), "%ld,%lf,%ld,%lf,%lf,%ld,%lf", &step, &t, &stokes_it,
                          &stokes_res, &rigid_res, &rigid_it, &wall),
              7)
        << line;
    EXPECT_EQ(step, ++n_lines);
    EXPECT_LT(rigid_res, 1e-8) << "step " << step;
    EXPECT_GT(rigid_it, 0);
  }
  EXPECT_EQ(n_lines, 120);
  // kissing has begun: the gap is within the collision range
  const double gap = std::hypot(a[2] - b[2], a[3] - b[3]) - 0.2;
  EXPECT_LT(gap, 1.5 * 0.03125);
  fs::remove_all(out);
}

}  // namespace

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

const std::string kCoarseDkt =
    std::string(DLMFD_SOURCE_DIR) +
    "/configs/dkt_case_a.json --quiet --set fluid.h=0.020833333333333332"
    " --set particles.mesh_h=0.03125 --set particles.collision.range=0.03125"
    " --set output.every=5";

/// Runs `scene` straight to t_end, and to t_mid then restarted from its checkpoint to t_end:
/// the restarted run's trajectories must be the straight run's tail, to the last bit. Returns
/// the run folders {straight, first part, restarted}.
std::array<fs::path, 3> run_straight_and_restarted(const std::string& scene,
                                                   const std::string& name, const char* t_mid,
                                                   const char* t_end) {
  const fs::path full = run_dir(name + "_full"), a = run_dir(name + "_a"), b = run_dir(name + "_b");
  EXPECT_EQ(run("run " + scene + " --set time.end=" + t_end + " --out " + full.string()).code, 0);
  EXPECT_EQ(run("run " + scene + " --set time.end=" + t_mid + " --out " + a.string()).code, 0);
  const Result r = run("run " + scene + " --set time.end=" + t_end + " --out " + b.string() +
                       " --restart " + (a / "checkpoint.h5").string());
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string straight = slurp(full / "particles.csv");
  const std::string restarted = slurp(b / "particles.csv");
  // the restarted run writes from t_mid on: its rows are the tail of the straight run's
  const std::string tail = restarted.substr(restarted.find('\n') + 1);
  EXPECT_FALSE(tail.empty());
  EXPECT_GE(straight.size(), tail.size());
  if (straight.size() >= tail.size()) {
    EXPECT_EQ(straight.substr(straight.size() - tail.size()), tail);
  }
  return {full, a, b};
}

TEST(Restart, ContinuesBitForBit) {
  // 40 steps straight equal 20 steps, a restart from that checkpoint, and 20 more: every
  // trajectory value and the final fluid state, to the last bit.
  const auto [full, a, b] = run_straight_and_restarted(kCoarseDkt, "restart", "0.2", "0.4");
  const std::string dump =
      "h5dump -d /state/fluid_ux -d /state/fluid_uy -d /state/fluid_p -d /state/x -d /state/u ";
  const Result s1 = shell(dump + (full / "checkpoint.h5").string());
  const Result s2 = shell(dump + (b / "checkpoint.h5").string());
  ASSERT_EQ(s1.code, 0) << s1.output;
  EXPECT_EQ(s1.output.substr(s1.output.find('{')), s2.output.substr(s2.output.find('{')));
  // run.json of the restarted run records the step it started from; a fresh run has none
  EXPECT_NE(slurp(b / "run.json").find("\"restart_step\": 20.0"), std::string::npos)
      << slurp(b / "run.json");
  EXPECT_EQ(slurp(full / "run.json").find("restart_step"), std::string::npos);
  for (const auto& d : {full, a, b}) fs::remove_all(d);
}

TEST(Restart, NonsmoothContactContinuesBitForBit) {
  // Three disks resting on each other and the floor from t = 0 (nonsmooth contact): the
  // warm-start impulses are part of the checkpoint, so 40 steps straight equal 20 + 20 after a
  // restart to the last bit (with a cold start after the restart they differed by about 1e-8
  // relative in the positions at t = 0.08 s: the Gauss-Seidel sweeps stop at their tolerance
  // from another start).
  const std::string scene =
      std::string(DLMFD_SOURCE_DIR) + "/configs/stability/touching_nonsmooth.json --quiet";
  for (const auto& d : run_straight_and_restarted(scene, "restart_ns", "0.04", "0.08"))
    fs::remove_all(d);
}

TEST(Restart, Bdf2TimeSchemeContinuesBitForBit) {
  // fluid.time_scheme "bdf2" reads u^{n-1}: the checkpoint carries it (/state/fluid_prev_ux),
  // so a restart continues the second-order step, not a new backward Euler start.
  const std::string scene =
      kCoarseDkt + " --set fluid.time_scheme=bdf2 --set fluid.alpha=1 --set fluid.beta=0";
  const auto dirs = run_straight_and_restarted(scene, "restart_bdf2", "0.1", "0.2");
  const Result h = shell("h5ls " + (dirs[1] / "checkpoint.h5").string() + "/state");
  EXPECT_NE(h.output.find("fluid_prev_ux"), std::string::npos) << h.output;
  for (const auto& d : dirs) fs::remove_all(d);
}

TEST(Restart, CheckpointEveryWritesLessOftenAndTheEndState) {
  // 30 steps, outputs every 5: checkpoints at every output by default (7), with
  // output.checkpoint_every = 20 at steps 0 and 20 and the end (3); the end state restarts.
  const fs::path every = run_dir("ckpt_every"), sparse = run_dir("ckpt_sparse"),
                 more = run_dir("ckpt_more");
  ASSERT_EQ(run("run " + kCoarseDkt + " --set time.end=0.3 --out " + every.string()).code, 0);
  ASSERT_EQ(run("run " + kCoarseDkt +
                " --set time.end=0.3 --set output.checkpoint_every=20 --out " + sparse.string())
                .code,
            0);
  EXPECT_NE(slurp(every / "run.json").find("\"checkpoints_written\": 7.0"), std::string::npos);
  EXPECT_NE(slurp(sparse / "run.json").find("\"checkpoints_written\": 3.0"), std::string::npos)
      << slurp(sparse / "run.json");
  EXPECT_NE(slurp(sparse / "run.json").find("\"output_seconds_checkpoint\""), std::string::npos);
  // The last checkpoint holds the final state (step 30): a restart continues from there.
  const Result r =
      run("run " + kCoarseDkt + " --set time.end=0.4 --set output.checkpoint_every=20 --out " +
          more.string() + " --restart " + (sparse / "checkpoint.h5").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(slurp(more / "run.json").find("\"restart_step\": 30.0"), std::string::npos);
  for (const auto& d : {every, sparse, more}) fs::remove_all(d);
}

TEST(Restart, ACheckpointWithoutAKeyAddedSinceRestartsWithItsDefault) {
  // A checkpoint written before fluid.time_scheme existed has no such key in its scene: read
  // again by this reader it takes the default ("splitting", the only scheme then), so the
  // restart is accepted and continues as a straight run does. A different value is refused.
  const fs::path a = run_dir("older_a"), b = run_dir("older_b"), c = run_dir("older_c");
  ASSERT_EQ(run("run " + kCoarseDkt + " --set time.end=0.05 --out " + a.string()).code, 0);
  const std::string path = (a / "checkpoint.h5").string();
  dlm::io::Checkpoint old = dlm::io::read_checkpoint(path);
  auto scene = nlohmann::json::parse(old.resolved_json);
  ASSERT_EQ(scene["fluid"].erase("time_scheme"), 1u);
  dlm::io::write_checkpoint(path, old.state, scene.dump(2));
  const Result r =
      run("run " + kCoarseDkt + " --set time.end=0.1 --out " + b.string() + " --restart " + path);
  EXPECT_EQ(r.code, 0) << r.output;
  const Result other = run("run " + kCoarseDkt +
                           " --set time.end=0.1 --set fluid.time_scheme=bdf2 --set fluid.alpha=1 "
                           "--set fluid.beta=0 --out " +
                           c.string() + " --restart " + path);
  EXPECT_EQ(other.code, 2) << other.output;
  EXPECT_NE(other.output.find("/fluid/time_scheme: checkpoint \"splitting\", scene \"bdf2\""),
            std::string::npos)
      << other.output;
  for (const auto& d : {a, b, c}) fs::remove_all(d);
}

TEST(Restart, AgainstADifferentSceneIsRefused) {
  const fs::path a = run_dir("refuse_a"), b = run_dir("refuse_b");
  ASSERT_EQ(run("run " + kCoarseDkt + " --set time.end=0.05 --out " + a.string()).code, 0);
  const Result r =
      run("run " + kCoarseDkt + " --set time.end=0.1 --set fluid.viscosity=0.02 --out " +
          b.string() + " --restart " + (a / "checkpoint.h5").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/fluid/viscosity: checkpoint 0.01, scene 0.02"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(b));
  const Result more_bodies = run("run " + kCoarseDkt + " --set time.end=0.1 --out " + b.string() +
                                 R"( --set 'particles.list=[{"x": 1.0, "y": 7.2}]' --restart )" +
                                 (a / "checkpoint.h5").string());
  EXPECT_EQ(more_bodies.code, 2) << more_bodies.output;
  EXPECT_NE(more_bodies.output.find("/particles/list/1"), std::string::npos) << more_bodies.output;
  const Result not_h5 =
      run("run " + kCoarseDkt + " --out " + b.string() + " --restart " + (a / "run.json").string());
  EXPECT_EQ(not_h5.code, 2);
  EXPECT_NE(not_h5.output.find("not a readable dlmfd checkpoint"), std::string::npos)
      << not_h5.output;
  EXPECT_FALSE(fs::exists(b));
  fs::remove_all(a);
}

/// Starts a cavity run in the background, waits for its third output, sends `signal`, and
/// returns the shell's report (`rc=<exit code>`).
Result run_and_signal(const fs::path& out, const char* signal) {
  const std::string cmd =
      "sh -c '" + std::string(DLMFD_BINARY) + " run " + std::string(DLMFD_SOURCE_DIR) +
      "/configs/cavity_re100.json --quiet --set time.end=1000 --set output.every=5 --out " +
      out.string() + " & pid=$!; i=0; while [ $i -lt 1200 ]; do " + "if [ -f " + out.string() +
      "/fields.xdmf ] && [ $(grep -c \"<Time\" " + out.string() +
      "/fields.xdmf) -ge 3 ]; then break; fi; sleep 0.05; i=$((i+1)); done; kill -" + signal +
      " $pid; wait $pid; echo rc=$?'";
  return shell(cmd);
}

/// `dlmfd` under `mpirun -n n` (root allowed, more processes than cores allowed; one OpenMP
/// thread per process).
Result run_processes(int n, const std::string& args) {
  return shell(
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 "
      "mpirun -n " +
      std::to_string(n) + " --oversubscribe " + DLMFD_BINARY + " " + args);
}

/// Largest difference of x, y, u, v over all rows of two particles.csv of the same run.
double max_trajectory_difference(const fs::path& a, const fs::path& b) {
  std::ifstream fa(a), fb(b);
  std::string la, lb;
  std::getline(fa, la);
  std::getline(fb, lb);
  double worst = 0.0;
  int rows = 0;
  while (std::getline(fa, la) && std::getline(fb, lb)) {
    double ta, xa, ya, tha, ua, va, tb, xb, yb, thb, ub, vb;
    int ia, ib;
    EXPECT_EQ(
        std::sscanf(la.c_str(), "%lf,%d,%lf,%lf,%lf,%lf,%lf", &ta, &ia, &xa, &ya, &tha, &ua, &va),
        7);
    EXPECT_EQ(
        std::sscanf(lb.c_str(), "%lf,%d,%lf,%lf,%lf,%lf,%lf", &tb, &ib, &xb, &yb, &thb, &ub, &vb),
        7);
    EXPECT_EQ(ta, tb);
    EXPECT_EQ(ia, ib);
    for (const double d : {xa - xb, ya - yb, ua - ub, va - vb})
      worst = std::max(worst, std::abs(d));
    ++rows;
  }
  EXPECT_GT(rows, 0);
  return worst;
}

TEST(Processes, TwoProcessesGiveTheOneProcessTrajectoriesToTheSolverTolerance) {
  // Issue 18, first stage (core/Parallel.hpp, fluid/PetscVelocityBlock.hpp): the coarse DKT
  // scene, 20 steps, with the velocity block solved by PETSc on one process and split over two
  // under mpirun, against the default solver (Cholesky on this mesh). The bodies' positions and
  // speeds agree to the solver tolerance (the fluid's is 1e-7, the inner solves' 1e-9):
  // measured 2.1e-13 (2 processes against 1) and 1.7e-14 (PETSc against Cholesky); the bounds
  // 1e-10 and 1e-8 were set after measuring, far above both and below the 5.6e-7 cm that the
  // tolerance 1e-7 itself adds in drafting (docs/studies.md, dkt_solver_tol). Only the root
  // writes: one run.json, which records two processes.
  const std::string scene = kCoarseDkt + " --set time.end=0.2 --set fluid.velocity_solver=petsc";
  const fs::path base = run_dir("proc_base"), one = run_dir("proc_one"), two = run_dir("proc_two");
  ASSERT_EQ(run("run " + kCoarseDkt + " --set time.end=0.2 --out " + base.string()).code, 0);
  const Result r1 = run("run " + scene + " --out " + one.string());
  ASSERT_EQ(r1.code, 0) << r1.output;
  const Result r2 = run_processes(2, "run " + scene + " --out " + two.string());
  ASSERT_EQ(r2.code, 0) << r2.output;
  const double d12 = max_trajectory_difference(one / "particles.csv", two / "particles.csv");
  const double d01 = max_trajectory_difference(base / "particles.csv", one / "particles.csv");
  std::printf("2 processes vs 1: %.2e; petsc vs default: %.2e (cm, cm/s)\n", d12, d01);
  EXPECT_LT(d12, 1e-10);
  EXPECT_LT(d01, 1e-8);
  EXPECT_NE(slurp(two / "run.json").find("\"processes\": 2.0"), std::string::npos);
  EXPECT_NE(slurp(one / "run.json").find("\"processes\": 1.0"), std::string::npos);
  for (const auto& d : {base, one, two}) fs::remove_all(d);
}

TEST(Processes, ACheckpointOfTwoProcessesRestartsOnOneAndOnThree) {
  // Every process holds the whole state and the root writes it: a checkpoint does not depend
  // on the process count. Two processes to t = 0.1 s, then restarted on one and on three
  // processes to 0.2 s: the same trajectories as a straight one-process run to the solver
  // tolerance (measured 1.6e-13 and 1.7e-13; bound as in the test above).
  const std::string scene = kCoarseDkt + " --set fluid.velocity_solver=petsc";
  const fs::path full = run_dir("proc_full"), a = run_dir("proc_a"), b1 = run_dir("proc_b1"),
                 b3 = run_dir("proc_b3");
  ASSERT_EQ(run("run " + scene + " --set time.end=0.2 --out " + full.string()).code, 0);
  const Result ra = run_processes(2, "run " + scene + " --set time.end=0.1 --out " + a.string());
  ASSERT_EQ(ra.code, 0) << ra.output;
  const std::string restart =
      " --set time.end=0.2 --restart " + (a / "checkpoint.h5").string() + " --out ";
  const Result r1 = run("run " + scene + restart + b1.string());
  ASSERT_EQ(r1.code, 0) << r1.output;
  const Result r3 = run_processes(3, "run " + scene + restart + b3.string());
  ASSERT_EQ(r3.code, 0) << r3.output;
  // The restarted runs write from t = 0.1 s on; compare their rows with the straight run's.
  for (const fs::path& b : {b1, b3}) {
    std::vector<std::string> straight, restarted;
    for (const auto& [file, lines] : {std::pair{full / "particles.csv", &straight},
                                      std::pair{b / "particles.csv", &restarted}}) {
      std::ifstream in(file);
      for (std::string line; std::getline(in, line);) lines->push_back(line);
    }
    ASSERT_GE(straight.size(), restarted.size());
    std::ofstream tail(b / "straight_tail.csv");
    tail << straight[0] << "\n";
    for (std::size_t i = straight.size() - (restarted.size() - 1); i < straight.size(); ++i)
      tail << straight[i] << "\n";
    tail.close();
    const double d = max_trajectory_difference(b / "straight_tail.csv", b / "particles.csv");
    std::printf("restart in %s: %.2e\n", b.filename().c_str(), d);
    EXPECT_LT(d, 1e-10);
  }
  for (const auto& d : {full, a, b1, b3}) fs::remove_all(d);
}

TEST(CrashSafety, SigkillLeavesReadableFieldsAndCheckpoint) {
  const fs::path out = run_dir("sigkill");
  const Result r = run_and_signal(out, "KILL");
  EXPECT_NE(r.output.find("rc=137"), std::string::npos) << r.output;
  EXPECT_EQ(shell("h5dump -H " + (out / "fields.h5").string()).code, 0) << "fields.h5 unreadable";
  EXPECT_EQ(shell("h5dump -H " + (out / "checkpoint.h5").string()).code, 0);
  EXPECT_NE(slurp(out / "fields.xdmf").find("</Xdmf>"), std::string::npos);
  fs::remove_all(out);
}

TEST(CrashSafety, SigintStopsCleanlyWithAFinalCheckpointThatRestarts) {
  const fs::path out = run_dir("sigint"), more = run_dir("sigint_more");
  const Result r = run_and_signal(out, "INT");
  EXPECT_NE(r.output.find("rc=1"), std::string::npos) << r.output;
  const std::string record = slurp(out / "run.json");
  EXPECT_NE(record.find("\"status\": \"interrupted\""), std::string::npos) << record;
  const Result again =
      run("run " + std::string(DLMFD_SOURCE_DIR) +
          "/configs/cavity_re100.json --quiet --set time.end=1000 --out " + more.string() +
          " --restart " + (out / "checkpoint.h5").string() + " --set time.end=0");
  EXPECT_EQ(again.code, 2) << again.output;  // time.end before the checkpoint: nothing to do
  fs::remove_all(out);
  fs::remove_all(more);
}

TEST(CrashSafety, NumericalFailureExitsWith3AndSavesTheLastGoodState) {
  const fs::path out = run_dir("failure");
  const Result r = run("run " + kCoarseDkt +
                       " --set time.end=0.3 --set fluid.max_speed=0.5 --out " + out.string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("numerical failure"), std::string::npos) << r.output;
  EXPECT_NE(slurp(out / "run.json").find("\"status\": \"failed\""), std::string::npos);
  const Result ck = shell("h5dump -a /state/time " + (out / "checkpoint.h5").string());
  EXPECT_EQ(ck.code, 0) << ck.output;
  EXPECT_EQ(slurp(out / "particles.csv").find("nan"), std::string::npos);
  fs::remove_all(out);
}

TEST(Outputs, ParticleTableInFieldsH5MatchesTheCsv) {
  const fs::path out = run_dir("table");
  ASSERT_EQ(run("run " + std::string(DLMFD_SOURCE_DIR) +
                "/configs/dry_head_on.json --quiet --out " + out.string())
                .code,
            0);
  const Result dump = shell("h5dump -d /particles/table -y -w 0 " + (out / "fields.h5").string());
  ASSERT_EQ(dump.code, 0) << dump.output;
  // 51 output steps x 2 bodies rows of 11 columns
  EXPECT_NE(dump.output.find("( 102, 11 )"), std::string::npos) << dump.output.substr(0, 400);
  fs::remove_all(out);
}

TEST(Outputs, ConformationAndParticleMeshesAreWrittenAndIndexed) {
  const fs::path out = run_dir("model_fields");
  const Result r = run("run " + kCoarseDkt + " --set time.end=0.03 --set fluid.rheology=oldroyd-b" +
                       R"( --set 'output.fields=["velocity","conformation","particle_meshes"]')" +
                       " --set output.every=1 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Result ls = shell("h5ls -r " + (out / "fields.h5").string());
  EXPECT_NE(ls.output.find("/fields/000003/conformation Dataset {37345, 3}"), std::string::npos)
      << ls.output;
  EXPECT_NE(ls.output.find("/fields/000003/particle_triangles"), std::string::npos);
  EXPECT_EQ(ls.output.find("/fields/000003/pressure"), std::string::npos);  // not asked for
  // per output: velocity mesh (2) + velocity + conformation, particle mesh (2); 4 outputs
  EXPECT_EQ(expect_xdmf_references_exist(out), 4 * (2 + 1 + 1 + 2));
  const Result newtonian =
      run("run " + kCoarseDkt + R"( --set 'output.fields=["conformation"]' --out )" +
          run_dir("no_conformation").string());
  EXPECT_EQ(newtonian.code, 2);
  EXPECT_NE(newtonian.output.find("needs a rheology with a stress field"), std::string::npos);
  fs::remove_all(out);
}

}  // namespace
