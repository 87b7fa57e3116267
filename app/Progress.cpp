#include "app/Progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace dlm::app {

Progress::Progress(long n_steps, bool quiet)
    : n_(n_steps), quiet_(quiet), tty_(isatty(2)), t0_(Clock::now()) {}

void Progress::on_start(const coupler::Scene& scene) {
  first_ = scene.step_index();
}

void Progress::on_step(const coupler::Scene& scene, double /*wall_seconds*/) {
  update(scene.step_index() - first_, scene.time());
}

void Progress::update(long step, double t) {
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

}  // namespace dlm::app
