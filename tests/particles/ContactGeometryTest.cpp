// Collision geometry: closest-point contacts of every shape pair and of walls, against exact
// values and brute-force sampled distances; polygon rows (exact separating-axis contact, disk,
// wall, the generic routine for ellipse-polygon) and the generic routine against the
// specialised rows.
#include "particles/ContactGeometry.hpp"
#include "particles/Disk.hpp"
#include "particles/Ellipse.hpp"
#include "particles/Polygon.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace dlm::particles {
namespace {

constexpr double pi = std::numbers::pi;

Eigen::Vector2d world_point(const Shape& s, const Pose& p, double t) {
  return p.x + rotation(p.theta) * s.boundary_point(t);
}

// Sampled boundary-to-boundary distance (separated bodies).
double sampled_gap(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb, int n) {
  std::vector<Eigen::Vector2d> qb(n);
  for (int k = 0; k < n; ++k) qb[k] = world_point(b, pb, 2 * pi * k / n);
  double best = 1e300;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d p = world_point(a, pa, 2 * pi * k / n);
    for (const auto& q : qb) best = std::min(best, (p - q).squaredNorm());
  }
  return std::sqrt(best);
}

TEST(ContactGeometry, DiskDisk) {
  const Disk a(0.1), b(0.2);
  const Contact c = collide(a, Pose{{1.0, 1.0}, 0.0}, b, Pose{{1.3, 1.4}, 0.7});
  EXPECT_DOUBLE_EQ(c.gap, 0.5 - 0.3);
  EXPECT_NEAR(c.normal.x(), 0.6, 1e-15);
  EXPECT_NEAR(c.normal.y(), 0.8, 1e-15);
  EXPECT_NEAR((c.point_i - Eigen::Vector2d(1.06, 1.08)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((c.point_j - Eigen::Vector2d(1.18, 1.24)).norm(), 0.0, 1e-15);
  // Overlap: negative gap.
  EXPECT_NEAR(collide(a, Pose{{1.0, 1.0}, 0.0}, b, Pose{{1.25, 1.0}, 0.0}).gap, -0.05, 1e-15);
}

TEST(ContactGeometry, DiskWall) {
  const Disk d(0.1);
  const Pose p{{0.15, 0.5}, 0.0};
  const Contact left = collide_wall(d, p, Wall::left, 2.0, 8.0);
  EXPECT_NEAR(left.gap, 0.05, 1e-15);
  EXPECT_EQ(left.normal, Eigen::Vector2d(-1.0, 0.0));
  EXPECT_NEAR(collide_wall(d, p, Wall::right, 2.0, 8.0).gap, 2.0 - 0.25, 1e-15);
  EXPECT_NEAR(collide_wall(d, p, Wall::bottom, 2.0, 8.0).gap, 0.4, 1e-15);
  EXPECT_NEAR(collide_wall(d, p, Wall::top, 2.0, 8.0).gap, 8.0 - 0.6, 1e-15);
}

TEST(ContactGeometry, EllipseWallIsTheSupportDistance) {
  const Ellipse e(0.2, 0.1);
  for (double th : {0.0, 0.3, pi / 4, 1.2, 2.0}) {
    const Pose p{{0.5, 0.25}, th};
    const Contact c = collide_wall(e, p, Wall::bottom, 2.0, 8.0);
    // Lowest point: y = 0.25 - sqrt(a^2 sin^2 + b^2 cos^2).
    const double h = std::sqrt(0.04 * std::pow(std::sin(th), 2) + 0.01 * std::pow(std::cos(th), 2));
    EXPECT_NEAR(c.gap, 0.25 - h, 1e-14) << th;
    EXPECT_NEAR(c.point_i.y(), 0.25 - h, 1e-14);
  }
}

TEST(ContactGeometry, EllipseEllipseClosestPointMatchesBruteForce) {
  const Ellipse a(0.2, 0.08), b(0.15, 0.1);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ang(0.0, 2 * pi), gap(0.005, 0.1);
  for (int k = 0; k < 12; ++k) {
    const Pose pa{{1.0, 1.0}, ang(rng)};
    // Place b along a random direction, far, then pull it in to about the wanted gap.
    const double dir = ang(rng);
    const Eigen::Vector2d d(std::cos(dir), std::sin(dir));
    Pose pb{pa.x + 0.6 * d, ang(rng)};
    const double g0 = collide(a, pa, b, pb).gap;
    pb.x -= (g0 - gap(rng)) * d;
    const Contact c = collide(a, pa, b, pb);
    ASSERT_GT(c.gap, 0.0);
    const double brute = sampled_gap(a, pa, b, pb, 3000);
    // Sampling overestimates by at most about (2 pi a/n)^2/R: 2e-6 here.
    EXPECT_LE(c.gap, brute + 1e-12);
    EXPECT_NEAR(c.gap, brute, 5e-6) << k;
    // Consistency: |point_j - point_i| = gap, along the normal.
    EXPECT_NEAR((c.point_j - c.point_i).norm(), c.gap, 1e-9);
    EXPECT_NEAR((c.point_j - c.point_i).normalized().dot(c.normal), 1.0, 1e-6);
    // Symmetry: swapping the bodies flips the normal, same gap.
    const Contact s = collide(b, pb, a, pa);
    EXPECT_NEAR(s.gap, c.gap, 1e-9);
    EXPECT_NEAR(s.normal.dot(c.normal), -1.0, 1e-6);
  }
}

TEST(ContactGeometry, EllipseDiskMatchesBruteForce) {
  const Ellipse e(0.25, 0.1);
  const Disk d(0.05);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(0.0, 2 * pi);
  for (int k = 0; k < 12; ++k) {
    const Pose pe{{1.0, 1.0}, ang(rng)};
    const double dir = ang(rng);
    const Pose pd{pe.x + 0.33 * Eigen::Vector2d(std::cos(dir), std::sin(dir)), 0.0};
    const Contact c = collide(e, pe, d, pd);
    EXPECT_NEAR(c.gap, sampled_gap(e, pe, d, pd, 3000), 5e-6);
    const Contact s = collide(d, pd, e, pe);  // disk-ellipse row
    EXPECT_NEAR(s.gap, c.gap, 1e-15);
    EXPECT_NEAR(s.normal.dot(c.normal), -1.0, 1e-15);
  }
}

TEST(ContactGeometry, OverlappingEllipsesHaveNegativeGap) {
  const Ellipse a(0.2, 0.1);
  const Contact c = collide(a, Pose{{1.0, 1.0}, 0.0}, a, Pose{{1.35, 1.0}, 0.0});
  EXPECT_NEAR(c.gap, -0.05, 1e-9);  // tips overlap by 0.05 along the major axis
  EXPECT_NEAR(c.normal.x(), 1.0, 1e-6);
}

// ---- polygons ----

std::vector<Eigen::Vector2d> rectangle(double a, double b) {
  return {{-a / 2, -b / 2}, {a / 2, -b / 2}, {a / 2, b / 2}, {-a / 2, b / 2}};
}

// Dense world-frame boundary samples of a shape, n of them by its parametrisation, plus the
// vertices of a polygon (the closest points of polygons are at vertices, which the samples
// would otherwise miss by up to a sample spacing).
std::vector<Eigen::Vector2d> world_samples(const Shape& s, const Pose& p, int n) {
  std::vector<Eigen::Vector2d> w;
  for (int k = 0; k < n; ++k) w.push_back(world_point(s, p, 2 * pi * k / n));
  if (const auto* poly = dynamic_cast<const Polygon*>(&s)) {
    for (const auto& v : poly->vertices()) w.push_back(p.x + rotation(p.theta) * v);
  }
  return w;
}

struct Brute {
  double gap;
  double spacing;  ///< largest sample spacing of the two boundaries
};

// Minimum over all pairs of boundary samples (separated bodies). It never underestimates the
// gap d, and overestimates it by at most sqrt(d^2 + delta^2) - d <= delta^2 / (2 d), delta the
// larger sample spacing (one closest point is a sample when it is a vertex, otherwise within
// delta/2 of one on each side).
Brute sampled_polygon_gap(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb, int n) {
  const auto sa = world_samples(a, pa, n), sb = world_samples(b, pb, n);
  double best = 1e300;
  for (const auto& p : sa) {
    for (const auto& q : sb) best = std::min(best, (p - q).squaredNorm());
  }
  double spacing = 0.0;
  for (const auto* s : {&sa, &sb}) {
    for (int k = 0; k < n; ++k) spacing = std::max(spacing, ((*s)[(k + 1) % n] - (*s)[k]).norm());
  }
  return {std::sqrt(best), spacing};
}

// The contact seen from the other body.
Contact flip_of(const Contact& c) {
  return {-c.normal, c.gap, c.point_j, c.point_i};
}

void expect_consistent(const Contact& c, double tol) {
  EXPECT_NEAR(c.normal.norm(), 1.0, 1e-14);
  EXPECT_NEAR((c.point_j - c.point_i - c.gap * c.normal).norm(), 0.0, tol);
}

// Place b at about `gap` from a along the direction dir (pulled in from far away with the
// contact under test, then checked against brute force).
Pose place_near(const Shape& a, const Pose& pa, const Shape& b, double theta_b, double dir,
                double gap) {
  const Eigen::Vector2d d(std::cos(dir), std::sin(dir));
  Pose pb{pa.x + 2.0 * (a.bounding_radius() + b.bounding_radius()) * d, theta_b};
  for (int it = 0; it < 3; ++it) pb.x -= (collide(a, pa, b, pb).gap - gap) * d;
  return pb;
}

TEST(ContactGeometry, PolygonPolygonSeparatedMatchesBruteForce) {
  const Polygon sq(rectangle(0.2, 0.2)), rect(rectangle(0.4, 0.04)),
      tri({{0, 0}, {0.25, 0}, {0.1, 0.18}});
  const std::vector<std::pair<const Shape*, const Shape*>> pairs{
      {&sq, &sq}, {&sq, &rect}, {&rect, &tri}, {&tri, &tri}, {&tri, &sq}};
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> ang(0.0, 2 * pi), gap(0.005, 0.05);
  double worst = 0.0, worst_generic = 0.0;
  for (const auto& [a, b] : pairs) {
    for (int k = 0; k < 8; ++k) {
      const Pose pa{{1.0, 1.0}, ang(rng)};
      const Pose pb = place_near(*a, pa, *b, ang(rng), ang(rng), gap(rng));
      const Contact c = collide(*a, pa, *b, pb);
      ASSERT_GT(c.gap, 0.0);
      const Brute brute = sampled_polygon_gap(*a, pa, *b, pb, 2000);
      EXPECT_LE(c.gap, brute.gap + 1e-14);
      EXPECT_GE(c.gap, brute.gap - brute.spacing * brute.spacing / (2 * c.gap) - 1e-14) << k;
      worst = std::max(worst, brute.gap - c.gap);
      expect_consistent(c, 1e-14);
      // The closest points lie on the two boundaries.
      const Eigen::Vector2d qi = rotation(pa.theta).transpose() * (c.point_i - pa.x);
      const Eigen::Vector2d qj = rotation(pb.theta).transpose() * (c.point_j - pb.x);
      EXPECT_NEAR(a->signed_distance(qi), 0.0, 1e-14);
      EXPECT_NEAR(b->signed_distance(qj), 0.0, 1e-14);
      // Symmetric: swapped bodies, same gap, opposite normal.
      const Contact s = collide(*b, pb, *a, pa);
      EXPECT_NEAR(s.gap, c.gap, 1e-15);
      EXPECT_NEAR(s.normal.dot(c.normal), -1.0, 1e-14);
      // The generic routine agrees (golden section to |ds| < 1e-10 in s: gap error
      // < 1e-10 perimeter / (2 pi) times the slope, <= 1e-10 here).
      const double generic = collide_generic(*a, pa, *b, pb).gap;
      EXPECT_NEAR(generic, c.gap, 1e-10);
      worst_generic = std::max(worst_generic, std::abs(generic - c.gap));
    }
  }
  std::printf(
      "[measured] polygon-polygon: brute force - exact gap <= %.2e cm, |generic - exact| "
      "<= %.2e cm\n",
      worst, worst_generic);
}

TEST(ContactGeometry, OverlappingSquaresHaveTheExactPenetrationDepth) {
  // Axis-aligned squares of half sides a, b with centres offset by (dx, dy): they overlap by
  // a + b - |dx| along x and a + b - |dy| along y; the minimum translation distance is the
  // smaller, along its axis. Also rotated together by theta (same depth, rotated normal).
  const double a = 0.1, b = 0.15;
  const Polygon sa(rectangle(2 * a, 2 * a)), sb(rectangle(2 * b, 2 * b));
  for (double theta : {0.0, 0.4, pi / 2}) {
    const Eigen::Matrix2d r = rotation(theta);
    for (const auto& [dx, dy] : {std::pair{0.22, 0.05}, std::pair{-0.2, 0.1}, std::pair{0.03, 0.24},
                                 std::pair{0.1, -0.23}, std::pair{0.2, 0.19}}) {
      const Pose pa{{1.0, 1.0}, theta}, pb{pa.x + r * Eigen::Vector2d(dx, dy), theta};
      const double ox = a + b - std::abs(dx), oy = a + b - std::abs(dy);
      const Eigen::Vector2d n = ox <= oy ? Eigen::Vector2d(std::copysign(1.0, dx), 0.0)
                                         : Eigen::Vector2d(0.0, std::copysign(1.0, dy));
      for (const Contact& c : {collide(sa, pa, sb, pb), flip_of(collide(sb, pb, sa, pa))}) {
        EXPECT_NEAR(c.gap, -std::min(ox, oy), 1e-15) << theta << " " << dx << " " << dy;
        EXPECT_NEAR((c.normal - r * n).norm(), 0.0, 1e-15);
        expect_consistent(c, 1e-15);
        // The contact points: point_i on a's face, point_j on b's, at the middle of the
        // stretch where the two faces overlap (measured along the tangent t). This failed
        // before (the first deepest vertex was taken: a corner of b, possibly outside a).
        const Eigen::Vector2d t(-n.y(), n.x());
        const double ta = a, tb_lo = t.dot(Eigen::Vector2d(dx, dy)) - b,
                     tb_hi = t.dot(Eigen::Vector2d(dx, dy)) + b;
        const double mid = 0.5 * (std::max(-ta, tb_lo) + std::min(ta, tb_hi));
        const Eigen::Vector2d qi = r.transpose() * (c.point_i - pa.x);
        EXPECT_NEAR(qi.dot(n), a, 1e-15);
        EXPECT_NEAR(qi.dot(t), mid, 1e-15);
        EXPECT_LE(sa.signed_distance(qi), 1e-15);
        EXPECT_LE(sb.signed_distance(r.transpose() * (c.point_j - pb.x)), 1e-15);
      }
      // The generic routine: the same depth (its minimum over the boundary of the deeper body
      // is exact on a face of a square), to its golden-section tolerance.
      EXPECT_NEAR(collide_generic(sa, pa, sb, pb).gap, -std::min(ox, oy), 1e-10);
    }
  }
}

TEST(ContactGeometry, TouchingPolygonsKeepTheFaceNormal) {
  // Rotated squares side by side at a gap of 1e-14 cm: the closest pair's difference is mostly
  // round-off, so the normal is the separating edge's. This failed before (the normal came from
  // the difference of the closest points and was off by about 1e-2).
  const Polygon sq(rectangle(0.2, 0.2));
  for (double theta : {0.3, 1.0, 2.5}) {
    const Eigen::Vector2d e = rotation(theta) * Eigen::Vector2d(1.0, 0.0);
    for (double gap : {1e-14, 0.0, -1e-14}) {
      const Pose pa{{1.0, 1.0}, theta}, pb{pa.x + (0.2 + gap) * e, theta};
      const Contact c = collide(sq, pa, sq, pb);
      EXPECT_NEAR(c.gap, gap, 1e-15);
      EXPECT_NEAR((c.normal - e).norm(), 0.0, 1e-12) << theta << " " << gap;
    }
  }
}

TEST(ContactGeometry, NearlyTouchingParallelFacesContactAtTheMiddle) {
  // Squares of sides 0.2 and 0.3, rotated together, b beside a at the gap g along e with its
  // centre 0.1 up along the face: the faces overlap on the tangential stretch [-0.05, 0.1] of
  // a's face, the contact sits at its middle 0.025, the normal is e. From g = 1e-12 to 1e-3 cm:
  // the normal is the edge's own (a vertex against the interior of an edge), not the difference
  // of the closest points, whose round-off (1e-16 / g) made the support set a single vertex.
  const Polygon sa(rectangle(0.2, 0.2)), sb(rectangle(0.3, 0.3));
  for (double theta : {0.3, 2.2}) {
    const Eigen::Vector2d e = rotation(theta) * Eigen::Vector2d(1.0, 0.0);
    const Eigen::Vector2d t(-e.y(), e.x());
    for (double g : {1e-12, 1e-10, 1e-8, 1e-6, 1e-3}) {
      const Pose pa{{1.0, 1.0}, theta}, pb{pa.x + (0.25 + g) * e + 0.1 * t, theta};
      const Contact c = collide(sa, pa, sb, pb);
      EXPECT_NEAR(c.gap, g, 1e-15) << theta << " " << g;
      EXPECT_NEAR((c.normal - e).norm(), 0.0, 1e-14) << theta << " " << g;
      EXPECT_NEAR((c.point_i - pa.x).dot(t), 0.025, 1e-14) << theta << " " << g;
      EXPECT_NEAR((c.point_i - pa.x).dot(e), 0.1, 1e-15);
      expect_consistent(c, 1e-15);
    }
  }
}

TEST(ContactGeometry, DiskPolygonIsSymmetricAndMatchesBruteForce) {
  const Polygon tri({{0, 0}, {0.25, 0}, {0.1, 0.18}});
  const Disk d(0.05);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> ang(0.0, 2 * pi), dist(0.02, 0.3);
  for (int k = 0; k < 40; ++k) {
    const Pose pp{{1.0, 1.0}, ang(rng)};
    const double dir = ang(rng);
    const Pose pd{pp.x + dist(rng) * Eigen::Vector2d(std::cos(dir), std::sin(dir)), 0.0};
    const Contact c = collide(tri, pp, d, pd);
    const Contact s = collide(d, pd, tri, pp);
    EXPECT_NEAR(s.gap, c.gap, 1e-15);
    EXPECT_NEAR(s.normal.dot(c.normal), -1.0, 1e-15);
    EXPECT_NEAR((s.point_i - c.point_j).norm(), 0.0, 1e-15);
    // The gap is the centre's signed distance minus R; the normal from the polygon's closest
    // point to the centre (at a corner: along the centre-corner line, not a face normal).
    const Eigen::Vector2d centre_body = rotation(pp.theta).transpose() * (pd.x - pp.x);
    const double sd = tri.signed_distance(centre_body);
    EXPECT_NEAR(c.gap, sd - 0.05, 1e-15);
    const Eigen::Vector2d to_centre = pd.x - c.point_i;
    EXPECT_NEAR((c.normal - (sd > 0 ? 1.0 : -1.0) * to_centre.normalized()).norm(), 0.0, 1e-12);
    expect_consistent(c, 1e-15);
    if (c.gap > 1e-3) {  // separated: brute force
      const Brute brute = sampled_polygon_gap(tri, pp, d, pd, 2000);
      EXPECT_LE(c.gap, brute.gap + 1e-14);
      EXPECT_GE(c.gap, brute.gap - brute.spacing * brute.spacing / (2 * c.gap) - 1e-14);
    }
  }
}

TEST(ContactGeometry, PolygonWallIsTheSupportDistance) {
  // A square of half side a at height y, rotated by theta: its lowest point is
  // a (|cos theta| + |sin theta|) below the centre; lying flat (theta = k pi/2) it touches at
  // the middle of its face (Polygon::support_point), which puts no torque on the body.
  const double a = 0.1;
  const Polygon sq(rectangle(2 * a, 2 * a));
  for (double theta : {0.0, 0.3, pi / 4, 1.2, pi / 2, pi, 2.0}) {
    const Pose p{{0.5, 0.25}, theta};
    const double depth = a * (std::abs(std::cos(theta)) + std::abs(std::sin(theta)));
    const Contact bottom = collide_wall(sq, p, Wall::bottom, 2.0, 8.0);
    EXPECT_NEAR(bottom.gap, 0.25 - depth, 1e-15) << theta;
    EXPECT_NEAR(bottom.point_i.y(), 0.25 - depth, 1e-15);
    EXPECT_EQ(bottom.normal, Eigen::Vector2d(0.0, -1.0));
    EXPECT_NEAR(collide_wall(sq, p, Wall::left, 2.0, 8.0).gap, 0.5 - depth, 1e-15);
    EXPECT_NEAR(collide_wall(sq, p, Wall::right, 2.0, 8.0).gap, 1.5 - depth, 1e-15);
    EXPECT_NEAR(collide_wall(sq, p, Wall::top, 2.0, 8.0).gap, 7.75 - depth, 1e-14);
    const bool flat = std::abs(std::sin(2 * theta)) < 1e-12;
    if (flat) {
      EXPECT_NEAR(bottom.point_i.x(), 0.5, 1e-15) << theta;  // failed before: a corner
    } else {
      EXPECT_NEAR((bottom.point_i - p.x).norm(), a * std::sqrt(2.0), 1e-15) << theta;  // corner
    }
  }
}

TEST(ContactGeometry, EllipsePolygonGenericMatchesBruteForce) {
  const Ellipse e(0.2, 0.08);
  const Polygon hex(
      {{0.1, 0}, {0.05, 0.0866}, {-0.05, 0.0866}, {-0.1, 0}, {-0.05, -0.0866}, {0.05, -0.0866}});
  const Polygon rect(rectangle(0.3, 0.06));
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> ang(0.0, 2 * pi), gap(0.005, 0.05);
  double worst = 0.0;
  for (const Polygon* p : {&hex, &rect}) {
    for (int k = 0; k < 10; ++k) {
      const Pose pe{{1.0, 1.0}, ang(rng)};
      const Pose pp = place_near(e, pe, *p, ang(rng), ang(rng), gap(rng));
      const Contact c = collide(e, pe, *p, pp);
      ASSERT_GT(c.gap, 0.0);
      const Brute brute = sampled_polygon_gap(e, pe, *p, pp, 3000);
      EXPECT_LE(c.gap, brute.gap + 1e-12);
      EXPECT_GE(c.gap, brute.gap - brute.spacing * brute.spacing / (2 * c.gap) - 1e-12) << k;
      worst = std::max(worst, brute.gap - c.gap);
      expect_consistent(c, 1e-9);
      const Contact s = collide(*p, pp, e, pe);  // polygon-ellipse
      EXPECT_NEAR(s.gap, c.gap, 1e-9);
      EXPECT_NEAR(s.normal.dot(c.normal), -1.0, 1e-6);
    }
  }
  std::printf("[measured] ellipse-polygon: brute force - generic gap <= %.2e cm\n", worst);
}

TEST(ContactGeometry, EllipseTipIntoASquareFace) {
  // Ellipse a = 0.2, b = 0.1 at the origin, square of half side 0.1 centred at (0.28, 0): the
  // tip (0.2, 0) is 0.02 past the face x = 0.18, and moving the square by 0.02 along x separates
  // them (the ellipse lies in x <= 0.2), so the penetration depth is 0.02 along (1, 0); the
  // tip's curvature radius b^2/a = 0.05 > 0.02 keeps the tip the deepest point both ways.
  const Ellipse e(0.2, 0.1);
  const Polygon sq(rectangle(0.2, 0.2));
  for (double theta : {0.0, 0.7}) {
    const Eigen::Matrix2d r = rotation(theta);
    const Pose pe{{1.0, 1.0}, theta}, ps{pe.x + r * Eigen::Vector2d(0.28, 0.0), theta};
    const Contact c = collide(e, pe, sq, ps);
    EXPECT_NEAR(c.gap, -0.02, 1e-12) << theta;
    // The minimiser of a smooth minimum is only located to about sqrt(eps) (the gap is flat
    // there): measured normal error 2.6e-8, tolerance 1e-6.
    EXPECT_NEAR((c.normal - r * Eigen::Vector2d(1.0, 0.0)).norm(), 0.0, 1e-6);
    const Contact s = collide(sq, ps, e, pe);
    EXPECT_NEAR(s.gap, -0.02, 1e-12);
    EXPECT_NEAR(s.normal.dot(c.normal), -1.0, 1e-12);
  }
}

TEST(ContactGeometry, GenericRoutineAgreesWithTheSpecialisedRows) {
  // The generic routine stops its golden section at |ds| < 1e-10. At a smooth minimum (disk,
  // ellipse) the gap error is quadratic in ds: round-off only (measured 6e-17 disk-disk, 1e-16
  // ellipse-disk); at a polygon corner (a kink) it is linear: slope x 1e-10 x perimeter /
  // (2 pi) <= 1e-11 here (measured 1.1e-12, polygon-disk). Tolerances 1e-12 smooth, 1e-10 kink.
  const Disk d1(0.1), d2(0.07);
  const Ellipse e(0.2, 0.08);
  const Polygon tri({{0, 0}, {0.25, 0}, {0.1, 0.18}});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ang(0.0, 2 * pi), dist(0.15, 0.5);
  double worst_dd = 0.0, worst_ed = 0.0, worst_pd = 0.0;
  for (int k = 0; k < 20; ++k) {
    const Pose pa{{1.0, 1.0}, ang(rng)};
    const double dir = ang(rng);
    const Pose pb{pa.x + dist(rng) * Eigen::Vector2d(std::cos(dir), std::sin(dir)), ang(rng)};
    const Contact dd = collide(d1, pa, d2, pb), gdd = collide_generic(d1, pa, d2, pb);
    EXPECT_NEAR(gdd.gap, dd.gap, 1e-12);
    EXPECT_NEAR(gdd.normal.dot(dd.normal), 1.0, 1e-12);
    worst_dd = std::max(worst_dd, std::abs(gdd.gap - dd.gap));
    const Contact ed = collide(e, pa, d2, pb), ged = collide_generic(e, pa, d2, pb);
    EXPECT_NEAR(ged.gap, ed.gap, 1e-12);
    EXPECT_NEAR(ged.normal.dot(ed.normal), 1.0, 1e-12);
    worst_ed = std::max(worst_ed, std::abs(ged.gap - ed.gap));
    const Contact pd = collide(tri, pa, d2, pb), gpd = collide_generic(tri, pa, d2, pb);
    EXPECT_NEAR(gpd.gap, pd.gap, 1e-10);
    worst_pd = std::max(worst_pd, std::abs(gpd.gap - pd.gap));
  }
  std::printf(
      "[measured] generic - specialised gap: disk-disk %.1e, ellipse-disk %.1e, "
      "polygon-disk %.1e cm\n",
      worst_dd, worst_ed, worst_pd);
}

}  // namespace
}  // namespace dlm::particles
