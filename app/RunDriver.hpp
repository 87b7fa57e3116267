#pragma once
/// \file RunDriver.hpp
/// `dlmfd run`: builds the Scene and steps it with coupler::TimeLoop from time.start (or a
/// checkpoint) to time.end (coupler::n_steps: ceil((end - start)/dt) steps in all). Observers
/// plugged into the loop write the outputs the scene asks for at the first step, every
/// `output.every` steps (counted from time.start) and at the last step, steps.csv (solver
/// iterations and the rigidity residual of every step), a checkpoint (checkpoint.h5) at each of
/// those, show progress (app/Progress.hpp) and catch SIGINT/SIGTERM (study::StopSignals); at
/// the end run.json records the run (with `statistics.restart_step`, the step a restarted run
/// started from).
/// - Numerical failure (fluid, particles or coupling): exit code 3, a diagnostic, run.json status
///   "failed", the outputs so far kept and checkpoint.h5 holding the last good state (the state
///   before the failing step).
/// - SIGINT / SIGTERM: the run stops after the current step with a final checkpoint, run.json
///   status "interrupted", exit code 1.

#include <string>

#include <optional>

#include "io/Checkpoint.hpp"
#include "io/SceneConfig.hpp"

namespace dlm::app {

struct RunControl {
  std::string dir;                        ///< output folder (exists)
  bool quiet = false;                     ///< no progress lines
  std::optional<io::Checkpoint> restart;  ///< continue from this state (checked against the scene)
};

/// Runs the scene; returns the exit code (0 done, 1 interrupted, 3 numerical failure).
int run_scene(const io::SceneConfig& config, const RunControl& control);

}  // namespace dlm::app
