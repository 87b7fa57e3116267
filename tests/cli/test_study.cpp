// End-to-end tests of `dlmfd study`: bad study input is refused with exit code 2, the JSON path
// and the rule, and nothing written; tiny ladders (a pure-fluid dt ladder against the exact
// Poiseuille profile, a dry-particle K ladder against its finest run) give one CSV row per run
// with metric values recomputed here from the runs' own CSV files, the observed order of the
// first-order splitting, a failed child recorded as failed, and reuse of completed runs.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "study/StudyConfig.hpp"
#include "tests/cli/Shell.hpp"

namespace {

namespace fs = std::filesystem;

using dlm::test::Result;
using dlm::test::shell;

Result study(const std::string& args, const std::string& env = "") {
  return shell(env + " " + std::string(DLMFD_BINARY) + " study " + args);
}

using Row = std::map<std::string, std::string>;

/// Splits one CSV line (cells may be quoted, RFC 4180).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      cells.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

std::vector<Row> read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  const auto header = split_csv(line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const auto cells = split_csv(line);
    EXPECT_EQ(cells.size(), header.size()) << line;
    Row r;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) r[header[i]] = cells[i];
    rows.push_back(r);
  }
  return rows;
}

const Row& row_of(const std::vector<Row>& rows, const std::string& run) {
  for (const auto& r : rows)
    if (r.at("run") == run) return r;
  ADD_FAILURE() << "no row for run " << run;
  static const Row empty;
  return empty;
}

/// Numeric rows of a run's CSV file (header skipped).
std::vector<std::vector<double>> numbers(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> r;
    for (const auto& c : split_csv(line)) r.push_back(std::stod(c));
    rows.push_back(r);
  }
  return rows;
}

class Study : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dlmfd_study_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& text, const std::string& name = "study.json") {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  /// Expects `dlmfd study` to refuse the study text: exit 2, the path and the rule named,
  /// nothing written.
  void expect_refused(const std::string& text, const std::string& path, const std::string& rule,
                      const std::string& extra = "") {
    const fs::path out = dir_ / "out";
    const Result r = study(write(text) + " --out " + out.string() + " " + extra);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("study.json"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(path), std::string::npos) << "expected " << path << " in " << r.output;
    EXPECT_NE(r.output.find(rule), std::string::npos) << "expected " << rule << " in " << r.output;
    EXPECT_FALSE(fs::exists(out)) << "something was written for a refused study";
  }

  fs::path dir_;
};

const std::string kConfigs = std::string(DLMFD_SOURCE_DIR) + "/configs/";

// Plane Poiseuille flow (configs/poiseuille.json) on the 1/8 mesh to its steady state: the
// exact profile is u = 4 y (1 - y); the split scheme's steady state carries an O(dt) error.
std::string fluid_study(const std::string& extra_family = "") {
  return R"({
  "description": "dt ladder against the exact Poiseuille profile",
  "scene": ")" +
         kConfigs +
         R"(poiseuille.json",
  "set": {"output.fields": [], "time.end": 3.0, "output.every": 100000, "fluid.h": 0.125},
  "families": [
    {"name": "dt", "parameter": "time.dt",
     "runs": [{"time.dt": 0.04}, {"time.dt": 0.02}, {"time.dt": 0.01}]})" +
         extra_family + R"(
  ],
  "metrics": [
    {"name": "u_mid", "kind": "probe", "probe": "mid_channel", "quantity": "u",
     "statistic": "point", "point": [2, 0.5], "reference": "exact", "exact": 1.0},
    {"name": "u_profile", "kind": "probe", "probe": "mid_channel", "quantity": "u",
     "statistic": "profile", "reference": "exact",
     "exact_polynomial": [{"power": 1, "coefficient": 4}, {"power": 2, "coefficient": -4}]}
  ]
})";
}

