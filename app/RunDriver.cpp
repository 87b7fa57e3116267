#include "app/RunDriver.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include "app/Progress.hpp"
#include "core/Parallel.hpp"
#include "coupler/Scene.hpp"
#include "coupler/TimeLoop.hpp"
#include "fluid/FluidSolver.hpp"
#include "io/FieldWriter.hpp"
#include "io/ProbeWriter.hpp"
#include "io/RunRecord.hpp"
#include "io/TrajectoryWriter.hpp"
#include "particles/ParticleSystem.hpp"
#include "study/Process.hpp"

namespace dlm::app {

namespace fs = std::filesystem;
using io::FieldWriter;
using io::ProbeWriter;
using io::RunRecord;
using io::TrajectoryWriter;
using io::utc_now;
using io::write_checkpoint;
using io::write_run_record;

namespace {

using Clock = std::chrono::steady_clock;

/// Everything `dlmfd run` writes per step and per output step: steps.csv, particles.csv,
/// fields.h5 + fields.xdmf, probes, checkpoint.h5 (and, on a failure, the last good state).
class RunOutputs final : public coupler::StepObserver {
 public:
  RunOutputs(const io::SceneConfig& config, const std::string& dir, const coupler::Scene& scene)
      : resolved_json_(config.resolved_json),
        checkpoint_((fs::path(dir) / "checkpoint.h5").string()),
        checkpoint_every_(config.output.checkpoint_every) {
    if (scene.has_particles())
      trajectories_ = std::make_unique<TrajectoryWriter>(
          (fs::path(dir) / "particles.csv").string(),
          scene.particles().periodic(0) || scene.particles().periodic(1));
    if (scene.has_particles() || (scene.has_fluid() && !config.output.fields.empty()))
      fields_ = std::make_unique<FieldWriter>(dir, scene, config.output.fields);
    if (scene.has_fluid() && !config.output.probes.empty())
      probes_ = std::make_unique<ProbeWriter>(dir, config.output.probes);
    // steps.csv: one line per step (solver iterations, rigidity residual, wall time).
    steps_.open((fs::path(dir) / "steps.csv").string(), std::ios::trunc);
    steps_ << "step,t,stokes_iterations,stokes_residual,rigidity_residual,rigidity_iterations,"
              "wall_seconds\n";
  }

  void on_start(const coupler::Scene& scene) override { write_outputs(scene); }
  void on_step(const coupler::Scene& scene, double seconds) override {
    char row[256];
    const bool f = scene.has_fluid(), both = f && scene.has_particles();
    std::snprintf(row, sizeof row, "%ld,%.17g,%d,%.3e,%.3e,%ld,%.6f\n", scene.step_index(),
                  scene.time(), f ? scene.fluid().statistics().stokes_iterations : 0,
                  f ? scene.fluid().statistics().stokes_residual : 0.0,
                  both ? scene.last_rigidity_residual() : 0.0,
                  both ? scene.last_rigidity_iterations() : 0L, seconds);
    steps_ << row;
  }
  void on_output(const coupler::Scene& scene) override {
    write_outputs(scene);
    steps_.flush();
  }
  void on_failure(const coupler::Scene& /*scene*/, const coupler::SceneState& last_good,
                  const std::string& /*message*/) override {
    write_checkpoint(checkpoint_, last_good, resolved_json_);
  }

  /// The final state's checkpoint if the last output did not write it (output.checkpoint_every).
  void finish(const coupler::Scene& scene) {
    if (checkpoint_step_ != scene.step_index()) write_state(scene);
  }
  /// Seconds spent writing, by output kind (run.json).
  const std::map<std::string, double>& seconds() const { return seconds_; }
  long checkpoints() const { return checkpoints_; }

 private:
  template <class F>
  void timed(const char* what, F&& f) {
    const auto t0 = Clock::now();
    f();
    seconds_[what] += std::chrono::duration<double>(Clock::now() - t0).count();
  }
  void write_state(const coupler::Scene& scene) {
    timed("checkpoint", [&] { write_checkpoint(checkpoint_, scene.state(), resolved_json_); });
    checkpoint_step_ = scene.step_index();
    ++checkpoints_;
  }
  void write_outputs(const coupler::Scene& scene) {
    if (trajectories_)
      timed("particles", [&] {
        trajectories_->write(scene.particles(), scene.hydrodynamic_loads(), scene.time());
      });
    if (fields_) timed("fields", [&] { fields_->write(scene); });
    if (probes_) timed("probes", [&] { probes_->write(scene.fluid(), scene.time()); });
    if (checkpoint_every_ == 0 || scene.step_index() % checkpoint_every_ == 0) write_state(scene);
  }

