/// \file main.cpp
/// The `dlmfd` command line: run, check, keys, study. Exit codes (DESIGN.md section 3): 0 done,
/// 2 bad input (nothing written), 3 numerical failure (last good state saved), 1 anything else.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/RunDriver.hpp"
#include "coupler/Scene.hpp"
#include "coupler/TimeLoop.hpp"
#include "io/ConfigError.hpp"
#include "io/RunRecord.hpp"
#include "io/SceneConfig.hpp"
#include "study/Study.hpp"

namespace {

using dlm::io::ConfigError;

constexpr const char* kUsage =
    "usage:\n"
    "  dlmfd run   SCENE.json [--out DIR] [--force] [--quiet] [--set key.path=value]...\n"
    "              [--restart DIR/checkpoint.h5]   continue a run exactly\n"
    "  dlmfd check SCENE.json [--set key.path=value]...   validate, print the resolved scene\n"
    "                                                     and (stderr) what a run builds\n"
    "  dlmfd keys                                         print the scene key reference\n"
    "  dlmfd study STUDY.json [--out DIR] [--jobs N] [--force] [--quiet]   error-vs-run-time\n"
    "              ladder (dlmfd study --keys: the STUDY.json key reference)\n"
    "  dlmfd --version | --help\n";

struct Args {
  std::string command;
  std::string scene;
  std::string out;
  std::string restart;
  bool force = false;
  bool quiet = false;
  std::vector<std::string> overrides;
};

Args parse_args(int argc, char** argv) {
  Args a;
  if (argc < 2) throw ConfigError("command line", "", std::string("no command given\n") + kUsage);
  a.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&](const char* flag) {
      if (i + 1 >= argc) throw ConfigError("command line", flag, "needs a value");
      return std::string(argv[++i]);
    };
    if (s == "--out") {
      a.out = value("--out");
    } else if (s == "--set") {
      a.overrides.push_back(value("--set"));
    } else if (s.rfind("--set=", 0) == 0) {
      a.overrides.push_back(s.substr(6));
    } else if (s == "--restart") {
      a.restart = value("--restart");
    } else if (s == "--quiet") {
      a.quiet = true;
    } else if (s == "--force") {
      a.force = true;
    } else if (!s.empty() && s[0] == '-') {
      throw ConfigError("command line", s, std::string("unknown option\n") + kUsage);
    } else if (a.scene.empty()) {
      a.scene = s;
    } else {
      throw ConfigError("command line", s, "only one scene file may be given");
    }
  }
  return a;
}

int cmd_check(const Args& a) {
  const auto config = dlm::io::load_scene(a.scene, a.overrides);
  for (const auto& w : config.warnings) std::cerr << "warning: " << w << "\n";
  std::cout << config.resolved_json << "\n";
  // What a run of this scene would build and store (stderr: stdout stays the scene JSON).
  std::cerr << "a run builds:\n";
  for (const auto& m : dlm::coupler::Scene::plan(config.scene)) std::cerr << "  " << m << "\n";
  return 0;
}

int cmd_run(const Args& a) {
  namespace fs = std::filesystem;
  const auto config = dlm::io::load_scene(a.scene, a.overrides);
  for (const auto& w : config.warnings) std::cerr << "warning: " << w << "\n";
  std::string dir = !a.out.empty()               ? a.out
                    : !config.output.dir.empty() ? config.output.dir
                                                 : "runs/" + config.scene.name;
  dlm::app::RunControl control{dir, a.quiet, std::nullopt};
  if (!a.restart.empty()) {  // checked before anything is written
    control.restart = dlm::io::read_checkpoint(a.restart);
    const auto diff =
        dlm::io::restart_differences(control.restart->resolved_json, config.resolved_json);
    if (!diff.empty()) {
      std::string what;
      for (std::size_t i = 0; i < diff.size() && i < 10; ++i) what += "\n  " + diff[i];
      throw ConfigError(a.restart, "--restart",
                        "the checkpoint belongs to a different scene (only time.end and output may "
                        "change):" +
                            what);
    }
    const long n_steps = dlm::coupler::n_steps(config.scene.time);
    if (control.restart->state.step >= n_steps)
      throw ConfigError(a.restart, "/time/end",
                        "the checkpoint is at step " + std::to_string(control.restart->state.step) +
                            ", already at or past the end; extend it with --set time.end=...");
    std::error_code same_ec;
    const fs::path ck_dir = fs::path(a.restart).parent_path().empty()
                                ? fs::path(".")
                                : fs::path(a.restart).parent_path();
    if (fs::equivalent(ck_dir, dir, same_ec))
      throw ConfigError("command line", "--out",
                        "a restart writes a new output folder; choose one with --out (the "
                        "checkpoint's folder keeps the first part of the run)");
  }
  std::error_code ec;
  if (fs::exists(fs::path(dir) / "run.json", ec) && !a.force)
    throw ConfigError("command line", dir,
                      "output folder holds a previous run; pass --force to overwrite it or --out "
                      "to choose another folder");
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output folder " + dir + ": " + ec.message());

  return dlm::app::run_scene(config, control);
}

}  // namespace

int main(int argc, char** argv) {
  // OpenMP threads that spin while waiting make a loaded or shared 2-core machine up to 10x
  // slower (measured on small meshes). libgomp reads OMP_WAIT_POLICY before main, so set it
  // and start again once; a user's own setting is kept.
  if (std::getenv("OMP_WAIT_POLICY") == nullptr) {
    setenv("OMP_WAIT_POLICY", "passive", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: then run with the default
  }
  try {
    if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
      std::cout << kUsage;
      return 0;
    }
    if (argc >= 2 && std::string(argv[1]) == "--version") {
      std::cout << "dlmfd " << dlm::io::version_string() << "\n";
      return 0;
    }
    if (argc >= 2 && std::string(argv[1]) == "study")  // study/Study.hpp
      return dlm::study::study_command(std::vector<std::string>(argv + 2, argv + argc));
    const Args a = parse_args(argc, argv);
    if (a.command == "keys") {
      std::cout << dlm::io::config_reference_markdown();
      return 0;
    }
    if (a.command != "run" && a.command != "check")
      throw ConfigError("command line", a.command, std::string("unknown command\n") + kUsage);
    if (a.scene.empty()) throw ConfigError("command line", a.command, "needs a scene file");
    return a.command == "check" ? cmd_check(a) : cmd_run(a);
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
