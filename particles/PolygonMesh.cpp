#include "particles/PolygonMesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace dlm::particles {

namespace {

using Vertices = std::vector<Eigen::Vector2d>;

constexpr int n_smoothing_sweeps = 4;
constexpr double lattice_depth = 0.5;  // interior nodes deeper than lattice_depth * h

// Twice the signed area of (a, b, c): > 0 when counter-clockwise.
double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// In-circle determinant: > 0 when d lies inside the circumcircle of the counter-clockwise
// triangle (a, b, c) (Guibas & Stolfi 1985), coordinates relative to d.
double incircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                const Eigen::Vector2d& d) {
  const Eigen::Vector2d p = a - d, q = b - d, r = c - d;
  return p.squaredNorm() * (q.x() * r.y() - q.y() * r.x()) -
         q.squaredNorm() * (p.x() * r.y() - p.y() * r.x()) +
         r.squaredNorm() * (p.x() * q.y() - p.y() * q.x());
}

// A triangulation of the nodes with triangle adjacency, kept valid (all triangles
// counter-clockwise) by inserting a node by splitting the triangle holding it and flipping only
// strictly convex quadrilaterals.
class Delaunay {
 public:
  // Fan of node `centre` (strictly inside) to the boundary ring [ring_begin, n_nodes), made
  // Delaunay by Lawson flips. \param h the node spacing (tolerances).
  Delaunay(const Eigen::Matrix2Xd& x, int centre, int ring_begin, double h);

  // Insert a node lying strictly inside the polygon, then restore the Delaunay property.
  void insert(int node);
  // Lawson's flip algorithm over every edge until no edge fails the in-circle test.
  void flip_until_delaunay();
  Eigen::Matrix3Xi triangles() const;

 private:
  Eigen::Vector2d at(int node) const { return x_.col(node); }
  int locate(const Eigen::Vector2d& q) const;
  bool contains(int t, const Eigen::Vector2d& q) const;
  bool should_flip(int t, int k) const;
  void flip(int t, int k);
  void legalize(int t, int k);
  void split(int t, int node);
  void replace_neighbour(int u, int old_t, int new_t);

  const Eigen::Matrix2Xd& x_;
  std::vector<std::array<int, 3>> v_;   // corners, counter-clockwise
  std::vector<std::array<int, 3>> nb_;  // nb_[t][k]: across the edge opposite corner k; -1 = none
  double eps_orient_;
  double eps_circle_;
  mutable int last_ = 0;
};

Delaunay::Delaunay(const Eigen::Matrix2Xd& x, int centre, int ring_begin, double h)
    : x_(x), eps_orient_(1e-12 * h * h), eps_circle_(1e-10 * h * h * h * h) {
  const int m = static_cast<int>(x.cols()) - ring_begin;
  for (int i = 0; i < m; ++i) {
    v_.push_back({centre, ring_begin + i, ring_begin + (i + 1) % m});
    nb_.push_back({-1, (i + 1) % m, (i + m - 1) % m});
  }
  flip_until_delaunay();
}

bool Delaunay::contains(int t, const Eigen::Vector2d& q) const {
  for (int k = 0; k < 3; ++k) {
    if (orient(at(v_[t][(k + 1) % 3]), at(v_[t][(k + 2) % 3]), q) < -eps_orient_) return false;
  }
  return true;
}

// Visibility walk from the last triangle found (it ends in a Delaunay triangulation), with a
// scan of all triangles as a safeguard.
int Delaunay::locate(const Eigen::Vector2d& q) const {
  int t = last_;
  for (std::size_t step = 0; step < 4 * v_.size() + 16; ++step) {
    int next = t;
    for (int k = 0; k < 3 && next == t; ++k) {
      if (orient(at(v_[t][(k + 1) % 3]), at(v_[t][(k + 2) % 3]), q) < -eps_orient_)
        next = nb_[t][k];
    }
    if (next == t) return last_ = t;
    if (next < 0) break;
    t = next;
  }
  for (int u = 0; u < static_cast<int>(v_.size()); ++u) {
    if (contains(u, q)) return last_ = u;
  }
  throw std::logic_error("make_polygon_mesh: a node lies outside the polygon");
}