  std::string resolved_json_;
  std::string checkpoint_;
  int checkpoint_every_;
  long checkpoint_step_ = -1;  ///< step of the last checkpoint written
  long checkpoints_ = 0;
  std::map<std::string, double> seconds_;
  std::unique_ptr<TrajectoryWriter> trajectories_;
  std::unique_ptr<FieldWriter> fields_;
  std::unique_ptr<ProbeWriter> probes_;
  std::ofstream steps_;
};

/// SIGINT / SIGTERM: the loop stops after the current step (interrupted system calls resume,
/// so the outputs being written are not disturbed); all processes of the run together, after
/// the step in which any of them saw the signal.
class StopOnSignal final : public coupler::StepObserver {
 public:
  bool stop_requested() override { return core::parallel::any_process(signals_.signal() != 0); }
  int signal() const { return signals_.signal(); }

 private:
  study::StopSignals signals_{study::StopSignals::Restart::syscalls};
};

}  // namespace

int run_scene(const io::SceneConfig& config, const RunControl& control) {
  const auto t0 = Clock::now();
  RunRecord record;
  record.started = utc_now();
  const auto& opts = config.scene;
  const long n_steps = coupler::n_steps(opts.time);

  coupler::Scene scene(opts);
  if (control.restart) scene.set_state(control.restart->state);
  record.modules = scene.modules();
  // Several processes (core/Parallel.hpp) advance the same scene; the root writes and talks.
  const bool root = core::parallel::is_root();
  const bool quiet = control.quiet || !root;
  std::unique_ptr<RunOutputs> outputs;
  if (root) outputs = std::make_unique<RunOutputs>(config, control.dir, scene);

  const long first = scene.step_index();
  Progress progress(n_steps - first, quiet);
  StopOnSignal stop;
  coupler::TimeLoop loop(scene, config.output.every);
  if (outputs) loop.add_observer(*outputs);
  loop.add_observer(stop);
  loop.add_observer(progress);
  const coupler::TimeLoopResult result = loop.run();
  if (outputs && result.status != coupler::TimeLoopResult::Status::failed) outputs->finish(scene);
  const std::string checkpoint = (fs::path(control.dir) / "checkpoint.h5").string();

  int code = 0;
  if (result.status == coupler::TimeLoopResult::Status::stopped) {
    record.status = "interrupted";
    record.message = "stopped by signal " + std::to_string(stop.signal()) + " after step " +
                     std::to_string(scene.step_index()) + "; continue with --restart " + checkpoint;
    if (root) std::cerr << "\ndlmfd: " << record.message << "\n";
    code = 1;
  } else if (result.status == coupler::TimeLoopResult::Status::failed) {
    record.status = "failed";
    record.message = result.failure;
    code = 3;
    if (root)
      std::cerr << "\nerror: numerical failure in step " << scene.step_index() + 1
                << " (t = " << scene.time() << " s -> " << scene.time() + opts.time.dt
                << " s): " << record.message << "\nOutputs up to t = " << scene.time()
                << " s are kept in " << control.dir << "; checkpoint.h5 there holds the last good "
                << "state (t = " << result.last_good->time << " s)\n";
  }

  record.finished = utc_now();
  record.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  record.steps = result.steps;
  record.t_end = scene.time();
  for (const auto& [name, t] : scene.timers())
    if (t.calls > 0) record.seconds_per_substep[name] = t.seconds / t.calls;
  if (!root) return code;
  for (const auto& [what, seconds] : outputs->seconds())
    record.statistics["output_seconds_" + what] = seconds;
  record.statistics["checkpoints_written"] = static_cast<double>(outputs->checkpoints());
  record.statistics["processes"] = core::parallel::size();
  if (scene.has_fluid() && scene.has_particles()) {
    record.statistics["max_rigidity_residual"] = scene.max_rigidity_residual();
    record.statistics["rigidity_iterations"] = static_cast<double>(scene.rigidity_iterations());
    if (coupler::holds_free_bodies(scene.options())) {
      record.statistics["held_response_solves"] = static_cast<double>(scene.held_response_solves());
      record.statistics["held_response_iterations"] =
          static_cast<double>(scene.held_response_iterations());
    }
  }
  if (scene.has_fluid()) {
    const auto& fs = scene.fluid().statistics();
    record.statistics["last_stokes_iterations"] = fs.stokes_iterations;
    record.statistics["last_stokes_residual"] = fs.stokes_residual;
    if (fs.velocity_block_builds > 0)  // the held nodes of prescribed bodies changed (Scene.hpp)
      record.statistics["velocity_block_builds"] = static_cast<double>(fs.velocity_block_builds);
    if (fs.max_outflow_backflow > 0.0) {  // detected and reported, not silent
      record.statistics["max_outflow_backflow"] = fs.max_outflow_backflow;
      if (!control.quiet)
        std::cerr << "warning: fluid enters through an outflow side at up to "
                  << fs.max_outflow_backflow << " cm/s (t = " << fs.max_outflow_backflow_time
                  << " s); the do-nothing condition does not control backflow: move the outlet "
                     "farther from the obstacle\n";
    }
  }
  if (control.restart) record.statistics["restart_step"] = static_cast<double>(first);
  write_run_record(control.dir, config, record);
  if (!control.quiet)
    std::cerr << "dlmfd: " << record.steps << " steps in " << record.wall_seconds
              << " s; output in " << control.dir << "\n";
  return code;
}

}  // namespace dlm::app
