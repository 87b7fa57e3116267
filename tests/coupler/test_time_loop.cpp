// Unit tests of the loop over time steps (coupler/TimeLoop.hpp) on dry scenes (one disk, no
// fluid, no collisions: a step takes microseconds): the order in which observers are called,
// output steps every N counted from step 0 and at the last step (also after a restart), a stop
// request, a numerical failure handing over the last good state, the step count of a window.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "coupler/Scene.hpp"
#include "coupler/TimeLoop.hpp"
#include "particles/ParticleSystem.hpp"

namespace {

using namespace dlm;
using coupler::TimeLoop;
using coupler::TimeLoopResult;

/// A disk in a 2 x 2 box without collisions or gravity, from t = 0 to `end` in steps of
/// 0.01 s. It starts at y = 1 with the vertical velocity `v` (cm/s).
coupler::SceneOptions dry_disk(double end, double v = 0.0) {
  coupler::SceneOptions s;
  s.time = {0.0, end, 0.01};
  particles::ParticleOptions p;
  p.lx = 2.0;
  p.ly = 2.0;
  p.gravity = {0.0, 0.0};
  p.mesh_h = 0.05;
  p.collision.name = "none";
  particles::ParticleSpec b;
  b.x = 1.0;
  b.y = 1.0;
  b.v = v;
  p.bodies = {b};
  s.particles = p;
  return s;
}

/// Records every call as "<name>:<hook>@<step>" in a log shared by several observers.
class Recorder final : public coupler::StepObserver {
 public:
  Recorder(std::string name, std::vector<std::string>& log, long stop_after = -1)
      : name_(std::move(name)), log_(log), stop_after_(stop_after) {}
  void on_start(const coupler::Scene& scene) override { add("start", scene); }
  void on_step(const coupler::Scene& scene, double wall_seconds) override {
    add("step", scene);
    EXPECT_GE(wall_seconds, 0.0);
    last_step_ = scene.step_index();
    positions.push_back(scene.particles().positions()(1, 0));
  }
  bool stop_requested() override {
    ++polls;
    return stop_after_ >= 0 && last_step_ >= stop_after_;
  }
  void on_output(const coupler::Scene& scene) override { add("output", scene); }
  void on_failure(const coupler::Scene& scene, const coupler::SceneState& last_good,
                  const std::string& message) override {
    add("failure", scene);
    failure_message = message;
    failure_last_good_step = last_good.step;
    failure_last_good_y = last_good.x(1, 0);
  }

  int polls = 0;
  std::vector<double> positions;  ///< y of the disk after each step
  std::string failure_message;
  long failure_last_good_step = -1;
  double failure_last_good_y = 0.0;

