/// \file main.cpp
/// The `dlmfd` command line (CLI11): run, check, keys, study, with `dlmfd --help`,
/// `dlmfd COMMAND --help` and `dlmfd --version`. Exit codes (DESIGN.md section 3): 0 done,
/// 2 bad input or bad usage (the message names the option; nothing written), 3 numerical
/// failure (last good state saved), 1 anything else.

#include <unistd.h>

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/RunDriver.hpp"
#include "core/Parallel.hpp"
#include "coupler/Scene.hpp"
#include "coupler/TimeLoop.hpp"
#include "io/ConfigError.hpp"
#include "io/RunRecord.hpp"
#include "io/SceneConfig.hpp"
#include "study/Study.hpp"

namespace {

using dlm::io::ConfigError;

struct SceneArgs {
  std::string scene;
  std::string out;
  std::string restart;
  bool force = false;
  bool quiet = false;
  std::vector<std::string> overrides;
};

/// The arguments of `run`: SCENE, --out, --force, --quiet, --restart and `--set key.path=value`
/// (repeatable; `--set=key.path=value` too: CLI11 splits at the first '='; one value per
/// occurrence, so a scene file after it is not taken as a second value). `check` takes the same
/// command line, so that a script can check what it is about to run, and ignores all but SCENE
/// and --set (`run_only` false: those options are hidden from its --help).
void add_scene_options(CLI::App& command, SceneArgs& a, bool run_only) {
  const std::string group = run_only ? "Options" : "";  // "": hidden
  command.add_option("SCENE", a.scene, "scene file (JSON)")->required();
  command.add_option("--out", a.out, "output folder (default: output.dir, else runs/<name>)")
      ->type_name("DIR")
      ->group(group);
  command.add_flag("--force", a.force, "overwrite a previous run in the output folder")
      ->group(group);
  command.add_flag("--quiet", a.quiet, "no progress lines")->group(group);
  command
      .add_option("--restart", a.restart,
                  "continue exactly from a checkpoint (only time.end and output may differ)")
      ->type_name("DIR/checkpoint.h5")
      ->group(group);
  command
      .add_option("--set", a.overrides,
                  "override a scene key, e.g. fluid.h=0.02 or particles.list.0.x=0.5 (the value "
                  "is JSON, else a string); repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  command.allow_extras();
}

/// Whatever CLI11 left over (extras are allowed so that the messages keep dlmfd's form): the
/// first one is an unknown option or a second positional argument.
void refuse_extras(const CLI::App& command, const std::string& what) {
  const auto extra = command.remaining();
  if (extra.empty()) return;
  const std::string& s = extra.front();
  if (!s.empty() && s[0] == '-')
    throw ConfigError("command line", s,
                      "unknown option (dlmfd " + command.get_name() + " --help lists them)");
  throw ConfigError("command line", s, "only one " + what + " may be given");
}

int cmd_check(const SceneArgs& a) {
  const auto config = dlm::io::load_scene(a.scene, a.overrides);
  for (const auto& w : config.warnings) std::cerr << "warning: " << w << "\n";
  std::cout << config.resolved_json << "\n";
  // What a run of this scene would build and store (stderr: stdout stays the scene JSON).
  std::cerr << "a run builds:\n";
  for (const auto& m : dlm::coupler::plan_scene(config.scene)) std::cerr << "  " << m << "\n";
  return 0;
}

int cmd_run(const SceneArgs& a) {
  namespace fs = std::filesystem;
  const auto config = dlm::io::load_scene(a.scene, a.overrides);
  const bool root = dlm::core::parallel::is_root();
  if (root)
    for (const auto& w : config.warnings) std::cerr << "warning: " << w << "\n";
  std::string dir = !a.out.empty()               ? a.out
                    : !config.output.dir.empty() ? config.output.dir
                                                 : "runs/" + config.scene.name;
  dlm::app::RunControl control{dir, a.quiet, std::nullopt};
  if (!a.restart.empty()) {  // checked before anything is written
    control.restart = dlm::io::read_checkpoint(a.restart);
    // The checkpoint's scene read again by this reader: keys added since it was written take
    // their defaults, which keep the behaviour of the version that wrote it (a checkpoint of an
    // older version restarts). A scene this reader refuses is compared as written.
    std::string saved = control.restart->resolved_json;
    try {
      saved = dlm::io::parse_scene(saved, a.scene).resolved_json;
    } catch (const ConfigError&) {
    }
    const auto diff = dlm::io::restart_differences(saved, config.resolved_json);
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
  if (root) {  // the root process writes (core/Parallel.hpp)
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create output folder " + dir + ": " + ec.message());
  }

  return dlm::app::run_scene(config, control);
}

/// Parses the command line and runs the command. Usage errors CLI11 finds are printed here
/// ("error: command line: <option>: <rule>", exit code 2); ours throw ConfigError.
int dlmfd(int argc, char** argv) {
  CLI::App app(
      "dlmfd: rigid particles in viscous and viscoelastic fluids by the distributed-"
      "Lagrange-multiplier / fictitious-domain method (README.md)",
      "dlmfd");
  app.set_version_flag("--version", "dlmfd " + dlm::io::version_string());
  app.allow_extras();
  app.footer(
      "Exit codes: 0 done; 2 bad input or usage (nothing written); 3 numerical failure (the "
      "last good state is saved); 1 anything else.");

  SceneArgs run_args;
  CLI::App* run = app.add_subcommand("run", "run a scene: writes runs/<name>/ (or --out DIR)");
  add_scene_options(*run, run_args, true);

  SceneArgs check_args;
  CLI::App* check = app.add_subcommand(
      "check", "validate a scene; print the resolved scene and (stderr) what a run builds");
  add_scene_options(*check, check_args, false);

  CLI::App* keys = app.add_subcommand("keys", "print the scene key reference (Markdown)");
  keys->allow_extras();

  dlm::study::StudyArgs study_args;
  CLI::App* study = app.add_subcommand(
      "study", "error-vs-run-time ladder of one scene (STUDY.json; docs/studies.md)");
  study->add_option("STUDY", study_args.file, "study file (JSON)");
  study->add_option("--out", study_args.out, "output folder (default: studies/<study name>)")
      ->type_name("DIR");
  study
      ->add_option("-j,--jobs", study_args.jobs,
                   "runs at a time, 1 to 4096 (default: CPUs / the study's threads per run)")
      ->type_name("N")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            std::size_t used = 0;
            int n = 0;
            try {
              n = std::stoi(v, &used);
            } catch (const std::exception&) {
              used = 0;
            }
            if (used != v.size() || n < 1 || n > 4096)
              return "must be an integer in [1, 4096], got '" + v + "'";
            return "";
          },
          ""));  // no description: the type shows as N
  study->add_flag("--force", study_args.force, "run again where a completed identical run exists");
  study->add_flag("--quiet", study_args.quiet, "no progress lines");
  study->add_flag("--keys", study_args.keys, "print the STUDY.json key reference (Markdown)");
  study->allow_extras();