TEST_F(Study, BadInputIsRefusedWithPathAndRule) {
  const std::string good = fluid_study();
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
  };
  expect_refused(edit("\"parameter\"", "\"paramter\""), "/families/0/paramter",
                 "did you mean 'parameter'?");
  expect_refused(edit("\"statistic\": \"point\"", "\"statistic\": \"pont\""),
                 "/metrics/0/statistic", "unknown value 'pont'");
  expect_refused(edit("{\"time.dt\": 0.02}", "{\"fluid.h\": 0.3}"), "/families/0/runs/1",
                 "/fluid/h: lx / h");  // the scene rule, through the run's path
  expect_refused(edit("\"exact\": 1.0", "\"error\": \"relative\""), "/metrics/0/exact",
                 "reference exact needs the exact value");
  expect_refused(edit("\"probe\": \"mid_channel\"", "\"probe\": \"centre\""), "/metrics/0/probe",
                 "no probe named 'centre'");
  expect_refused(
      edit("\"statistic\": \"point\"", "\"families\": [\"dtt\"], \"statistic\": \"point\""),
      "/metrics/0/families/0", "unknown value 'dtt'; valid: 'dt'");
  expect_refused(edit("\"name\": \"dt\"", "\"name\": \"d t\""), "/families/0/name",
                 "letters, digits");
  expect_refused(edit("poiseuille.json", "nope.json"), "/scene", "no scene file");
  expect_refused(edit("\"time.end\": 3.0", "\"time.end\": 3.0, \"time.end\": 4.0"), "(scene)",
                 "appears twice");
  expect_refused(edit("\"runs\": [{\"time.dt\": 0.04}, {\"time.dt\": 0.02}, {\"time.dt\": 0.01}]",
                      "\"runs\": []"),
                 "/families/0/runs", "at least one run");
  const Result jobs = study(write(good) + " --out " + (dir_ / "out").string() + " --jobs 0");
  EXPECT_EQ(jobs.code, 2) << jobs.output;
  EXPECT_NE(jobs.output.find("--jobs: must be an integer"), std::string::npos) << jobs.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  expect_refused(edit("\"metrics\": [", "\"metrics\": [], \"m\": ["), "/metrics",
                 "at least one metric");
  const std::string particle_metric =
      R"({"name": "x", "kind": "particle", "quantity": "x", "statistic": "end"})";
  expect_refused(edit(R"({"name": "u_mid")", particle_metric + R"(, {"name": "u_mid")"),
                 "/metrics/0/kind", "the scene has no particles");
}

TEST_F(Study, FluidDtLadderMatchesTheRunsAndIsFirstOrderAndRecordsAFailedRun) {
  // A fourth run with max_speed below the inflow speed fails in its first step (exit code 3).
  const std::string text = fluid_study(R"(,
    {"name": "broken", "runs": [{"fluid.max_speed": 0.5}]})");
  const fs::path out = dir_ / "out";
  const Result r = study(write(text) + " --out " + out.string() + " --jobs 2",
                         "DLMFD_SCRIPTS=" + (dir_ / "no_scripts").string());
  ASSERT_EQ(r.code, 0) << r.output;  // a failed run is a result, not a failure of the study
  EXPECT_NE(r.output.find("study.png skipped"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "study.png"));
  const auto rows = read_csv(out / "study.csv");
  ASSERT_EQ(rows.size(), 4u);
  const Row& broken = row_of(rows, "broken-0");
  EXPECT_EQ(broken.at("status"), "failed");
  EXPECT_EQ(broken.at("exit_code"), "3");
  EXPECT_EQ(broken.at("u_mid_error"), "");
  EXPECT_NE(broken.at("message").find("max_speed"), std::string::npos);

  std::vector<double> dt, err;
  for (const char* run : {"dt-0", "dt-1", "dt-2"}) {
    const Row& row = row_of(rows, run);
    EXPECT_EQ(row.at("status"), "done");
    EXPECT_EQ(row.at("reused"), "no");
    EXPECT_GT(std::stod(row.at("wall_seconds")), 0.0);
    EXPECT_GT(std::stod(row.at("peak_rss_mb")), 1.0);
    EXPECT_EQ(std::stod(row.at("time.dt")), std::stod(row.at("p")));
    EXPECT_EQ(std::stol(row.at("steps")), std::lround(3.0 / std::stod(row.at("time.dt"))));
    // The metrics, recomputed from the run's probe: its last output block.
    const auto probe = numbers(out / "runs" / run / "probes" / "mid_channel.csv");
    const double t_last = probe.back()[0];
    double u_mid = NAN, profile_err = 0.0;
    for (const auto& p : probe) {
      if (p[0] != t_last) continue;
      if (std::abs(p[2] - 0.5) < 1e-12) u_mid = p[3];
      profile_err = std::max(profile_err, std::abs(p[3] - 4.0 * p[2] * (1.0 - p[2])));
    }
    EXPECT_DOUBLE_EQ(t_last, 3.0);
    EXPECT_NEAR(std::stod(row.at("u_mid")), u_mid, 1e-9);
    EXPECT_NEAR(std::stod(row.at("u_mid_error")), std::abs(u_mid - 1.0), 1e-9);
    EXPECT_NEAR(std::stod(row.at("u_profile_error")), profile_err, 1e-9);
    EXPECT_EQ(row.at("u_mid_reference"), "exact");
    dt.push_back(std::stod(row.at("time.dt")));
    err.push_back(std::abs(u_mid - 1.0));
  }
  // Marchuk-Yanenko splitting is first order in dt: the least-squares slope of log e vs log dt.
  double xm = 0, ym = 0, sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < 3; ++i) xm += std::log(dt[i]) / 3, ym += std::log(err[i]) / 3;
  for (std::size_t i = 0; i < 3; ++i)
    sxy += (std::log(dt[i]) - xm) * (std::log(err[i]) - ym),
        sxx += (std::log(dt[i]) - xm) * (std::log(dt[i]) - xm);
  const double slope = sxy / sxx;
  EXPECT_NEAR(slope, 1.0, 0.1);
  bool found = false;
  for (const auto& o : read_csv(out / "orders.csv"))
    if (o.at("family") == "dt" && o.at("metric") == "u_mid") {
      found = true;
      EXPECT_NEAR(std::stod(o.at("order")), slope, 1e-3);
      EXPECT_EQ(o.at("points"), "3");
      EXPECT_EQ(o.at("parameter"), "time.dt");
    }
  EXPECT_TRUE(found);
  const std::string md = [&] {
    std::ifstream in(out / "study.md");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  EXPECT_NE(md.find("| dt-2 | time.dt = 0.01 | done |"), std::string::npos) << md;
  EXPECT_NE(md.find("| broken-0 | fluid.max_speed = 0.5 | failed |"), std::string::npos) << md;
}

