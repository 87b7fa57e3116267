#include "particles/ContactGeometry.hpp"

#include "particles/Disk.hpp"
#include "particles/Polygon.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace dlm::particles {

Eigen::Matrix2d rotation(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

namespace {

using CollideFn = Contact (*)(const Shape&, const Pose&, const Shape&, const Pose&);

Contact flip(Contact c) {
  Contact f;
  f.normal = -c.normal;
  f.gap = c.gap;
  f.point_i = c.point_j;
  f.point_j = c.point_i;
  return f;
}

Contact disk_disk(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj) {
  const double ri = static_cast<const Disk&>(si).radius();
  const double rj = static_cast<const Disk&>(sj).radius();
  const Eigen::Vector2d d = pj.x - pi.x;
  const double dist = d.norm();
  Contact c;
  c.normal = dist > 0.0 ? Eigen::Vector2d(d / dist) : Eigen::Vector2d(1.0, 0.0);
  c.gap = dist - ri - rj;
  c.point_i = pi.x + ri * c.normal;
  c.point_j = pj.x - rj * c.normal;
  return c;
}

// The unit normal at the boundary point q of a shape, pointing out of it, seen from the point p
// at signed distance sd: along p - q (reversed when p is inside), which is the true contact
// direction at a corner too; the shape's outward normal at q when p lies on the boundary.
Eigen::Vector2d normal_towards(const Shape& s, const Eigen::Vector2d& q, const Eigen::Vector2d& p,
                               double sd) {
  const Eigen::Vector2d d = p - q;
  const double len = d.norm();
  if (!(len > 1e-12 * s.bounding_radius())) return s.outward_normal(q);
  return (sd < 0.0 ? -d : d) / len;
}

// Body i is a general convex shape, j a disk: distance from the disk centre to i's boundary.
Contact shape_disk(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj) {
  const double rj = static_cast<const Disk&>(sj).radius();
  const Eigen::Matrix2d rot = rotation(pi.theta);
  const Eigen::Vector2d c_body = rot.transpose() * (pj.x - pi.x);
  const Eigen::Vector2d q_body = si.closest_boundary_point(c_body);
  const double sd = si.signed_distance(c_body);
  Contact c;
  c.normal = rot * normal_towards(si, q_body, c_body, sd);  // from i to j, inside or outside
  c.gap = sd - rj;
  c.point_i = pi.x + rot * q_body;
  c.point_j = pj.x - rj * c.normal;
  return c;
}

Contact disk_shape(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj) {
  return flip(shape_disk(sj, pj, si, pi));
}

// Minimise the signed distance to j of the boundary point x_i(s) of i (both general convex).
struct BoundaryMin {
  double gap;
  double s;
};

BoundaryMin min_boundary_distance(const Shape& si, const Pose& pi, const Shape& sj,
                                  const Pose& pj) {
  const Eigen::Matrix2d ri = rotation(pi.theta), rj = rotation(pj.theta);
  // Map of i's body frame into j's body frame.
  const Eigen::Matrix2d r_ij = rj.transpose() * ri;
  const Eigen::Vector2d t_ij = rj.transpose() * (pi.x - pj.x);
  auto f = [&](double s) { return sj.signed_distance(r_ij * si.boundary_point(s) + t_ij); };
  constexpr int n_samples = 48;
  const double ds = 2.0 * std::numbers::pi / n_samples;
  double best = f(0.0), s_best = 0.0;
  for (int k = 1; k < n_samples; ++k) {
    const double v = f(k * ds);
    if (v < best) {
      best = v;
      s_best = k * ds;
    }
  }
  // Golden-section search on [s_best - ds, s_best + ds].
  const double inv_phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = s_best - ds, hi = s_best + ds;
  double x1 = hi - inv_phi * (hi - lo), x2 = lo + inv_phi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  while (hi - lo > 1e-10) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - inv_phi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + inv_phi * (hi - lo);
      f2 = f(x2);
    }
  }
  const double s_mid = 0.5 * (lo + hi);
  const double v_mid = f(s_mid);
  if (v_mid < best) return {v_mid, s_mid};
  return {best, s_best};
}

// The contact for the minimiser s of i's boundary against j.
Contact contact_from_boundary(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj,
                              const BoundaryMin& m) {
  const Eigen::Matrix2d ri = rotation(pi.theta), rj = rotation(pj.theta);
  const Eigen::Vector2d p_world = pi.x + ri * si.boundary_point(m.s);
  const Eigen::Vector2d p_in_j = rj.transpose() * (p_world - pj.x);
  const Eigen::Vector2d q_in_j = sj.closest_boundary_point(p_in_j);
  Contact c;
  c.normal = -(rj * normal_towards(sj, q_in_j, p_in_j, m.gap));  // from i to j
  c.gap = m.gap;
  c.point_i = p_world;
  c.point_j = pj.x + rj * q_in_j;
  return c;
}

