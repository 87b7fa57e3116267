#include "particles/Polygon.hpp"

#include "particles/PolygonMesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace dlm::particles {

namespace {

using Vertices = std::vector<Eigen::Vector2d>;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

std::string str(const Eigen::Vector2d& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ")";
  return os.str();
}

[[noreturn]] void reject(const std::string& rule) {
  throw std::invalid_argument("Polygon: " + rule);
}

void check_count_and_finite(const Vertices& v) {
  if (v.size() < 3) reject("needs at least 3 vertices, got " + std::to_string(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!v[k].allFinite()) reject("vertex " + std::to_string(k) + " is not finite: " + str(v[k]));
  }
}

// Largest distance from vertex 0: the length scale of the tolerances below.
double extent(const Vertices& v) {
  double r = 0.0;
  for (const auto& p : v) r = std::max(r, (p - v[0]).norm());
  return r;
}

void check_distinct(const Vertices& v, double scale) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (std::size_t j = i + 1; j < v.size(); ++j) {
      if ((v[i] - v[j]).norm() <= 1e-12 * scale) {
        reject("vertices " + std::to_string(i) + " and " + std::to_string(j) +
               " coincide (repeated vertex " + str(v[i]) + ")");
      }
    }
  }
}

// Shoelace formula, A = 1/2 sum_k (p_k x p_{k+1}), with p relative to vertex 0 (round-off);
// positive for counter-clockwise vertices.
double shoelace_area(const Vertices& v) {
  double sum = 0.0;
  for (std::size_t k = 1; k + 1 < v.size(); ++k) sum += cross(v[k] - v[0], v[k + 1] - v[0]);
  return 0.5 * sum;
}

// Strict convexity of a counter-clockwise list: every vertex turns left (cross product of the
// incoming and outgoing edges > 0), and the turning angles add up to 2 pi (one winding: a
// pentagram turns left everywhere but winds twice).
void check_convex(const Vertices& v) {
  const std::size_t n = v.size();
  double turning = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d e_in = v[k] - v[(k + n - 1) % n], e_out = v[(k + 1) % n] - v[k];
    const double c = cross(e_in, e_out);
    if (!(c > 1e-12 * e_in.norm() * e_out.norm())) {
      reject("not convex: vertex " + std::to_string(k) + " " + str(v[k]) +
             " is reflex or collinear with its neighbours (strictly convex vertices only)");
    }
    turning += std::atan2(c, e_in.dot(e_out));
  }
  if (turning > 3.0 * std::numbers::pi) reject("not convex: the vertex list winds more than once");
}

// Centroid C = 1/(6A) sum_k (p_k + p_{k+1}) (p_k x p_{k+1}) (Bourke 1988), p relative to vertex 0.
Eigen::Vector2d centroid(const Vertices& v, double area) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (std::size_t k = 1; k + 1 < v.size(); ++k) {
    const Eigen::Vector2d a = v[k] - v[0], b = v[k + 1] - v[0];
    sum += (a + b) * cross(a, b);
  }
  return v[0] + sum / (6.0 * area);
}

// Polar second moment about the origin, J = I_x + I_y with
// I_x = 1/12 sum_k (p_k x p_{k+1}) (y_k^2 + y_k y_{k+1} + y_{k+1}^2) and I_y likewise in x
// (Steger 1996; Bourke 1988): J = 1/12 sum_k (p_k x p_{k+1}) (p_k.p_k + p_k.p_{k+1} +
// p_{k+1}.p_{k+1}).
double polar_moment_about_origin(const Vertices& v) {
  double sum = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Eigen::Vector2d& a = v[k];
    const Eigen::Vector2d& b = v[(k + 1) % v.size()];
    sum += cross(a, b) * (a.dot(a) + a.dot(b) + b.dot(b));
  }
  return sum / 12.0;
}

}  // namespace

Polygon::Polygon(std::vector<Eigen::Vector2d> vertices) : vertices_(std::move(vertices)) {
  check_count_and_finite(vertices_);
  const double scale = extent(vertices_);
  check_distinct(vertices_, scale);
  const double signed_area = shoelace_area(vertices_);
  if (!(std::abs(signed_area) > 1e-12 * scale * scale)) reject("zero area (collinear vertices)");
  if (signed_area < 0.0) std::reverse(vertices_.begin() + 1, vertices_.end());  // clockwise input
  check_convex(vertices_);
  area_ = std::abs(signed_area);
  input_centroid_ = centroid(vertices_, area_);
  for (auto& v : vertices_) v -= input_centroid_;  // body frame: centroid at the origin
  polar_moment_ = polar_moment_about_origin(vertices_);
  const int n = n_vertices();
  arc_.assign(1, 0.0);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d e = vertices_[(k + 1) % n] - vertices_[k];
    normals_.push_back(Eigen::Vector2d(e.y(), -e.x()).normalized());  // e turned clockwise
    arc_.push_back(arc_.back() + e.norm());
    bounding_radius_ = std::max(bounding_radius_, vertices_[k].norm());
  }
}

