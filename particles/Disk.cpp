#include "particles/Disk.hpp"

#include "particles/RingMesh.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dlm::particles {

Disk::Disk(double radius) : radius_(radius) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw std::invalid_argument("Disk: radius must be finite and > 0, got " +
                                std::to_string(radius));
  }
}

double Disk::area() const {
  return std::numbers::pi * radius_ * radius_;
}

double Disk::polar_moment() const {
  return 0.5 * std::numbers::pi * std::pow(radius_, 4);
}

double Disk::signed_distance(const Eigen::Vector2d& p) const {
  return p.norm() - radius_;
}

Eigen::Vector2d Disk::closest_boundary_point(const Eigen::Vector2d& p) const {
  const double r = p.norm();
  if (r == 0.0) return Eigen::Vector2d(radius_, 0.0);
  return p * (radius_ / r);
}

Eigen::Vector2d Disk::outward_normal(const Eigen::Vector2d& q) const {
  const double r = q.norm();
  return r == 0.0 ? Eigen::Vector2d(1.0, 0.0) : Eigen::Vector2d(q / r);
}

Eigen::Vector2d Disk::support_point(const Eigen::Vector2d& d) const {
  return radius_ * d.normalized();
}

Eigen::Vector2d Disk::boundary_point(double s) const {
  return Eigen::Vector2d(radius_ * std::cos(s), radius_ * std::sin(s));
}

ParticleMesh Disk::make_mesh(double h) const {
  if (!(h > 0.0)) throw std::invalid_argument("Disk::make_mesh: h must be > 0");
  const int n_rings = std::max(1, static_cast<int>(std::lround(radius_ / h)));
  return make_ring_mesh(n_rings, radius_, radius_);
}

core::Registry<Shape>::Entry disk_shape_entry() {
  return {"disk",
          "circular disk of `radius`",
          {core::positive("radius", 0.1, 1e4, "cm", "disk radius")},
          [](const core::Parameters& p) { return std::make_unique<Disk>(p.number("radius")); }};
}

}  // namespace dlm::particles
