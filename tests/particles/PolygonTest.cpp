// Convex polygon shape: exact area, centroid and polar moment against closed forms, input
// validation, and the signed distance, closest point, normal, support point and boundary
// parametrisation against brute force (dense boundary samples, a crossing-number inside test
// and finite differences), independent of the polygon's own nearest-edge search.
#include "particles/Polygon.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace dlm::particles {
namespace {

constexpr double pi = std::numbers::pi;
const double sqrt3 = std::sqrt(3.0);

using Vertices = std::vector<Eigen::Vector2d>;

Vertices moved(Vertices v, double theta, const Eigen::Vector2d& shift) {
  const Eigen::Rotation2Dd r(theta);
  for (auto& p : v) p = r * p + shift;
  return v;
}

// Regular n-gon of side s, vertex 0 at angle 0 (counter-clockwise).
Vertices regular(int n, double s) {
  const double circumradius = s / (2.0 * std::sin(pi / n));
  Vertices v;
  for (int k = 0; k < n; ++k) {
    v.emplace_back(circumradius * std::cos(2 * pi * k / n),
                   circumradius * std::sin(2 * pi * k / n));
  }
  return v;
}

// Polar moment of the regular n-gon of side s about its centre: n isosceles triangles of base
// s and height r = (s/2) cot(pi/n), each with J about the apex = (s r / 2)(r^2/2 + s^2/24), so
// J = n s^4 c (1 + 3 c^2) / 96, c = cot(pi/n) (square: s^4/6; equilateral triangle:
// sqrt(3) s^4/48; hexagon: 5 sqrt(3) s^4/8).
double regular_polar_moment(int n, double s) {
  const double c = 1.0 / std::tan(pi / n);
  return n * std::pow(s, 4) * c * (1.0 + 3.0 * c * c) / 96.0;
}

void expect_moments(const Polygon& p, double area, const Eigen::Vector2d& centroid, double j) {
  EXPECT_NEAR(p.area(), area, 1e-14 * area);
  EXPECT_NEAR((p.input_centroid() - centroid).norm(), 0.0, 1e-14 * (1.0 + centroid.norm()));
  EXPECT_NEAR(p.polar_moment(), j, 1e-13 * j);
  EXPECT_NEAR(p.moment_of_inertia(2.5), 2.5 * j, 1e-13 * j);
  EXPECT_NEAR(p.mass(2.5), 2.5 * area, 1e-14 * area);
  // Body frame: the stored vertices have their centroid at the origin.
  Eigen::Vector2d first = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < p.vertices().size(); ++k) {
    const Eigen::Vector2d& a = p.vertices()[k];
    const Eigen::Vector2d& b = p.vertices()[(k + 1) % p.vertices().size()];
    first += (a + b) * (a.x() * b.y() - a.y() * b.x()) / 6.0;  // Bourke (1988), A C
  }
  EXPECT_NEAR(first.norm(), 0.0, 1e-15 * std::pow(p.bounding_radius(), 3));
}