Eigen::Vector2d Polygon::closest_on_edge(int k, const Eigen::Vector2d& p) const {
  const Eigen::Vector2d& a = vertices_[k];
  const Eigen::Vector2d& b = vertices_[(k + 1) % n_vertices()];
  const Eigen::Vector2d e = b - a;
  // Projection parameter of p on the edge line, clamped to the segment (end points exact).
  const double t = (p - a).dot(e) / e.squaredNorm();
  if (t <= 0.0) return a;
  if (t >= 1.0) return b;
  return a + t * e;
}

int Polygon::nearest_edge(const Eigen::Vector2d& p) const {
  int best = 0;
  double best_d2 = (p - closest_on_edge(0, p)).squaredNorm();
  for (int k = 1; k < n_vertices(); ++k) {
    const double d2 = (p - closest_on_edge(k, p)).squaredNorm();
    if (d2 < best_d2) {
      best = k;
      best_d2 = d2;
    }
  }
  return best;
}

double Polygon::signed_distance(const Eigen::Vector2d& p) const {
  // Convex polygon: p is inside iff it lies behind every edge line, and then its distance to the
  // boundary is the smallest distance to an edge line, -max_k n_k.(p - v_k).
  double level = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < n_vertices(); ++k) level = std::max(level, normals_[k].dot(p - vertices_[k]));
  if (level <= 0.0) return level;
  return (p - closest_boundary_point(p)).norm();
}

Eigen::Vector2d Polygon::closest_boundary_point(const Eigen::Vector2d& p) const {
  return closest_on_edge(nearest_edge(p), p);
}

Eigen::Vector2d Polygon::outward_normal(const Eigen::Vector2d& q) const {
  const int n = n_vertices();
  const int k = nearest_edge(q);
  const Eigen::Vector2d c = closest_on_edge(k, q);
  const double tol = 1e-12 * bounding_radius_;
  if ((c - vertices_[k]).norm() <= tol)
    return (normals_[(k + n - 1) % n] + normals_[k]).normalized();
  if ((c - vertices_[(k + 1) % n]).norm() <= tol) {
    return (normals_[k] + normals_[(k + 1) % n]).normalized();
  }
  return normals_[k];
}

Eigen::Vector2d Polygon::support_point(const Eigen::Vector2d& d) const {
  const int n = n_vertices();
  int best = 0;
  for (int k = 1; k < n; ++k) {
    if (d.dot(vertices_[k]) > d.dot(vertices_[best])) best = k;
  }
  // Strict convexity: only the two neighbours of the extreme vertex can tie with it.
  const double tol = 1e-12 * bounding_radius_ * d.norm();
  const int next = (best + 1) % n, prev = (best + n - 1) % n;
  if (d.dot(vertices_[best] - vertices_[next]) <= tol) {
    return 0.5 * (vertices_[best] + vertices_[next]);
  }
  if (d.dot(vertices_[best] - vertices_[prev]) <= tol) {
    return 0.5 * (vertices_[best] + vertices_[prev]);
  }
  return vertices_[best];
}

Eigen::Vector2d Polygon::boundary_point(double s) const {
  // Arc length from vertex 0: perimeter * (s / 2 pi modulo 1).
  const double turns = s / (2.0 * std::numbers::pi);
  const double arc = (turns - std::floor(turns)) * perimeter();
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), arc);
  const int k = std::clamp(static_cast<int>(it - arc_.begin()) - 1, 0, n_vertices() - 1);
  const double t = (arc - arc_[k]) / (arc_[k + 1] - arc_[k]);
  return vertices_[k] + t * (vertices_[(k + 1) % n_vertices()] - vertices_[k]);
}

ParticleMesh Polygon::make_mesh(double h) const {
  if (!(h > 0.0) || !std::isfinite(h)) {
    throw std::invalid_argument("Polygon::make_mesh: h must be finite and > 0");
  }
  return make_polygon_mesh(vertices_, h);
}

core::Registry<Shape>::Entry polygon_shape_entry() {
  return {"polygon",
          "convex polygon of `vertices` (centroid at the body centre)",
          {core::required(core::number_list(
              "vertices", 6, -1e4, 1e4, "cm",
              "(required) x0, y0, x1, y1, ...: at least 3 vertices in order along the "
              "boundary, strictly convex; shifted so that the centroid is the "
              "body centre (x, y)"))},
          [](const core::Parameters& p) {
            const std::vector<double>& xy = p.list("vertices");
            if (xy.size() % 2 != 0)
              throw std::invalid_argument(
                  "polygon vertices: an even count of numbers (x, y pairs) "
                  "is needed, got " +
                  std::to_string(xy.size()));
            std::vector<Eigen::Vector2d> v;
            for (std::size_t k = 0; k + 1 < xy.size(); k += 2) v.emplace_back(xy[k], xy[k + 1]);
            return std::make_unique<Polygon>(std::move(v));
          }};
}

}  // namespace dlm::particles