 private:
  void add(const char* hook, const coupler::Scene& scene) {
    log_.push_back(name_ + ":" + hook + "@" + std::to_string(scene.step_index()));
  }
  std::string name_;
  std::vector<std::string>& log_;
  long stop_after_;
  long last_step_ = -1;
};

/// The log a run of steps first+1 ... last gives with observers "a" then "b", outputs every
/// `every` steps and at `last`, and no stop or failure.
std::vector<std::string> expected_log(long first, long last, long every) {
  std::vector<std::string> log;
  auto both = [&](const std::string& hook, long n) {
    for (const char* name : {"a", "b"})
      log.push_back(std::string(name) + ":" + hook + "@" + std::to_string(n));
  };
  both("start", first);
  for (long n = first + 1; n <= last; ++n) {
    both("step", n);
    if (n % every == 0 || n == last) both("output", n);
  }
  return log;
}

/// Runs `scene` to its end with the observers a then b and an output every `every` steps.
TimeLoopResult run_with(coupler::Scene& scene, long every, Recorder& a, Recorder& b) {
  TimeLoop loop(scene, every);
  loop.add_observer(a);
  loop.add_observer(b);
  return loop.run();
}

TEST(TimeLoop, CallsObserversInOrderWithOutputsEveryNStepsAndAtTheLastStep) {
  coupler::Scene scene(dry_disk(0.07));
  std::vector<std::string> log;
  Recorder a("a", log), b("b", log);
  const TimeLoopResult r = run_with(scene, 3, a, b);
  EXPECT_EQ(r.status, TimeLoopResult::Status::done);
  EXPECT_EQ(r.steps, 7);
  EXPECT_TRUE(r.failure.empty());
  EXPECT_FALSE(r.last_good.has_value());
  EXPECT_EQ(scene.step_index(), 7);
  EXPECT_NEAR(scene.time(), 0.07, 1e-12);
  // outputs after steps 3, 6 and the last one, 7; each hook reaches a, then b
  EXPECT_EQ(log, expected_log(0, 7, 3));
  EXPECT_EQ(a.polls, 7);  // every observer is polled after every step
  EXPECT_EQ(b.polls, 7);
}

TEST(TimeLoop, ARestoredSceneContinuesFromItsStepWithOutputsCountedFromStepZero) {
  coupler::Scene first(dry_disk(0.04));
  TimeLoop(first, 1).run();
  coupler::Scene scene(dry_disk(0.1));
  scene.set_state(first.state());  // step 4
  std::vector<std::string> log;
  Recorder a("a", log), b("b", log);
  const TimeLoopResult r = run_with(scene, 4, a, b);
  EXPECT_EQ(r.status, TimeLoopResult::Status::done);
  EXPECT_EQ(r.steps, 6);                   // 5 ... 10
  EXPECT_EQ(log, expected_log(4, 10, 4));  // outputs after steps 8 and 10
  // an end already reached: on_start only, no step
  log.clear();
  TimeLoop again(scene, 4);
  again.add_observer(a);
  EXPECT_EQ(again.run().steps, 0);
  EXPECT_EQ(log, std::vector<std::string>{"a:start@10"});
}

TEST(TimeLoop, AStopRequestEndsTheLoopAfterThatStepWhichIsAnOutputStep) {
  coupler::Scene scene(dry_disk(1.0));
  std::vector<std::string> log;
  Recorder a("a", log), b("b", log, 2);  // b asks to stop once step 2 is done
  const TimeLoopResult r = run_with(scene, 10, a, b);
  EXPECT_EQ(r.status, TimeLoopResult::Status::stopped);
  EXPECT_EQ(r.steps, 2);
  EXPECT_EQ(scene.step_index(), 2);
  EXPECT_EQ(log, (std::vector<std::string>{"a:start@0", "b:start@0", "a:step@1", "b:step@1",
                                           "a:step@2", "b:step@2", "a:output@2", "b:output@2"}));
  EXPECT_EQ(a.polls, 2);  // a is polled too, though b alone asks to stop
}

TEST(TimeLoop, AFailureHandsTheStateBeforeTheFailingStepToEveryObserver) {
  // Moving down at 22 cm/s from y = 1 without gravity: y = 1 - 0.22 n after step n, so the
  // centre leaves the box in step 5.
  coupler::Scene scene(dry_disk(1.0, -22.0));
  std::vector<std::string> log;
  Recorder a("a", log), b("b", log);
  const TimeLoopResult r = run_with(scene, 2, a, b);
  ASSERT_EQ(r.status, TimeLoopResult::Status::failed);
  EXPECT_EQ(r.steps, 4);
  EXPECT_EQ(r.failure.rfind("particles: particle 0 at t = ", 0), 0u) << r.failure;
  EXPECT_NE(r.failure.find("(step 5): centre left the box"), std::string::npos) << r.failure;
  ASSERT_TRUE(r.last_good.has_value());
  EXPECT_EQ(r.last_good->step, 4);
  EXPECT_NEAR(r.last_good->time, 0.04, 1e-12);
  ASSERT_EQ(a.positions.size(), 4u);
  EXPECT_NEAR(a.positions.back(), 1.0 - 0.22 * 4, 1e-12);
  EXPECT_EQ(r.last_good->x(1, 0), a.positions.back());  // the state after the last good step
  for (const Recorder* o : {&a, &b}) {
    EXPECT_EQ(o->failure_message, r.failure);
    EXPECT_EQ(o->failure_last_good_step, 4);
    EXPECT_EQ(o->failure_last_good_y, a.positions.back());
  }
  // no output for the failed step: the last ones were after steps 2 and 4
  ASSERT_GE(log.size(), 4u);
  EXPECT_EQ(log[log.size() - 4], "a:output@4");
  EXPECT_EQ(log[log.size() - 3], "b:output@4");
  EXPECT_EQ(log[log.size() - 2].rfind("a:failure@", 0), 0u);
  EXPECT_EQ(log.back().rfind("b:failure@", 0), 0u);
}

TEST(TimeLoop, AnObserverExceptionLeavesRunAndBadOutputEveryIsRefused) {
  struct Throws final : coupler::StepObserver {
    void on_output(const coupler::Scene&) override { throw std::runtime_error("disk full"); }
  } throws;
  coupler::Scene scene(dry_disk(0.05));
  TimeLoop loop(scene, 2);
  loop.add_observer(throws);
  EXPECT_THROW(loop.run(), std::runtime_error);
  EXPECT_EQ(scene.step_index(), 2);  // stopped at the first output step
  EXPECT_THROW(TimeLoop(scene, 0), std::invalid_argument);
}

TEST(TimeLoop, StepsOfATimeWindowAreRoundedUpWithoutGainingOneFromRoundoff) {
  EXPECT_EQ(coupler::n_steps({0.0, 0.3, 0.1}), 3);  // 0.3 / 0.1 = 2.9999999999999996
  EXPECT_EQ(coupler::n_steps({0.0, 0.7, 0.1}), 7);  // 7.000000000000001
  EXPECT_EQ(coupler::n_steps({0.0, 1.0, 0.3}), 4);  // a last step past end
  EXPECT_EQ(coupler::n_steps({1.0, 1.5, 0.01}), 50);
}

}  // namespace
