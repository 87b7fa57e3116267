#include "study/Study.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "io/ConfigError.hpp"
#include "io/JsonReader.hpp"
#include "io/RunRecord.hpp"
#include "study/Process.hpp"
#include "study/StudyConfig.hpp"
#include "study/StudyReport.hpp"
#include "study/StudyRunner.hpp"

namespace dlm::study {

using io::ConfigError;
using io::Json;
using io::utc_now;
using io::version_string;
using io::write_file_atomically;

namespace {

namespace fs = std::filesystem;

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : exe.parent_path();
}

/// scripts/plot_study.py: $DLMFD_SCRIPTS, then scripts/ beside the executable or a parent
/// folder of it, then beside the study file or a parent folder of it.
std::string find_plot_script(const std::string& study_file) {
  std::error_code ec;
  if (const char* d = std::getenv("DLMFD_SCRIPTS")) {
    const fs::path p = fs::path(d) / "plot_study.py";
    return fs::is_regular_file(p, ec) ? p.string() : "";
  }
  for (fs::path start : {executable_dir(), fs::absolute(study_file, ec).parent_path()}) {
    for (fs::path d = start; !d.empty(); d = d.parent_path()) {
      const fs::path p = d / "scripts" / "plot_study.py";
      if (fs::is_regular_file(p, ec)) return p.string();
      if (d == d.parent_path()) break;
    }
  }
  return "";
}

/// Runs `python script dir` with output to DIR/plot.log; returns "" on success, else why not.
std::string plot(const std::string& script, const std::string& dir) {
  std::string python;
  if (const char* p = std::getenv("DLMFD_PYTHON"))
    python = p;
  else if (access("/usr/bin/python3", X_OK) == 0)
    python = "/usr/bin/python3";
  else
    python = "python3";
  const std::string log = (fs::path(dir) / "plot.log").string();
  ChildSpec spec;
  spec.argv = {python, script, dir};
  spec.search_path = true;
  spec.stdout_file = spec.stderr_file = log;
  ChildExit exit;
  try {
    exit = wait_child(spawn(spec));
  } catch (const std::exception& e) {
    return e.what();
  }
  if (exit.exit_code == 0) return "";
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  if (exit.exit_code == 127 && last.empty()) return "cannot run " + python;
  return python + " " + script + ": " + (last.empty() ? "failed" : last) + " (see " + log + ")";
}

}  // namespace

int study_command(const StudyArgs& a) {
  if (!a.keys && a.file.empty()) throw ConfigError("command line", "study", "needs a study file");
  if (a.keys) {
    std::cout << study_reference_markdown();
    return 0;
  }
  // Everything is read and checked before anything is written.
  const StudyConfig study = load_study(a.file);
  const std::string dir = a.out.empty() ? "studies/" + study.name : a.out;
  const int jobs = a.jobs > 0 ? a.jobs : std::max(1, available_cpus() / study.threads);

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output folder " + dir + ": " + ec.message());
  {
    Json prov = Json::object();
    prov["dlmfd_version"] = version_string();
    prov["started"] = utc_now();
    prov["study_file"] = study.file;
    prov["scene_file"] = study.scene_file;
    prov["jobs"] = jobs;
    prov["study"] = Json::parse(study.text);
    write_file_atomically((fs::path(dir) / "study.json").string(), prov.dump(2) + "\n");
  }
  StudyRunner runner(study, dir, jobs, a.force, a.quiet);
  const std::vector<RunOutcome> outcomes = runner.run();
  std::vector<std::string> run_dirs;
  for (std::size_t i = 0; i < study.runs.size(); ++i) run_dirs.push_back(runner.run_dir(i));
  const StudyResults results = evaluate_study(study, outcomes, run_dirs);
  write_study_tables(study, outcomes, results, dir);
  for (const auto& w : results.warnings) std::cerr << "warning: " << w << "\n";

  fs::remove(fs::path(dir) / "study.png", ec);  // never leave a plot of an earlier study
  const std::string script = find_plot_script(study.file);
  const std::string why =
      script.empty() ? "scripts/plot_study.py not found (set DLMFD_SCRIPTS)" : plot(script, dir);
  std::size_t failed = 0;
  for (const auto& o : outcomes) failed += o.status != "done";
  if (!a.quiet) {
    std::cerr << "study " << study.name << ": " << study.runs.size() - failed << " of "
              << study.runs.size() << " runs finished";
    if (failed > 0) std::cerr << " (" << failed << " failed or not run: see study.csv)";
    std::cerr << "; " << (fs::path(dir) / "study.csv").string() << ", orders.csv, study.md";
    std::cerr << (why.empty() ? ", study.png" : "") << "\n";
  }
  if (!why.empty()) std::cerr << "study: study.png skipped: " << why << "\n";
  return runner.interrupted() ? 1 : 0;
}

}  // namespace dlm::study
