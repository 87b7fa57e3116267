#include "coupler/TimeLoop.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "coupler/RigiditySolver.hpp"
#include "fluid/FluidFailure.hpp"
#include "particles/ParticleFailure.hpp"

namespace dlm::coupler {

long n_steps(const TimeOptions& time) {
  return static_cast<long>(std::ceil((time.end - time.start) / time.dt - 1e-9));
}

TimeLoop::TimeLoop(Scene& scene, long output_every) : scene_(scene), output_every_(output_every) {
  if (output_every_ < 1) throw std::invalid_argument("TimeLoop: output_every must be >= 1");
}

void TimeLoop::add_observer(StepObserver& observer) {
  observers_.push_back(&observer);
}

bool TimeLoop::stop_requested() const {
  bool stop = false;
  for (auto* o : observers_) stop = o->stop_requested() || stop;  // every observer is polled
  return stop;
}

TimeLoopResult TimeLoop::run() {
  using Clock = std::chrono::steady_clock;
  const long last = n_steps(scene_.options().time);
  const long first = scene_.step_index();
  TimeLoopResult result;
  for (auto* o : observers_) o->on_start(scene_);
  SceneState last_good;
  try {
    for (long n = first + 1; n <= last; ++n) {
      last_good = scene_.state();
      const auto start = Clock::now();
      scene_.step();
      const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
      for (auto* o : observers_) o->on_step(scene_, seconds);
      const bool stop = stop_requested();
      if (n % output_every_ == 0 || n == last || stop)
        for (auto* o : observers_) o->on_output(scene_);
      if (stop) {
        result.status = TimeLoopResult::Status::stopped;
        break;
      }
    }
  } catch (const fluid::FluidFailure& e) {
    result.failure = e.what();  // starts with "fluid: "
  } catch (const particles::ParticleFailure& e) {
    result.failure = std::string("particles: ") + e.what();
  } catch (const CouplingFailure& e) {
    result.failure = std::string("coupling: ") + e.what();
  }
  result.steps = scene_.step_index() - first;
  if (!result.failure.empty()) {
    result.status = TimeLoopResult::Status::failed;
    for (auto* o : observers_) o->on_failure(scene_, last_good, result.failure);
    result.last_good = std::move(last_good);
  }
  return result;
}

}  // namespace dlm::coupler