Contact convex_convex(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj) {
  const BoundaryMin m_ij = min_boundary_distance(si, pi, sj, pj);
  if (m_ij.gap >= 0.0) return contact_from_boundary(si, pi, sj, pj, m_ij);
  const BoundaryMin m_ji = min_boundary_distance(sj, pj, si, pi);
  if (m_ji.gap < m_ij.gap) return flip(contact_from_boundary(sj, pj, si, pi, m_ji));
  return contact_from_boundary(si, pi, sj, pj, m_ij);
}

using Vertices = std::vector<Eigen::Vector2d>;

Vertices world_vertices(const Shape& s, const Pose& p) {
  const Eigen::Matrix2d rot = rotation(p.theta);
  Vertices w;
  for (const auto& v : static_cast<const Polygon&>(s).vertices()) w.push_back(p.x + rot * v);
  return w;
}

Eigen::Vector2d outward_edge_normal(const Vertices& v, std::size_t k) {
  const Eigen::Vector2d e = v[(k + 1) % v.size()] - v[k];
  return Eigen::Vector2d(e.y(), -e.x()).normalized();
}

// Separating-axis test over the edge normals of a: the largest separation
// max_k min_{w in b} n_k.(w - a_k) (> 0: b lies beyond the line of edge k) and its normal n_k.
struct Axis {
  double separation = -std::numeric_limits<double>::infinity();
  Eigen::Vector2d normal{1.0, 0.0};
};

Axis best_axis(const Vertices& a, const Vertices& b) {
  Axis best;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Eigen::Vector2d n = outward_edge_normal(a, k);
    double sep = std::numeric_limits<double>::infinity();
    for (const auto& w : b) sep = std::min(sep, n.dot(w - a[k]));
    if (sep > best.separation) best = {sep, n};
  }
  return best;
}

// Closest pair between the vertices of a and the edges of b; keeps it in c (point_i on a when
// a_is_i) if nearer than c.gap. When the nearest point is inside the edge (not an end), the
// normal is the edge's own (from i to j), exact, and edge_normal is set; otherwise it is left
// to the caller (vertex-vertex: along the pair).
void closest_vertex_edge(const Vertices& a, const Vertices& b, bool a_is_i, Contact& c,
                         bool& edge_normal) {
  for (const auto& v : a) {
    for (std::size_t k = 0; k < b.size(); ++k) {
      const Eigen::Vector2d& b0 = b[k];
      const Eigen::Vector2d e = b[(k + 1) % b.size()] - b0;
      const double t = (v - b0).dot(e) / e.squaredNorm();
      const Eigen::Vector2d q = t <= 0.0 ? b0 : (t >= 1.0 ? Eigen::Vector2d(b0 + e) : b0 + t * e);
      const double d = (v - q).norm();
      if (d >= c.gap) continue;
      c.gap = d;
      c.point_i = a_is_i ? v : q;
      c.point_j = a_is_i ? q : v;
      edge_normal = t > 0.0 && t < 1.0;
      if (edge_normal) c.normal = a_is_i ? -outward_edge_normal(b, k) : outward_edge_normal(b, k);
    }
  }
}

// The contact points of polygons a (body i) and b (body j) for the normal n (from i to j) and
// gap of c: a's support set along n and b's along -n (a vertex, or an edge when it is normal to
// n within round-off), projected on the tangent t = (-n_y, n_x). The contact lies at the middle
// of the overlap of the two projections: the middle of the touching stretch when two edges are
// parallel (a box resting on a box, where the first vertex found would put the contact at a
// corner, possibly outside the other body, and give the normal force a spurious torque), the
// vertex otherwise. If the projections do not overlap (an overlap resolved across a corner),
// the end of b's set nearest to a's. point_i lies on a's support line, point_j = point_i + gap n
// on b's: the two support lines are gap apart (h_a(n) + gap = min_b n.x for the exact normal).
void place_contact_points(const Vertices& a, const Vertices& b, double scale, Contact& c) {
  const Eigen::Vector2d n = c.normal, t(-n.y(), n.x());
  const double tol = 1e-9 * scale;
  struct Interval {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
  };
  auto support_set = [&](const Vertices& v, const Eigen::Vector2d& d, double& h) {
    h = -std::numeric_limits<double>::infinity();
    for (const auto& x : v) h = std::max(h, d.dot(x));
    Interval s;
    for (const auto& x : v) {
      if (d.dot(x) < h - tol) continue;
      s.lo = std::min(s.lo, t.dot(x));
      s.hi = std::max(s.hi, t.dot(x));
    }
    return s;
  };
  double h_a = 0.0, h_b = 0.0;
  const Interval ia = support_set(a, n, h_a), ib = support_set(b, -n, h_b);
  const double lo = std::max(ia.lo, ib.lo), hi = std::min(ia.hi, ib.hi);
  const double s = lo <= hi ? 0.5 * (lo + hi) : (ib.hi < ia.lo ? ib.hi : ib.lo);
  c.point_i = h_a * n + s * t;
  c.point_j = c.point_i + c.gap * n;
}

