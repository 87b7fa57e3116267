#include "study/StudyMetrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "study/Csv.hpp"

namespace dlm::study {

namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTimeTol = 1e-9;  // s: output times are sums of dt, compare with slack

/// Rows of numbers of a CSV file whose first line must be `header` (strict: Csv.hpp).
std::vector<std::vector<double>> read_numbers(const fs::path& file, const std::string& header) {
  return read_csv(file, header).rows;
}

int column(const std::string& quantity) {
  if (quantity == "x") return 1;
  if (quantity == "y") return 2;
  if (quantity == "theta") return 3;
  if (quantity == "u") return 4;
  if (quantity == "v") return 5;
  if (quantity == "omega") return 6;
  return -1;  // speed, position, velocity: formed from two columns
}

/// The scalar quantity of one row (speed = |U|).
double scalar(const std::array<double, 7>& row, const std::string& quantity) {
  if (quantity == "speed") return std::hypot(row[4], row[5]);
  return row[static_cast<std::size_t>(column(quantity))];
}

/// The series linearly interpolated at time t; NaN outside its time range.
std::array<double, 7> interpolate(const BodySeries& s, double t) {
  std::array<double, 7> out;
  out.fill(kNaN);
  if (s.empty() || t < s.front()[0] - kTimeTol || t > s.back()[0] + kTimeTol) return out;
  auto it = std::lower_bound(s.begin(), s.end(), t,
                             [](const std::array<double, 7>& r, double x) { return r[0] < x; });
  if (it == s.end()) return s.back();
  if (it == s.begin() || std::abs((*it)[0] - t) <= kTimeTol) return *it;
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double w = (t - a[0]) / (b[0] - a[0]);  // linear interpolation in time
  for (std::size_t k = 0; k < 7; ++k) out[k] = a[k] + w * (b[k] - a[k]);
  out[0] = t;
  return out;
}

/// Time mean of the piecewise-linear interpolant of q over [t0, t1] (trapezoidal rule on the
/// samples inside, exact for the interpolant).
double time_mean(const BodySeries& s, const std::string& quantity, double t0, double t1) {
  std::vector<std::pair<double, double>> pts;
  pts.emplace_back(t0, scalar(interpolate(s, t0), quantity));
  for (const auto& r : s)
    if (r[0] > t0 + kTimeTol && r[0] < t1 - kTimeTol) pts.emplace_back(r[0], scalar(r, quantity));
  pts.emplace_back(t1, scalar(interpolate(s, t1), quantity));
  double integral = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    integral += 0.5 * (pts[i].second + pts[i - 1].second) * (pts[i].first - pts[i - 1].first);
  return integral / (t1 - t0);
}

double end_time(const RunOutputs& run, const StudyMetric& m) {
  const auto& s = run.bodies.at(static_cast<std::size_t>(std::max(m.body, 0)));
  return s.empty() ? kNaN : s.back()[0];
}

/// Event times of two bodies (scripts/dkt_metrics.py definitions, refined between samples).
double event_time(const StudyMetric& m, const RunOutputs& run) {
  const auto& a = run.bodies.at(static_cast<std::size_t>(m.body));
  const auto& b = run.bodies.at(static_cast<std::size_t>(m.other));
  const std::size_t n = std::min(a.size(), b.size());
  const double radii = m.event == "tumbling" ? 0.0
                                             : run.radii.at(static_cast<std::size_t>(m.body)) +
                                                   run.radii.at(static_cast<std::size_t>(m.other));
  auto gap = [&](std::size_t i) {
    return std::hypot(a[i][1] - b[i][1], a[i][2] - b[i][2]) - radii;
  };
  if (m.event == "drafting") {
    for (std::size_t i = 1; i < n; ++i) {
      const double g0 = gap(i - 1), g1 = gap(i);
      if (g1 >= m.gap) continue;
      return a[i - 1][0] + (g0 - m.gap) / (g0 - g1) * (a[i][0] - a[i - 1][0]);  // linear in t
    }
    return kNaN;
  }
  if (m.event == "kissing") {
    // First local minimum of the surface gap (g[i] < g[i-1], g[i] <= g[i+1]) that is also the
    // smallest sample within +-span, the whole window inside the run: at a fine output cadence
    // the gap wiggles by 1e-5 cm at the start and along the kissing plateau.
    auto smallest_around = [&](std::size_t i) {
      // the whole window +-span must lie inside the run (a 1e-9 cm dip at t = 0 is no kiss)
      if (a[i][0] - a[0][0] < m.span - kTimeTol || a[n - 1][0] - a[i][0] < m.span - kTimeTol)
        return false;
      for (std::size_t j = 0; j < n; ++j)
        if (std::abs(a[j][0] - a[i][0]) <= m.span + kTimeTol && gap(j) < gap(i)) return false;
      return true;
    };
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double g0 = gap(i - 1), g1 = gap(i), g2 = gap(i + 1);
      if (!(g1 < g0 && g1 <= g2) || !smallest_around(i)) continue;
      // Vertex of the parabola through the three samples (Press et al., Numerical Recipes,
      // 3rd ed., Eq. 10.3.1).
      const double t0 = a[i - 1][0], t1 = a[i][0], t2 = a[i + 1][0];
      const double p = (t1 - t0) * (g1 - g2), q = (t1 - t2) * (g1 - g0);
      const double den = p - q;
      if (den == 0.0) return t1;
      return t1 - 0.5 * ((t1 - t0) * p - (t1 - t2) * q) / den;
    }
    return kNaN;
  }
  // tumbling: the angle of the line of centres from the vertical reaches 90 degrees
  auto angle = [&](std::size_t i) {
    return std::abs(std::atan2(a[i][1] - b[i][1], a[i][2] - b[i][2])) * 180.0 / std::numbers::pi;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double th = angle(i);
    if (th < 90.0) continue;
    if (i == 0) return a[0][0];
    const double th0 = angle(i - 1);
    return a[i - 1][0] + (90.0 - th0) / (th - th0) * (a[i][0] - a[i - 1][0]);  // linear in t
  }
  return kNaN;
}