  // CLI11 would take what follows "--" as positional arguments (and drop extra ones); dlmfd
  // never did.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--")
      throw ConfigError("command line", "--", "unknown option (dlmfd --help lists them)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success))
      return app.exit(e);  // --help (of the command given), --version: stdout, exit code 0
    const auto given = app.get_subcommands();
    std::cerr << "error: command line: " << e.what() << " (dlmfd "
              << (given.empty() ? "" : given.front()->get_name() + " ") << "--help)\n";
    return 2;
  }

  if (run->parsed()) {
    refuse_extras(*run, "scene file");
    return cmd_run(run_args);
  }
  if (check->parsed()) {
    refuse_extras(*check, "scene file");
    return cmd_check(check_args);
  }
  if (keys->parsed()) {
    refuse_extras(*keys, "command");
    std::cout << dlm::io::config_reference_markdown();
    return 0;
  }
  if (study->parsed()) {
    refuse_extras(*study, "study file");
    return dlm::study::study_command(study_args);
  }
  const auto extra = app.remaining();
  if (extra.empty())
    throw ConfigError("command line", "dlmfd",
                      "no command given (run, check, keys, study; --help)");
  if (!extra.front().empty() && extra.front()[0] == '-')
    throw ConfigError("command line", extra.front(), "unknown option (dlmfd --help lists them)");
  throw ConfigError("command line", extra.front(),
                    "unknown command; the commands are run, check, keys and study (dlmfd --help)");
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
  // Under mpirun every process runs the command (core/Parallel.hpp); the root writes.
  dlm::core::parallel::initialize(&argc, &argv);
  try {
    return dlmfd(argc, argv);
  } catch (const ConfigError& e) {  // the same on every process: said once
    if (dlm::core::parallel::is_root()) std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    // Possibly this process alone (the root's output): end the others, which would wait.
    dlm::core::parallel::abort_others(1);
    return 1;
  }
}