// Exact polygon-polygon contact. Separated (some edge normal separates, the separating-axis
// theorem): the distance is the smallest vertex-edge distance of either polygon to the other
// (it is the smallest distance between an edge of i and an edge of j, and the distance between
// two disjoint segments is attained at an end point of one). The normal: the edge's own when
// the closest point is inside an edge (exact; the difference of the closest points carries a
// round-off of 1e-16 / gap), along the closest pair for two vertices, or along the separating
// edge normal when the gap is below 1e-9 of the size (the pair's difference is then mostly
// round-off). Overlapping: the penetration depth is the smallest
// overlap along the edge normals of both polygons (the minimum translation distance is the
// distance from the origin to the boundary of the Minkowski difference, whose edge normals are
// those of i and those of j reversed), gap = -depth. The contact points: place_contact_points.
Contact polygon_polygon(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj) {
  const Vertices a = world_vertices(si, pi), b = world_vertices(sj, pj);
  const double scale = si.bounding_radius() + sj.bounding_radius();
  const Axis axis_i = best_axis(a, b), axis_j = best_axis(b, a);
  const bool along_i = axis_i.separation >= axis_j.separation;
  Contact c;
  c.normal = along_i ? axis_i.normal : Eigen::Vector2d(-axis_j.normal);
  c.gap = along_i ? axis_i.separation : axis_j.separation;
  if (c.gap > 0.0) {
    const Eigen::Vector2d axis_normal = c.normal;
    bool edge_normal = false;
    c.gap = std::numeric_limits<double>::infinity();
    closest_vertex_edge(a, b, true, c, edge_normal);
    closest_vertex_edge(b, a, false, c, edge_normal);
    if (!edge_normal) {
      c.normal =
          c.gap > 1e-9 * scale ? Eigen::Vector2d((c.point_j - c.point_i) / c.gap) : axis_normal;
    }
  }
  place_contact_points(a, b, scale, c);
  return c;
}

// Dispatch table [kind_i][kind_j]: the generic closest-point routine for every pair, then the
// specialised rows (disk-anything: the distance from the disk centre; polygon-polygon: exact).
constexpr std::array<std::array<CollideFn, n_shape_kinds>, n_shape_kinds> make_table() {
  std::array<std::array<CollideFn, n_shape_kinds>, n_shape_kinds> t{};
  for (auto& row : t) row.fill(&convex_convex);
  constexpr int disk = static_cast<int>(ShapeKind::disk);
  constexpr int polygon = static_cast<int>(ShapeKind::polygon);
  for (int k = 0; k < n_shape_kinds; ++k) {
    t[k][disk] = &shape_disk;
    t[disk][k] = &disk_shape;
  }
  t[disk][disk] = &disk_disk;
  t[polygon][polygon] = &polygon_polygon;
  return t;
}

constexpr auto table = make_table();

}  // namespace

Contact collide(const Shape& shape_i, const Pose& pose_i, const Shape& shape_j,
                const Pose& pose_j) {
  return table[static_cast<int>(shape_i.kind())][static_cast<int>(shape_j.kind())](shape_i, pose_i,
                                                                                   shape_j, pose_j);
}

Contact collide_generic(const Shape& shape_i, const Pose& pose_i, const Shape& shape_j,
                        const Pose& pose_j) {
  return convex_convex(shape_i, pose_i, shape_j, pose_j);
}

Contact collide_wall(const Shape& shape_i, const Pose& pose_i, Wall wall, double lx, double ly) {
  // Wall plane w.x = c_w with w the outward normal of the box.
  static constexpr double wx[n_walls] = {-1.0, 1.0, 0.0, 0.0};
  static constexpr double wy[n_walls] = {0.0, 0.0, -1.0, 1.0};
  const int k = static_cast<int>(wall);
  const Eigen::Vector2d w(wx[k], wy[k]);
  const double c_w = wall == Wall::right ? lx : (wall == Wall::top ? ly : 0.0);
  const Eigen::Matrix2d rot = rotation(pose_i.theta);
  const Eigen::Vector2d p = pose_i.x + rot * shape_i.support_point(rot.transpose() * w);
  Contact c;
  c.normal = w;
  c.gap = c_w - w.dot(p);
  c.point_i = p;
  c.point_j = p + c.gap * w;
  return c;
}

}  // namespace dlm::particles
