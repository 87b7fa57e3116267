#include "app/RunDriver.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "coupler/RigiditySolver.hpp"
#include "coupler/Scene.hpp"
#include "fluid/FluidFailure.hpp"
#include "fluid/FluidSolver.hpp"
#include "io/FieldWriter.hpp"
#include "io/ProbeWriter.hpp"
#include "io/RunRecord.hpp"
#include "io/TrajectoryWriter.hpp"
#include "particles/ParticleFailure.hpp"
#include "particles/ParticleSystem.hpp"
#include "study/Process.hpp"

namespace dlm::app {

using io::FieldWriter;
using io::ProbeWriter;
using io::RunRecord;
using io::TrajectoryWriter;
using io::utc_now;
using io::write_checkpoint;
using io::write_run_record;

namespace {

using Clock = std::chrono::steady_clock;

/// Progress: a rewritten line on a terminal, a line per 10% in a pipe, nothing when quiet.
class Progress {
 public:
  Progress(long n_steps, bool quiet)
      : n_(n_steps), quiet_(quiet), tty_(isatty(2)), t0_(Clock::now()) {}
  void update(long step, double t) {
    if (quiet_ || n_ == 0) return;
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - t0_).count();
    const bool done = step == n_;
    if (tty_) {
      if (!done && std::chrono::duration<double>(now - last_).count() < 0.5) return;
    } else {
      const long tenth = (10 * step) / n_;
      if (tenth == last_tenth_ && !done) return;
      last_tenth_ = tenth;
    }
    last_ = now;
    const double rate = elapsed > 0 ? step / elapsed : 0.0;
    const double eta = rate > 0 ? (n_ - step) / rate : 0.0;
    std::fprintf(stderr, "%sstep %ld/%ld  t = %.6g s  %.3g steps/s  ETA %.0f s%s", tty_ ? "\r" : "",
                 step, n_, t, rate, eta, tty_ ? (done ? "\n" : "   ") : "\n");
    std::fflush(stderr);
  }

 private:
  long n_;
  bool quiet_, tty_;
  Clock::time_point t0_, last_{};
  long last_tenth_ = -1;
};

}  // namespace