TEST(Polygon, SquareMoments) {
  // Side a: A = a^2, J = a^4 / 6 (regular_polar_moment, n = 4); given off the origin, rotated.
  const double a = 0.25;
  const Eigen::Vector2d c(3.0, -1.5);
  const Polygon p(moved({{0, 0}, {a, 0}, {a, a}, {0, a}}, 0.3, c));
  expect_moments(p, a * a, c + Eigen::Rotation2Dd(0.3) * Eigen::Vector2d(a / 2, a / 2),
                 std::pow(a, 4) / 6.0);
  EXPECT_NEAR(p.bounding_radius(), a / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(p.perimeter(), 4 * a, 1e-15);
  EXPECT_EQ(p.name(), "polygon");
  EXPECT_EQ(p.kind(), ShapeKind::polygon);
}

TEST(Polygon, RectangleMoments) {
  // a x b rectangle: J = A (a^2 + b^2) / 12 (sum of the two centroidal second moments,
  // b a^3/12 + a b^3/12); aspect 10.
  const double a = 1.0, b = 0.1;
  const Eigen::Vector2d c(-0.4, 0.7);
  const Polygon p(
      moved({{-a / 2, -b / 2}, {a / 2, -b / 2}, {a / 2, b / 2}, {-a / 2, b / 2}}, 1.1, c));
  expect_moments(p, a * b, c, a * b * (a * a + b * b) / 12.0);
}

TEST(Polygon, TriangleMoments) {
  // Equilateral triangle of side s: A = sqrt(3) s^2 / 4, centroid at a third of the height,
  // J = sqrt(3) s^4 / 48 about the centroid.
  const double s = 0.3;
  const Polygon eq({{0, 0}, {s, 0}, {s / 2, sqrt3 * s / 2}});
  expect_moments(eq, sqrt3 * s * s / 4, {s / 2, sqrt3 * s / 6}, sqrt3 * std::pow(s, 4) / 48);
  EXPECT_NEAR(regular_polar_moment(3, s), sqrt3 * std::pow(s, 4) / 48, 1e-18);
  // Right triangle with legs 3 and 4: A = 6, centroid (1, 4/3), J = b h (b^2 + h^2) / 36 = 25/3
  // (centroidal moments b h^3/36 and h b^3/36 of a triangle, standard tables).
  const Polygon right({{0, 0}, {3, 0}, {0, 4}});
  expect_moments(right, 6.0, {1.0, 4.0 / 3.0}, 25.0 / 3.0);
}

TEST(Polygon, RegularHexagonMoments) {
  // Side s: A = 3 sqrt(3) s^2 / 2, J = 5 sqrt(3) s^4 / 8.
  const double s = 0.1;
  const Eigen::Vector2d c(0.5, 0.25);
  const Polygon p(moved(regular(6, s), 0.2, c));
  expect_moments(p, 1.5 * sqrt3 * s * s, c, 5.0 * sqrt3 * std::pow(s, 4) / 8.0);
  EXPECT_NEAR(regular_polar_moment(6, s), 5.0 * sqrt3 * std::pow(s, 4) / 8.0, 1e-18);
  EXPECT_NEAR(p.bounding_radius(), s, 1e-15);
}

TEST(Polygon, ClockwiseInputIsReversed) {
  const Vertices cw{{0, 0}, {0, 1}, {2, 1}, {2, 0}};
  const Polygon p(cw);
  EXPECT_NEAR(p.area(), 2.0, 1e-15);
  EXPECT_NEAR(p.polar_moment(), 2.0 * 5.0 / 12.0, 1e-15);
  ASSERT_EQ(p.n_vertices(), 4);
  // Vertex 0 stays first, then the input order reversed: (0,0), (2,0), (2,1), (0,1).
  const Vertices ccw{{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR((p.vertices()[k] + p.input_centroid() - ccw[k]).norm(), 0.0, 1e-15) << k;
  }
}

// The message of the std::invalid_argument thrown by Polygon(v), or "" if none.
std::string rejection(const Vertices& v) {
  try {
    const Polygon p(v);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Polygon, ValidationNamesTheRule) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(rejection({{0, 0}, {1, 0}}).find("at least 3 vertices, got 2"), std::string::npos);
  EXPECT_NE(rejection({}).find("at least 3 vertices"), std::string::npos);
  EXPECT_NE(rejection({{0, 0}, {1, nan}, {0, 1}}).find("vertex 1 is not finite"),
            std::string::npos);
  EXPECT_NE(rejection({{0, 0}, {1, 0}, {inf, 1}}).find("not finite"), std::string::npos);
  EXPECT_NE(rejection({{0, 0}, {1, 0}, {1, 1}, {1, 0}}).find("repeated vertex"), std::string::npos);
  EXPECT_NE(rejection({{0, 0}, {1, 0}, {2, 0}}).find("zero area"), std::string::npos);
  // A vertex in the middle of an edge (collinear) and a dart (reflex vertex 3).
  const std::string collinear = rejection({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {0, 1}});
  EXPECT_NE(collinear.find("not convex: vertex 1"), std::string::npos) << collinear;
  EXPECT_NE(collinear.find("collinear"), std::string::npos);
  const std::string reflex = rejection({{0, 0}, {2, 1}, {0, 2}, {1, 1}});
  EXPECT_NE(reflex.find("not convex: vertex 3"), std::string::npos) << reflex;
  EXPECT_NE(reflex.find("reflex"), std::string::npos);
  // A pentagram turns left at every vertex but winds twice.
  Vertices star;
  for (int k = 0; k < 5; ++k) star.emplace_back(std::cos(4 * pi * k / 5), std::sin(4 * pi * k / 5));
  EXPECT_NE(rejection(star).find("winds more than once"), std::string::npos) << rejection(star);
  // All messages start with the class name.
  EXPECT_EQ(reflex.rfind("Polygon: ", 0), 0u);
  EXPECT_EQ(rejection({{0, 0}, {1, 0}, {0, 1}}), "");
  EXPECT_THROW(Polygon({{0, 0}, {1, 0}, {0, 1}}).make_mesh(0.0), std::invalid_argument);
}

// Crossing-number (ray casting) point-in-polygon test: independent of convexity and of the
// edge normals the class uses.
bool inside_by_crossings(const Vertices& v, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t k = 0, l = v.size() - 1; k < v.size(); l = k++) {
    if ((v[k].y() > p.y()) != (v[l].y() > p.y()) &&
        p.x() < (v[l].x() - v[k].x()) * (p.y() - v[k].y()) / (v[l].y() - v[k].y()) + v[k].x()) {
      in = !in;
    }
  }
  return in;
}

// Dense boundary samples, vertices included: n_per_edge points on every edge.
Vertices boundary_samples(const Polygon& p, int n_per_edge) {
  const Vertices& v = p.vertices();
  Vertices s;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Eigen::Vector2d e = v[(k + 1) % v.size()] - v[k];
    for (int j = 0; j < n_per_edge; ++j)
      s.push_back(v[k] + (static_cast<double>(j) / n_per_edge) * e);
  }
  return s;
}