/// Index of the probe sample nearest `point`.
std::size_t nearest(const ProbeProfile& p, const std::array<double, 2>& point) {
  std::size_t best = 0;
  double d_best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double d = std::hypot(p.x[i] - point[0], p.y[i] - point[1]);
    if (d < d_best) {
      d_best = d;
      best = i;
    }
  }
  return best;
}

const std::vector<double>& probe_values(const ProbeProfile& p, const std::string& q) {
  return q == "u" ? p.u : q == "v" ? p.v : p.p;
}

double norm_of(const std::vector<double>& d, const std::string& norm) {
  double s = 0.0;
  for (double x : d) s = norm == "max" ? std::max(s, std::abs(x)) : s + x * x;
  return norm == "max" ? s : std::sqrt(s / static_cast<double>(d.size()));
}

double exact_polynomial(const StudyMetric& m, double x, double y) {
  const double s = m.variable == "x" ? x : y;
  double value = 0.0;
  for (const auto& [power, c] : m.polynomial) value += c * std::pow(s, power);
  return value;
}

double trajectory_error(const StudyMetric& m, const RunOutputs& run, const RunOutputs& ref) {
  if (ref.bodies.size() != run.bodies.size()) return kNaN;
  double err = 0.0, scale = 0.0;
  for (std::size_t b = 0; b < run.bodies.size(); ++b) {
    if (m.body >= 0 && b != static_cast<std::size_t>(m.body)) continue;
    for (const auto& row : run.bodies[b]) {
      if (m.until >= 0.0 && row[0] > m.until + kTimeTol) break;
      const auto r = interpolate(ref.bodies[b], row[0]);
      if (std::isnan(r[0])) return kNaN;  // the reference does not reach this time
      double d = 0.0, q = 0.0;
      if (m.quantity == "position") {
        d = std::hypot(row[1] - r[1], row[2] - r[2]);
        q = std::hypot(r[1], r[2]);
      } else if (m.quantity == "velocity") {
        d = std::hypot(row[4] - r[4], row[5] - r[5]);
        q = std::hypot(r[4], r[5]);
      } else {
        d = std::abs(scalar(row, m.quantity) - scalar(r, m.quantity));
        q = std::abs(scalar(r, m.quantity));
      }
      err = std::max(err, d);
      scale = std::max(scale, q);
    }
  }
  return m.relative ? err / scale : err;
}

double profile_error(const StudyMetric& m, const RunOutputs& run, const RunOutputs* ref) {
  const auto it = run.probes.find(m.probe);
  if (it == run.probes.end()) return kNaN;
  const ProbeProfile& p = it->second;
  const auto& q = probe_values(p, m.quantity);
  if (!ref && !m.table.empty()) {  // published values at points of the variable
    const auto& s = m.variable == "x" ? p.x : p.y;
    std::vector<double> d, target;
    for (const auto& [at, value] : m.table) {
      double v = kNaN;
      for (std::size_t i = 0; i + 1 < s.size(); ++i) {
        const double lo = std::min(s[i], s[i + 1]), hi = std::max(s[i], s[i + 1]);
        if (at < lo - 1e-12 || at > hi + 1e-12) continue;
        const double w = hi > lo ? (at - s[i]) / (s[i + 1] - s[i]) : 0.0;
        v = q[i] + w * (q[i + 1] - q[i]);  // linear in the variable
        break;
      }
      if (std::isnan(v)) return kNaN;  // the probe does not reach this point
      d.push_back(v - value);
      target.push_back(value);
    }
    const double e = norm_of(d, m.norm);
    return m.relative ? e / norm_of(target, m.norm) : e;
  }
  std::vector<double> target(q.size());
  if (ref) {
    const auto rt = ref->probes.find(m.probe);
    if (rt == ref->probes.end() || rt->second.x.size() != p.x.size()) return kNaN;
    for (std::size_t i = 0; i < p.x.size(); ++i)
      if (std::abs(rt->second.x[i] - p.x[i]) > 1e-9 || std::abs(rt->second.y[i] - p.y[i]) > 1e-9)
        return kNaN;  // not the same sample points
    target = probe_values(rt->second, m.quantity);
  } else {
    for (std::size_t i = 0; i < p.x.size(); ++i) target[i] = exact_polynomial(m, p.x[i], p.y[i]);
  }
  std::vector<double> d(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) d[i] = q[i] - target[i];
  const double e = norm_of(d, m.norm);
  return m.relative ? e / norm_of(target, m.norm) : e;
}

}  // namespace