TEST_F(Study, DryKLadderAgainstTheFinestRunAndReuse) {
  // configs/dry_head_on.json with dt = 0.005: the collision spans a few steps, resolved by K
  // sub-steps; errors against the K = 64 run (the family's last, its reference).
  const std::string text = R"({
  "scene": ")" + kConfigs + R"(dry_head_on.json",
  "set": {"time.dt": 0.005, "time.end": 0.3, "output.every": 1},
  "families": [
    {"name": "K", "parameter": "particles.integrator.substeps", "inverse": true,
     "runs": [{"particles.integrator.substeps": 4}, {"particles.integrator.substeps": 8},
              {"particles.integrator.substeps": 64}]}
  ],
  "metrics": [
    {"name": "pos", "kind": "particle", "body": -1, "quantity": "position",
     "statistic": "trajectory", "until": 0.25},
    {"name": "speed", "kind": "particle", "body": 1, "quantity": "speed", "statistic": "mean",
     "window": [0.1, 0.3], "error": "relative"},
    {"name": "kiss", "kind": "event", "event": "kissing", "body": 0, "other": 1}
  ]
})";
  const fs::path out = dir_ / "out";
  const std::string file = write(text);
  const Result r = study(file + " --out " + out.string() + " --jobs 1 --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = read_csv(out / "study.csv");
  ASSERT_EQ(rows.size(), 3u);
  // Body series of each run: rows t,id,x,y,theta,u,v,omega.
  auto series = [&](const std::string& run, int id) {
    std::vector<std::vector<double>> s;
    for (const auto& row : numbers(out / "runs" / run / "particles.csv"))
      if (static_cast<int>(row[1]) == id) s.push_back(row);
    return s;
  };
  const auto ref0 = series("K-2", 0), ref1 = series("K-2", 1);
  auto mean_speed = [](const std::vector<std::vector<double>>& s) {
    double integral = 0.0;  // trapezoidal rule over [0.1, 0.3] (output times fall on both ends)
    for (std::size_t i = 1; i < s.size(); ++i)
      if (s[i - 1][0] >= 0.1 - 1e-9 && s[i][0] <= 0.3 + 1e-9)
        integral += 0.5 * (std::hypot(s[i][5], s[i][6]) + std::hypot(s[i - 1][5], s[i - 1][6])) *
                    (s[i][0] - s[i - 1][0]);
    return integral / 0.2;
  };
  const double ref_speed = mean_speed(ref1);
  std::vector<double> pos_err;
  for (const char* run : {"K-0", "K-1"}) {
    const auto s0 = series(run, 0), s1 = series(run, 1);
    ASSERT_EQ(s0.size(), ref0.size());  // same dt: the same output times
    double e = 0.0;
    for (std::size_t i = 0; i < s0.size() && s0[i][0] <= 0.25 + 1e-9; ++i)
      e = std::max({e, std::hypot(s0[i][2] - ref0[i][2], s0[i][3] - ref0[i][3]),
                    std::hypot(s1[i][2] - ref1[i][2], s1[i][3] - ref1[i][3])});
    const Row& row = row_of(rows, run);
    EXPECT_NEAR(std::stod(row.at("pos_error")), e, 1e-12 + 1e-9 * e) << run;
    EXPECT_EQ(row.at("pos_reference"), "K-2");
    const double sp = mean_speed(s1);
    EXPECT_NEAR(std::stod(row.at("speed")), sp, 1e-9 * sp) << run;
    EXPECT_NEAR(std::stod(row.at("speed_error")), std::abs(sp - ref_speed) / ref_speed,
                1e-12 + 1e-6 * std::abs(sp - ref_speed) / ref_speed)
        << run;
    pos_err.push_back(e);
  }
  EXPECT_GT(pos_err[0], pos_err[1]);  // more sub-steps, closer to the reference
  EXPECT_GT(pos_err[1], 0.0);
  // the kissing time (first minimum of the gap) lies inside the run, the closest approach
  const double kiss = std::stod(row_of(rows, "K-2").at("kiss"));
  EXPECT_GT(kiss, 0.1);
  EXPECT_LT(kiss, 0.2);
  EXPECT_EQ(row_of(rows, "K-2").at("pos_error"), "0");

  // Again: every run is reused (same resolved scene), with the same numbers.
  const Result again = study(file + " --out " + out.string() + " --jobs 1");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("K-1: reused"), std::string::npos) << again.output;
  const auto rows2 = read_csv(out / "study.csv");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows2[i].at("reused"), "yes");
    EXPECT_EQ(rows2[i].at("pos_error"), rows[i].at("pos_error"));
    EXPECT_EQ(rows2[i].at("wall_seconds"), rows[i].at("wall_seconds"));
  }
  // A changed ladder entry is run again, the others are kept; --force runs everything again.
  std::string edited = text;
  edited.replace(edited.find("substeps\": 8}"), 13, "substeps\": 16}");
  const std::string edited_file = write(edited);
  ASSERT_EQ(study(edited_file + " --out " + out.string() + " --jobs 1 --quiet").code, 0);
  const auto rows3 = read_csv(out / "study.csv");
  EXPECT_EQ(row_of(rows3, "K-0").at("reused"), "yes");
  EXPECT_EQ(row_of(rows3, "K-1").at("reused"), "no");
  EXPECT_EQ(row_of(rows3, "K-1").at("particles.integrator.substeps"), "16");
  EXPECT_EQ(row_of(rows3, "K-2").at("reused"), "yes");
  ASSERT_EQ(study(edited_file + " --out " + out.string() + " --jobs 1 --quiet --force").code, 0);
  for (const auto& row : read_csv(out / "study.csv")) EXPECT_EQ(row.at("reused"), "no");
}

