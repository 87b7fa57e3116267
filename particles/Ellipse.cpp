#include "particles/Ellipse.hpp"

#include "particles/RingMesh.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dlm::particles {

namespace {

// Eberly (2013), GetRoot: bisection for s in F(s) = (r0 z0/(s+r0))^2 + (z1/(s+1))^2 - 1 = 0.
double get_root(double r0, double z0, double z1, double g) {
  const double n0 = r0 * z0;
  double s0 = z1 - 1.0;
  double s1 = g < 0.0 ? 0.0 : std::hypot(n0, z1) - 1.0;
  double s = 0.0;
  for (int it = 0; it < 200; ++it) {
    s = 0.5 * (s0 + s1);
    if (s == s0 || s == s1) break;
    const double ratio0 = n0 / (s + r0);
    const double ratio1 = z1 / (s + 1.0);
    const double gs = ratio0 * ratio0 + ratio1 * ratio1 - 1.0;
    if (gs > 0.0) {
      s0 = s;
    } else if (gs < 0.0) {
      s1 = s;
    } else {
      break;
    }
  }
  return s;
}

// Closest point on the ellipse with semi-axes e0 >= e1 > 0 to (y0, y1), y0, y1 >= 0
// (Eberly 2013, DistancePointEllipse).
Eigen::Vector2d closest_first_quadrant(double e0, double e1, double y0, double y1) {
  if (y1 > 0.0) {
    if (y0 > 0.0) {
      const double z0 = y0 / e0, z1 = y1 / e1;
      const double g = z0 * z0 + z1 * z1 - 1.0;
      if (g == 0.0) return {y0, y1};
      const double r0 = (e0 / e1) * (e0 / e1);
      const double s = get_root(r0, z0, z1, g);
      return {r0 * y0 / (s + r0), y1 / (s + 1.0)};
    }
    return {0.0, e1};
  }
  const double numer0 = e0 * y0, denom0 = e0 * e0 - e1 * e1;
  if (numer0 < denom0) {
    const double x0 = e0 * numer0 / denom0;
    return {x0, e1 * std::sqrt(std::max(0.0, 1.0 - (x0 / e0) * (x0 / e0)))};
  }
  return {e0, 0.0};
}

}  // namespace

Ellipse::Ellipse(double semi_major, double semi_minor) : a_(semi_major), b_(semi_minor) {
  if (!(a_ > 0.0) || !(b_ > 0.0) || !std::isfinite(a_) || !std::isfinite(b_)) {
    throw std::invalid_argument("Ellipse: semi-axes must be finite and > 0, got " +
                                std::to_string(a_) + ", " + std::to_string(b_));
  }
}

double Ellipse::area() const {
  return std::numbers::pi * a_ * b_;
}

double Ellipse::polar_moment() const {
  return 0.25 * std::numbers::pi * a_ * b_ * (a_ * a_ + b_ * b_);
}

Eigen::Vector2d Ellipse::closest_boundary_point(const Eigen::Vector2d& p) const {
  const bool swap = b_ > a_;  // Eberly's routine wants e0 >= e1
  const double e0 = swap ? b_ : a_, e1 = swap ? a_ : b_;
  const double y0 = std::abs(swap ? p.y() : p.x()), y1 = std::abs(swap ? p.x() : p.y());
  Eigen::Vector2d q;
  if (e0 == e1) {  // circle
    const double r = std::hypot(y0, y1);
    q = r == 0.0 ? Eigen::Vector2d(e0, 0.0) : Eigen::Vector2d(e0 * y0 / r, e0 * y1 / r);
  } else {
    q = closest_first_quadrant(e0, e1, y0, y1);
  }
  if (swap) std::swap(q.x(), q.y());
  return {std::copysign(q.x(), p.x()), std::copysign(q.y(), p.y())};
}

double Ellipse::signed_distance(const Eigen::Vector2d& p) const {
  const double d = (p - closest_boundary_point(p)).norm();
  const double level = (p.x() / a_) * (p.x() / a_) + (p.y() / b_) * (p.y() / b_);
  return level < 1.0 ? -d : d;
}

Eigen::Vector2d Ellipse::outward_normal(const Eigen::Vector2d& q) const {
  // Gradient of (x/a)^2 + (y/b)^2.
  const Eigen::Vector2d g(q.x() / (a_ * a_), q.y() / (b_ * b_));
  const double n = g.norm();
  return n == 0.0 ? Eigen::Vector2d(1.0, 0.0) : Eigen::Vector2d(g / n);
}

Eigen::Vector2d Ellipse::support_point(const Eigen::Vector2d& d) const {
  // argmax_{x in E} d.x = diag(a^2, b^2) d / sqrt(a^2 d0^2 + b^2 d1^2).
  const double h = std::sqrt(a_ * a_ * d.x() * d.x() + b_ * b_ * d.y() * d.y());
  return Eigen::Vector2d(a_ * a_ * d.x(), b_ * b_ * d.y()) / h;
}

Eigen::Vector2d Ellipse::boundary_point(double s) const {
  return Eigen::Vector2d(a_ * std::cos(s), b_ * std::sin(s));
}

double Ellipse::bounding_radius() const {
  return std::max(a_, b_);
}

ParticleMesh Ellipse::make_mesh(double h) const {
  if (!(h > 0.0)) throw std::invalid_argument("Ellipse::make_mesh: h must be > 0");
  // Rings counted on the smaller semi-axis, so that no edge is shorter than about h: a particle
  // mesh finer than the fluid mesh makes the rigidity step ill-posed (Glowinski et al. 1999;
  // seed Section 3). Along the major axis the spacing is then h a / b.
  const int n_rings = std::max(1, static_cast<int>(std::lround(std::min(a_, b_) / h)));
  return make_ring_mesh(n_rings, a_, b_);
}

core::Registry<Shape>::Entry ellipse_shape_entry() {
  return {"ellipse",
          "ellipse of `semi_major` x `semi_minor`",
          {core::required(core::positive("semi_major", 0.0, 1e4, "cm",
                                         "semi-axis along the body x axis (required)")),
           core::required(core::positive("semi_minor", 0.0, 1e4, "cm",
                                         "semi-axis along the body y axis (required)"))},
          [](const core::Parameters& p) {
            return std::make_unique<Ellipse>(p.number("semi_major"), p.number("semi_minor"));
          }};
}

}  // namespace dlm::particles