// The edge opposite corner k of t fails the in-circle test (or t is degenerate: a node inserted
// on an edge), and the flipped pair would be counter-clockwise.
bool Delaunay::should_flip(int t, int k) const {
  const int u = nb_[t][k];
  if (u < 0) return false;
  const int j = static_cast<int>(std::find(nb_[u].begin(), nb_[u].end(), t) - nb_[u].begin());
  const Eigen::Vector2d p = at(v_[t][k]), a = at(v_[t][(k + 1) % 3]), b = at(v_[t][(k + 2) % 3]);
  const Eigen::Vector2d q = at(v_[u][j]);
  if (!(orient(p, a, q) > eps_orient_ && orient(p, q, b) > eps_orient_)) return false;
  return orient(p, a, b) <= eps_orient_ || incircle(p, a, b, q) > eps_circle_;
}

// Flip the edge (a, b) opposite corner p = v_[t][k] with the neighbour u = (q, b, a):
// t becomes (p, a, q) and u becomes (p, q, b).
void Delaunay::flip(int t, int k) {
  const int u = nb_[t][k];
  const int j = static_cast<int>(std::find(nb_[u].begin(), nb_[u].end(), t) - nb_[u].begin());
  const int p = v_[t][k], a = v_[t][(k + 1) % 3], b = v_[t][(k + 2) % 3], q = v_[u][j];
  const int t_pa = nb_[t][(k + 2) % 3], t_bp = nb_[t][(k + 1) % 3];
  const int u_aq = nb_[u][(j + 1) % 3], u_qb = nb_[u][(j + 2) % 3];
  v_[t] = {p, a, q};
  nb_[t] = {u_aq, u, t_pa};
  v_[u] = {p, q, b};
  nb_[u] = {u_qb, t_bp, t};
  replace_neighbour(u_aq, u, t);
  replace_neighbour(t_bp, t, u);
}

void Delaunay::legalize(int t, int k) {
  std::vector<std::pair<int, int>> stack{{t, k}};
  while (!stack.empty()) {
    const auto [s, c] = stack.back();
    stack.pop_back();
    if (!should_flip(s, c)) continue;
    const int u = nb_[s][c];
    flip(s, c);  // both now have the corner p at index 0, facing the two new outer edges
    stack.emplace_back(s, 0);
    stack.emplace_back(u, 0);
  }
}

// Split t = (a, b, c) at the node into (n, b, c), (n, c, a), (n, a, b).
void Delaunay::split(int t, int node) {
  const auto [a, b, c] = v_[t];
  const auto [n0, n1, n2] = nb_[t];
  const int t1 = static_cast<int>(v_.size()), t2 = t1 + 1;
  v_[t] = {node, b, c};
  nb_[t] = {n0, t1, t2};
  v_.push_back({node, c, a});
  nb_.push_back({n1, t2, t});
  v_.push_back({node, a, b});
  nb_.push_back({n2, t, t1});
  replace_neighbour(n1, t, t1);
  replace_neighbour(n2, t, t2);
}

void Delaunay::insert(int node) {
  const int t = locate(at(node));
  const int t1 = static_cast<int>(v_.size()), t2 = t1 + 1;
  split(t, node);
  for (int s : {t, t1, t2}) legalize(s, 0);
}

void Delaunay::flip_until_delaunay() {
  // Each flip lowers a finite potential, so the loop ends; the bound only guards round-off.
  for (int pass = 0; pass < 1000; ++pass) {
    bool flipped = false;
    for (int t = 0; t < static_cast<int>(v_.size()); ++t) {
      for (int k = 0; k < 3; ++k) {
        if (!should_flip(t, k)) continue;
        flip(t, k);
        flipped = true;
      }
    }
    if (!flipped) return;
  }
}

void Delaunay::replace_neighbour(int u, int old_t, int new_t) {
  if (u < 0) return;
  for (int& n : nb_[u]) {
    if (n == old_t) n = new_t;
  }
}

Eigen::Matrix3Xi Delaunay::triangles() const {
  Eigen::Matrix3Xi tri(3, static_cast<Eigen::Index>(v_.size()));
  for (std::size_t t = 0; t < v_.size(); ++t) tri.col(t) << v_[t][0], v_[t][1], v_[t][2];
  return tri;
}