TEST_F(Study, PlotIsWrittenWhenMatplotlibIsThere) {
  if (shell("/usr/bin/python3 -c 'import matplotlib'").code != 0)
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  const fs::path out = dir_ / "out";
  const Result r = study(write(fluid_study()) + " --out " + out.string() + " --quiet",
                         "DLMFD_SCRIPTS=" + std::string(DLMFD_SOURCE_DIR) + "/scripts");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("skipped"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(out / "study.png"));
  EXPECT_GT(fs::file_size(out / "study.png"), 10000u);
}

TEST(StudyConfigs, EveryShippedStudyIsValid) {
  // configs/studies/*.json: the study and every run's scene pass all checks (nothing is run).
  int n = 0;
  for (const auto& e : fs::directory_iterator(std::string(DLMFD_SOURCE_DIR) + "/configs/studies")) {
    if (e.path().extension() != ".json") continue;
    EXPECT_NO_THROW({
      const auto s = dlm::study::load_study(e.path().string());
      EXPECT_GE(s.runs.size(), 4u) << e.path();
      EXPECT_FALSE(s.description.empty()) << e.path();
    }) << e.path();
    ++n;
  }
  EXPECT_EQ(n, 9);
}

TEST(StudyKeys, DocsStudiesMdHoldsTheGeneratedKeyReference) {
  std::ifstream in(std::string(DLMFD_SOURCE_DIR) + "/docs/studies.md");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find(dlm::study::study_reference_markdown()), std::string::npos)
      << "docs/studies.md is out of date: paste `dlmfd study --keys` into its key section";
}

}  // namespace
