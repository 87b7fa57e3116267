#pragma once
/// \file TimeLoop.hpp
/// The loop over time steps: advances a Scene from its current time level to time.end, one
/// Scene::step() at a time, and tells observers what happens (DESIGN.md section 1: "observers
/// plug in output"). The loop knows nothing of files, terminals or signals; app/ plugs in the
/// writers, the progress line and the SIGINT/SIGTERM stop.
///
///   on_start(scene)                       once, at the first time level (time.start or a
///                                         restored state), which is an output step
///   for n = scene.step_index() + 1 ... n_steps(time):
///     last_good = scene.state()
///     scene.step()                        t^{n-1} -> t^n; a numerical failure ends the loop
///     on_step(scene, wall seconds)
///     stop = any observer's stop_requested()
///     if n % output_every == 0, n == n_steps or stop:  on_output(scene)
///     if stop: end (status stopped)
///
/// A numerical failure (fluid::FluidFailure, particles::ParticleFailure, CouplingFailure) in
/// step n calls on_failure(scene, last_good, message) with the state before that step and ends
/// the loop with status failed; the message starts with the module ("fluid: ", "particles: ",
/// "coupling: "). Any other exception (an observer's I/O error, bad options) leaves run()
/// unchanged.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "coupler/Scene.hpp"

namespace dlm::coupler {

/// Number of steps from time.start to time.end: ceil((end - start) / dt) (1e-9 of slack, so an
/// end that is a sum of dt does not gain a step from rounding).
long n_steps(const TimeOptions& time);

/// Hooks of a TimeLoop; each does nothing unless overridden. A hook may throw; the exception
/// ends the loop and leaves TimeLoop::run.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  /// Before the first step; the scene is at its first time level (an output step: on_output
  /// is not called for it separately).
  virtual void on_start(const Scene& /*scene*/) {}
  /// After each step that succeeded; `wall_seconds` is the time Scene::step() took.
  virtual void on_step(const Scene& /*scene*/, double /*wall_seconds*/) {}
  /// Polled after each step (after on_step): true ends the loop after this step, which then
  /// is an output step.
  virtual bool stop_requested() { return false; }
  /// At the output steps after the start: every `output_every` steps counted from time.start,
  /// the last step, and the step after which a stop was requested.
  virtual void on_output(const Scene& /*scene*/) {}
  /// A numerical failure in the step after `last_good`; `scene` is as the failed step left it.
  virtual void on_failure(const Scene& /*scene*/, const SceneState& /*last_good*/,
                          const std::string& /*message*/) {}
};

struct TimeLoopResult {
  enum class Status { done, stopped, failed };
  Status status = Status::done;
  long steps = 0;       ///< steps taken by this run
  std::string failure;  ///< failed: what and where ("fluid: ...", "particles: ...", ...)
  std::optional<SceneState> last_good;  ///< failed: the state before the failing step
};

class TimeLoop {
 public:
  /// \param output_every an output step every this many steps (>= 1), counted from step 0.
  /// Throws std::invalid_argument if output_every < 1.
  TimeLoop(Scene& scene, long output_every);

  /// Observers are called in the order added; they must outlive run().
  void add_observer(StepObserver& observer);

  /// Steps the scene to n_steps(scene.options().time); see the file comment.
  TimeLoopResult run();

 private:
  bool stop_requested() const;

  Scene& scene_;
  long output_every_;
  std::vector<StepObserver*> observers_;
};

}  // namespace dlm::coupler