// Every edge split into max(1, round(length / h)) equal segments, counter-clockwise from
// vertex 0 (vertices included).
Vertices boundary_nodes(const Vertices& v, double h) {
  Vertices nodes;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Eigen::Vector2d e = v[(k + 1) % v.size()] - v[k];
    const long m = std::max(1L, std::lround(e.norm() / h));
    for (long j = 0; j < m; ++j) nodes.push_back(v[k] + (static_cast<double>(j) / m) * e);
  }
  return nodes;
}

// Depth of p inside the convex polygon: min_k n_k.(v_k - p) (distance to the nearest edge line).
double depth(const Vertices& v, const Eigen::Vector2d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Eigen::Vector2d e = v[(k + 1) % v.size()] - v[k];
    d = std::min(d, Eigen::Vector2d(e.y(), -e.x()).normalized().dot(v[k] - p));
  }
  return d;
}

// The triangular lattice of spacing h (rows along the longest edge, every other row shifted by
// h/2, row spacing h sqrt(3)/2) through the origin, points deeper than lattice_depth * h,
// without the origin itself (node 0).
Vertices lattice_nodes(const Vertices& v, double h) {
  Eigen::Vector2d u = v[1] - v[0];
  double r = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Eigen::Vector2d e = v[(k + 1) % v.size()] - v[k];
    if (e.norm() > u.norm()) u = e;
    r = std::max(r, v[k].norm());
  }
  u.normalize();
  const Eigen::Vector2d w(-u.y(), u.x());
  const double dy = 0.5 * std::sqrt(3.0) * h;
  const int nx = static_cast<int>(std::ceil(r / h)) + 1, ny = static_cast<int>(std::ceil(r / dy));
  Vertices nodes;
  for (int j = -ny; j <= ny; ++j) {
    for (int i = -nx; i <= nx; ++i) {
      const Eigen::Vector2d p = (i + 0.5 * std::abs(j % 2)) * h * u + j * dy * w;
      if ((i != 0 || j != 0) && depth(v, p) > lattice_depth * h) nodes.push_back(p);
    }
  }
  return nodes;
}

Eigen::Matrix3Xi triangulate(const Eigen::Matrix2Xd& x, int ring_begin, double h) {
  Delaunay d(x, 0, ring_begin, h);
  for (int i = 1; i < ring_begin; ++i) d.insert(i);
  d.flip_until_delaunay();
  return d.triangles();
}

// One Jacobi sweep: every interior node (index < ring_begin) moves to the mean of its
// neighbours. Around an interior node each neighbour lies in exactly two of its triangles, so
// the mean over the triangles' other corners is the mean over the neighbours.
void smooth(Eigen::Matrix2Xd& x, const Eigen::Matrix3Xi& tri, int ring_begin) {
  Eigen::Matrix2Xd sum = Eigen::Matrix2Xd::Zero(2, ring_begin);
  Eigen::VectorXi count = Eigen::VectorXi::Zero(ring_begin);
  for (Eigen::Index t = 0; t < tri.cols(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int i = tri(k, t);
      if (i >= ring_begin) continue;
      sum.col(i) += x.col(tri((k + 1) % 3, t)) + x.col(tri((k + 2) % 3, t));
      count[i] += 2;
    }
  }
  for (int i = 0; i < ring_begin; ++i) x.col(i) = sum.col(i) / count[i];
}

}  // namespace

ParticleMesh make_polygon_mesh(const std::vector<Eigen::Vector2d>& vertices, double h) {
  if (!(h > 0.0)) throw std::invalid_argument("make_polygon_mesh: h must be > 0");
  const Vertices inner = lattice_nodes(vertices, h);
  const Vertices boundary = boundary_nodes(vertices, h);
  const int ring_begin = 1 + static_cast<int>(inner.size());
  ParticleMesh mesh;
  mesh.nodes.resize(2, ring_begin + static_cast<Eigen::Index>(boundary.size()));
  mesh.nodes.col(0).setZero();  // the centroid
  for (int i = 1; i < ring_begin; ++i) mesh.nodes.col(i) = inner[i - 1];
  for (std::size_t i = 0; i < boundary.size(); ++i) mesh.nodes.col(ring_begin + i) = boundary[i];
  mesh.triangles = triangulate(mesh.nodes, ring_begin, h);
  for (int sweep = 0; sweep < n_smoothing_sweeps; ++sweep) {
    smooth(mesh.nodes, mesh.triangles, ring_begin);
    mesh.triangles = triangulate(mesh.nodes, ring_begin, h);
  }
  return mesh;
}

}  // namespace dlm::particles