int run_scene(const io::SceneConfig& config, const RunControl& control) {
  namespace fs = std::filesystem;
  const auto t0 = Clock::now();
  RunRecord record;
  record.started = utc_now();
  const auto& opts = config.scene;
  const long n_steps =
      static_cast<long>(std::ceil((opts.time.end - opts.time.start) / opts.time.dt - 1e-9));

  coupler::Scene scene(opts);
  if (control.restart) scene.set_state(control.restart->state);
  record.modules = scene.modules();
  const fluid::FluidSolver* fluid = scene.has_fluid() ? &scene.fluid() : nullptr;
  const particles::ParticleSystem* bodies = scene.has_particles() ? &scene.particles() : nullptr;
  std::unique_ptr<TrajectoryWriter> trajectories;
  std::unique_ptr<FieldWriter> fields;
  std::unique_ptr<ProbeWriter> probes;
  if (bodies)
    trajectories =
        std::make_unique<TrajectoryWriter>((fs::path(control.dir) / "particles.csv").string());
  if (bodies || (fluid && !config.output.fields.empty()))
    fields = std::make_unique<FieldWriter>(control.dir, scene, config.output.fields);
  if (fluid && !config.output.probes.empty())
    probes = std::make_unique<ProbeWriter>(control.dir, config.output.probes);
  const std::string checkpoint = (fs::path(control.dir) / "checkpoint.h5").string();
  auto write_outputs = [&] {
    if (trajectories) trajectories->write(*bodies, scene.time());
    if (fields) fields->write(scene);
    if (probes) probes->write(*fluid, scene.time());
    write_checkpoint(checkpoint, scene.state(), config.resolved_json);
  };

  // steps.csv: one line per step (solver iterations, rigidity residual, wall time).
  std::ofstream steps((fs::path(control.dir) / "steps.csv").string(), std::ios::trunc);
  steps << "step,t,stokes_iterations,stokes_residual,rigidity_residual,rigidity_iterations,"
           "wall_seconds\n";
  auto log_step = [&](double seconds) {
    char row[256];
    const bool f = scene.has_fluid(), both = f && scene.has_particles();
    std::snprintf(row, sizeof row, "%ld,%.17g,%d,%.3e,%.3e,%ld,%.6f\n", scene.step_index(),
                  scene.time(), f ? scene.fluid().statistics().stokes_iterations : 0,
                  f ? scene.fluid().statistics().stokes_residual : 0.0,
                  both ? scene.last_rigidity_residual() : 0.0,
                  both ? scene.last_rigidity_iterations() : 0L, seconds);
    steps << row;
  };

  const long first = scene.step_index();
  Progress progress(n_steps - first, control.quiet);
  int code = 0;
  // SIGINT / SIGTERM: the loop stops after the current step (interrupted system calls resume,
  // so the outputs being written are not disturbed).
  study::StopSignals stop(study::StopSignals::Restart::syscalls);
  write_outputs();
  coupler::SceneState last_good;
  try {
    for (long n = first + 1; n <= n_steps; ++n) {
      last_good = scene.state();
      const auto step_start = Clock::now();
      scene.step();
      log_step(std::chrono::duration<double>(Clock::now() - step_start).count());
      const bool stopping = stop.signal() != 0;
      if (n % config.output.every == 0 || n == n_steps || stopping) {
        write_outputs();
        steps.flush();
      }
      progress.update(n - first, scene.time());
      if (stopping) {
        record.status = "interrupted";
        record.message = "stopped by signal " + std::to_string(stop.signal()) + " after step " +
                         std::to_string(n) + "; continue with --restart " + checkpoint;
        std::cerr << "\ndlmfd: " << record.message << "\n";
        code = 1;
        break;
      }
    }
  } catch (const fluid::FluidFailure& e) {
    record.status = "failed";
    record.message = e.what();  // starts with "fluid: "
  } catch (const particles::ParticleFailure& e) {
    record.status = "failed";
    record.message = std::string("particles: ") + e.what();
  } catch (const coupler::CouplingFailure& e) {
    record.status = "failed";
    record.message = std::string("coupling: ") + e.what();
  }
  if (record.status == "failed") {
    code = 3;
    write_checkpoint(checkpoint, last_good, config.resolved_json);
    std::cerr << "\nerror: numerical failure in step " << scene.step_index() + 1
              << " (t = " << scene.time() << " s -> " << scene.time() + opts.time.dt
              << " s): " << record.message << "\nOutputs up to t = " << scene.time()
              << " s are kept in " << control.dir << "; checkpoint.h5 there holds the last good "
              << "state (t = " << last_good.time << " s)\n";
  }

  record.finished = utc_now();
  record.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  record.steps = scene.step_index() - first;
  record.t_end = scene.time();
  for (const auto& [name, t] : scene.timers())
    if (t.calls > 0) record.seconds_per_substep[name] = t.seconds / t.calls;
  if (scene.has_fluid() && scene.has_particles()) {
    record.statistics["max_rigidity_residual"] = scene.max_rigidity_residual();
    record.statistics["rigidity_iterations"] = static_cast<double>(scene.rigidity_iterations());
  }
  if (scene.has_fluid()) {
    record.statistics["last_stokes_iterations"] = scene.fluid().statistics().stokes_iterations;
    record.statistics["last_stokes_residual"] = scene.fluid().statistics().stokes_residual;
  }
  write_run_record(control.dir, config, record);
  if (control.restart) record.statistics["restart_step"] = static_cast<double>(first);
  if (!control.quiet)
    std::cerr << "dlmfd: " << record.steps << " steps in " << record.wall_seconds
              << " s; output in " << control.dir << "\n";
  return code;
}

}  // namespace dlm::app