struct Sampled {
  double distance;
  Eigen::Vector2d point;
};

Sampled nearest_sample(const Vertices& samples, const Eigen::Vector2d& p) {
  Sampled best{1e300, Eigen::Vector2d::Zero()};
  for (const auto& q : samples) {
    const double d = (q - p).norm();
    if (d < best.distance) best = {d, q};
  }
  return best;
}

// Test points: uniform in a box around the polygon, and within [1e-9, 1e-3] of a vertex.
Vertices test_points(const Polygon& p, int n, unsigned seed) {
  std::mt19937 rng(seed);
  const double r = p.bounding_radius();
  std::uniform_real_distribution<double> u(-1.5 * r, 1.5 * r), ang(0.0, 2 * pi), lg(-9.0, -3.0);
  Vertices pts;
  for (int k = 0; k < n; ++k) pts.emplace_back(u(rng), u(rng));
  for (int k = 0; k < n / 4; ++k) {
    const Eigen::Vector2d& v = p.vertices()[k % p.n_vertices()];
    const double a = ang(rng), d = r * std::pow(10.0, lg(rng));
    pts.push_back(v + d * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return pts;
}

const std::vector<Polygon>& test_polygons() {
  static const std::vector<Polygon> polygons{
      Polygon({{0, 0}, {0.25, 0}, {0.25, 0.25}, {0, 0.25}}),
      Polygon(moved({{-0.5, -0.05}, {0.5, -0.05}, {0.5, 0.05}, {-0.5, 0.05}}, 0.4, {0.1, 0.2})),
      Polygon({{0, 0}, {0.3, 0}, {0.15, 0.15 * sqrt3}}),
      Polygon(moved(regular(6, 0.1), 0.2, {0, 0})),
      Polygon({{0, 0}, {0.4, 0.05}, {0.35, 0.2}, {0.1, 0.25}, {-0.05, 0.1}}),  // irregular
  };
  return polygons;
}

TEST(Polygon, SignedDistanceAndClosestPointMatchBruteForce) {
  constexpr int n_per_edge = 20000;
  for (std::size_t ip = 0; ip < test_polygons().size(); ++ip) {
    const Polygon& p = test_polygons()[ip];
    const Vertices samples = boundary_samples(p, n_per_edge);
    double max_spacing = 0.0;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      max_spacing = std::max(max_spacing, (samples[(k + 1) % samples.size()] - samples[k]).norm());
    }
    for (const Eigen::Vector2d& x : test_points(p, 400, 3 + static_cast<unsigned>(ip))) {
      const double sd = p.signed_distance(x);
      const Sampled brute = nearest_sample(samples, x);
      // Sign from an independent inside test (points within 1e-12 of the boundary: either).
      if (std::abs(sd) > 1e-12) {
        EXPECT_EQ(sd < 0.0, inside_by_crossings(p.vertices(), x));
      }
      // The nearest sample overestimates the distance d by at most
      // sqrt(d^2 + (delta/2)^2) - d <= min(delta/2, delta^2/(8 d)), delta the sample spacing,
      // and never underestimates it.
      const double d = std::abs(sd);
      const double sampling = std::min(0.5 * max_spacing, max_spacing * max_spacing / (8.0 * d));
      EXPECT_LE(d, brute.distance + 1e-15) << ip << " " << x.transpose();
      EXPECT_GE(d, brute.distance - sampling - 1e-15) << ip << " " << x.transpose();
      // The closest point is on the boundary, at the distance, and near the nearest sample
      // (unless the point is about equidistant from two edges).
      const Eigen::Vector2d q = p.closest_boundary_point(x);
      EXPECT_NEAR((x - q).norm(), d, 1e-15);
      EXPECT_NEAR(p.signed_distance(q), 0.0, 1e-15);
      // |x - s|^2 >= d^2 + |s - q|^2 for the boundary points s near q (x - q lies in the
      // normal cone at q), so the nearest sample is within sqrt(2 d e + e^2) of q, e the
      // overestimate; a sample near another edge could only win on the medial axis.
      EXPECT_LE((q - brute.point).norm(),
                std::sqrt(2.0 * d * sampling + sampling * sampling) + 1e-15)
          << "(ambiguous only on the medial axis) " << ip << " " << x.transpose();
    }
  }
}

TEST(Polygon, NormalIsTheSignedDistanceGradient) {
  // At a point x off the medial axis, grad sd(x) = (x - q)/|x - q| outside and the normal of
  // the nearest edge inside; outward_normal(q) of the boundary point q equals it. Central
  // differences with step 1e-7 r: truncation zero (sd is piecewise linear or a cone), round-off
  // about 1e-16 r / 1e-7 r.
  for (std::size_t ip = 0; ip < test_polygons().size(); ++ip) {
    const Polygon& p = test_polygons()[ip];
    const double eps = 1e-7 * p.bounding_radius();
    int n_checked = 0;
    for (const Eigen::Vector2d& x : test_points(p, 400, 17 + static_cast<unsigned>(ip))) {
      const double sd = p.signed_distance(x);
      if (std::abs(sd) < 1e-3 * p.bounding_radius()) continue;  // keep the stencil on one side
      const Eigen::Vector2d g((p.signed_distance(x + Eigen::Vector2d(eps, 0)) -
                               p.signed_distance(x - Eigen::Vector2d(eps, 0))) /
                                  (2 * eps),
                              (p.signed_distance(x + Eigen::Vector2d(0, eps)) -
                               p.signed_distance(x - Eigen::Vector2d(0, eps))) /
                                  (2 * eps));
      if (std::abs(g.norm() - 1.0) > 1e-6) continue;  // stencil across the medial axis
      const Eigen::Vector2d q = p.closest_boundary_point(x);
      const Eigen::Vector2d n = p.outward_normal(q);
      EXPECT_NEAR(n.norm(), 1.0, 1e-15);
      if (sd > 0.0) {
        EXPECT_NEAR(((x - q) / sd - g).norm(), 0.0, 1e-6);
      }
      // On an edge (q not a vertex) the normal is the gradient; at a vertex the gradient is the
      // direction to x, and the normal is the bisector of the two edge normals.
      bool at_vertex = false;
      for (const auto& v : p.vertices()) at_vertex = at_vertex || (q - v).norm() < 1e-14;
      if (!at_vertex) {
        EXPECT_NEAR((n - g).norm(), 0.0, 1e-6) << ip << " " << x.transpose();
        ++n_checked;
      }
    }
    EXPECT_GT(n_checked, 100);
  }
  // Vertex normal: the bisector. Unit square corner (1, 1) relative to the centroid.
  const Polygon sq({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_NEAR((sq.outward_normal({0.5, 0.5}) - Eigen::Vector2d(1, 1).normalized()).norm(), 0.0,
              1e-15);
  EXPECT_NEAR((sq.outward_normal({0.5, 0.1}) - Eigen::Vector2d(1, 0)).norm(), 0.0, 1e-15);
}

TEST(Polygon, SupportPoint) {
  // Against the maximum of d.x over dense boundary samples (vertices included: exact).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(0.0, 2 * pi);
  for (const Polygon& p : test_polygons()) {
    const Vertices samples = boundary_samples(p, 100);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector2d d(std::cos(ang(rng)), std::sin(ang(rng)));
      double best = -1e300;
      for (const auto& s : samples) best = std::max(best, d.dot(s));
      EXPECT_NEAR(d.dot(p.support_point(d)), best, 1e-15);
    }
  }
  // An edge normal to d: its midpoint (the middle of the face a resting box presses on), not
  // the first vertex found. This failed before (the support point was the corner (-1/2, -1/2)).
  const Polygon sq({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_NEAR((sq.support_point({0, -1}) - Eigen::Vector2d(0, -0.5)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((sq.support_point({1, 0}) - Eigen::Vector2d(0.5, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((sq.support_point({-1, 0}) - Eigen::Vector2d(-0.5, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((sq.support_point({0, 1}) - Eigen::Vector2d(0, 0.5)).norm(), 0.0, 1e-15);
  // d from a rotation by pi/2 (components 6e-17 off axis): still the midpoint.
  const Eigen::Vector2d d =
      Eigen::Rotation2Dd(pi / 2).toRotationMatrix().transpose() * Eigen::Vector2d(-1, 0);
  EXPECT_NEAR((sq.support_point(d) - Eigen::Vector2d(0, 0.5)).norm(), 0.0, 1e-15);
  // Slightly tilted: the corner.
  EXPECT_NEAR(
      (sq.support_point(Eigen::Vector2d(1e-6, -1).normalized()) - Eigen::Vector2d(0.5, -0.5))
          .norm(),
      0.0, 1e-15);
}

TEST(Polygon, BoundaryPointIsAnArcLengthParametrisation) {
  for (const Polygon& p : test_polygons()) {
    const double len = p.perimeter();
    // Vertex k at s = 2 pi (arc length to vertex k) / perimeter, vertex 0 at s = 0.
    double arc = 0.0;
    for (int k = 0; k < p.n_vertices(); ++k) {
      EXPECT_NEAR((p.boundary_point(2 * pi * arc / len) - p.vertices()[k]).norm(), 0.0, 1e-15);
      arc += (p.vertices()[(k + 1) % p.n_vertices()] - p.vertices()[k]).norm();
    }
    EXPECT_NEAR(arc, len, 1e-15);
    double twice_area = 0.0;
    constexpr int n = 997;
    for (int k = 0; k < n; ++k) {
      const double s = 2 * pi * (k + 0.37) / n;
      const Eigen::Vector2d x = p.boundary_point(s);
      // On the boundary; periodic (also for s just outside [0, 2 pi)).
      EXPECT_NEAR(p.signed_distance(x), 0.0, 1e-15);
      EXPECT_NEAR((p.boundary_point(s + 2 * pi) - x).norm(), 0.0, 1e-14);
      EXPECT_NEAR((p.boundary_point(s - 2 * pi) - x).norm(), 0.0, 1e-14);
      EXPECT_NEAR((p.boundary_point(s - 4 * pi) - x).norm(), 0.0, 1e-14);
      // Unit speed in arc length: |x(s + ds) - x(s)| = len ds / (2 pi) (the chord equals the
      // arc when both points are on one edge, shorter across a vertex).
      const double ds = 1e-6;
      const double chord = (p.boundary_point(s + ds) - x).norm();
      EXPECT_LE(chord, len * ds / (2 * pi) * (1 + 1e-8));
      EXPECT_GT(chord, 0.7 * len * ds / (2 * pi));
      const Eigen::Vector2d y = p.boundary_point(2 * pi * (k + 1.37) / n);
      twice_area += x.x() * y.y() - x.y() * y.x();
    }
    // Counter-clockwise: the sampled polygon's shoelace area is positive and close to the area.
    EXPECT_NEAR(0.5 * twice_area, p.area(), 0.01 * p.area());
    EXPECT_NEAR((p.boundary_point(-1e-17) - p.vertices()[0]).norm(), 0.0, 1e-15);
    EXPECT_NEAR((p.boundary_point(2 * pi) - p.vertices()[0]).norm(), 0.0, 1e-15);
  }
}

}  // namespace
}  // namespace dlm::particles
