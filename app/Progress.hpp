#pragma once
/// \file Progress.hpp
/// The progress of `dlmfd run` on stderr (DESIGN.md section 3): step, simulated time, steps/s
/// and ETA, as a line rewritten at most twice a second on a terminal, one line per 10% of the
/// run in a pipe, nothing when quiet.

#include <chrono>

#include "coupler/TimeLoop.hpp"

namespace dlm::app {

class Progress final : public coupler::StepObserver {
 public:
  /// `n_steps`: the steps this run takes (its first step counts as 1).
  Progress(long n_steps, bool quiet);
  void on_start(const coupler::Scene& scene) override;
  void on_step(const coupler::Scene& scene, double wall_seconds) override;

 private:
  using Clock = std::chrono::steady_clock;
  void update(long step, double t);

  long n_;
  bool quiet_, tty_;
  long first_ = 0;  ///< step index the run started from
  Clock::time_point t0_, last_{};
  long last_tenth_ = -1;
};

}  // namespace dlm::app