RunOutputs read_run_outputs(const std::string& dir, const std::vector<double>& radii) {
  RunOutputs out;
  out.radii = radii;
  const fs::path particles = fs::path(dir) / "particles.csv";
  if (fs::exists(particles)) {
    for (const auto& r : read_numbers(particles, "t,id,x,y,theta,u,v,omega,fx,fy,torque")) {
      const auto id = static_cast<std::size_t>(r[1]);
      if (id >= out.bodies.size()) out.bodies.resize(id + 1);
      out.bodies[id].push_back({r[0], r[2], r[3], r[4], r[5], r[6], r[7]});
    }
  }
  const fs::path probes = fs::path(dir) / "probes";
  std::error_code ec;
  if (fs::is_directory(probes, ec)) {
    for (const auto& e : fs::directory_iterator(probes)) {
      if (e.path().extension() != ".csv") continue;
      ProbeProfile prof;
      const auto rows = read_numbers(e.path(), "t,x,y,u,v,p");
      if (rows.empty()) continue;
      prof.t = rows.back()[0];
      for (const auto& r : rows) {
        if (std::abs(r[0] - prof.t) > kTimeTol) continue;  // the last output only
        prof.x.push_back(r[1]);
        prof.y.push_back(r[2]);
        prof.u.push_back(r[3]);
        prof.v.push_back(r[4]);
        prof.p.push_back(r[5]);
      }
      out.probes[e.path().stem().string()] = prof;
    }
  }
  return out;
}

double metric_value(const StudyMetric& m, const RunOutputs& run) {
  if (m.kind == "event") return event_time(m, run);
  if (m.kind == "probe") {
    const auto it = run.probes.find(m.probe);
    if (it == run.probes.end()) return kNaN;
    const auto& q = probe_values(it->second, m.quantity);
    if (m.statistic == "point") return q.at(nearest(it->second, m.point));
    return norm_of(q, m.norm);  // profile: the profile's own max or rms
  }
  if (m.body < 0 || m.quantity == "position" || m.quantity == "velocity") return kNaN;
  if (static_cast<std::size_t>(m.body) >= run.bodies.size()) return kNaN;
  const auto& s = run.bodies[static_cast<std::size_t>(m.body)];
  if (s.empty()) return kNaN;
  if (m.statistic == "end") return scalar(s.back(), m.quantity);
  if (m.statistic == "at") return scalar(interpolate(s, m.t), m.quantity);
  if (m.statistic == "mean") return time_mean(s, m.quantity, m.window[0], m.window[1]);
  // trajectory: the value at the last time compared
  return scalar(interpolate(s, m.until >= 0.0 ? m.until : end_time(run, m)), m.quantity);
}

double metric_error(const StudyMetric& m, const RunOutputs& run, const RunOutputs* reference) {
  if (m.kind == "particle" && m.statistic == "trajectory")
    return reference ? trajectory_error(m, run, *reference) : kNaN;
  if (m.kind == "probe" && m.statistic == "profile") return profile_error(m, run, reference);
  const double v = metric_value(m, run);
  const double r = reference ? metric_value(m, *reference) : m.exact;
  const double e = std::abs(v - r);
  return m.relative ? e / std::abs(r) : e;
}

double observed_order(const std::vector<double>& p, const std::vector<double>& e) {
  // Least-squares slope of log e against log p: sum (X - X_mean)(Y - Y_mean) / sum (X - X_mean)^2.
  std::vector<double> X, Y;
  for (std::size_t i = 0; i < p.size() && i < e.size(); ++i)
    if (p[i] > 0.0 && e[i] > 0.0 && std::isfinite(p[i]) && std::isfinite(e[i])) {
      X.push_back(std::log(p[i]));
      Y.push_back(std::log(e[i]));
    }
  if (X.size() < 2) return kNaN;
  double xm = 0.0, ym = 0.0;
  for (std::size_t i = 0; i < X.size(); ++i) {
    xm += X[i];
    ym += Y[i];
  }
  xm /= static_cast<double>(X.size());
  ym /= static_cast<double>(X.size());
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < X.size(); ++i) {
    sxy += (X[i] - xm) * (Y[i] - ym);
    sxx += (X[i] - xm) * (X[i] - xm);
  }
  return sxx > 0.0 ? sxy / sxx : kNaN;
}

}  // namespace dlm::study
