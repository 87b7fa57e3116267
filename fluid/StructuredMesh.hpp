#pragma once
/// \file StructuredMesh.hpp
/// The structured triangular mesh of the rectangle [0,lx]x[0,ly] (DESIGN.md section 2): square
/// cells of side h, each cut into two triangles along the same (south-west to north-east)
/// diagonal. The velocity lives on the mesh of side h, the pressure on the mesh of side 2h; each
/// 2h triangle is exactly four h triangles (P1-iso-P2/P1 element, Bercovier & Pironneau 1979).
///
/// Numbering (contract, the coupler and io rely on it):
///  - node (i, j), 0 <= i <= nx, 0 <= j <= ny, sits at (i h, j h) and has id j (nx+1) + i;
///  - cell (i, j), 0 <= i < nx, 0 <= j < ny, holds triangles 2 (j nx + i) + k with
///      k = 0 (lower right): nodes (i,j), (i+1,j), (i+1,j+1),
///      k = 1 (upper left):  nodes (i,j), (i+1,j+1), (i,j+1),
///    both counter-clockwise.
/// Periodic sides are a later feature: they will identify node ids of opposite sides in
/// `node_id` and the boundary flags; everything else indexes through these functions.

#include <array>
#include <cstdint>
#include <vector>

#include "fluid/PointLocation.hpp"

namespace dlm::fluid {

class StructuredMesh {
 public:
  /// Side flags of a boundary node (a corner carries two).
  enum SideFlag : std::uint8_t { bottom_flag = 1, right_flag = 2, top_flag = 4, left_flag = 8 };

  /// Mesh of [0,lx]x[0,ly] with cells of side h (cm). Throws std::invalid_argument unless h > 0
  /// and lx/h, ly/h are integers (to 1e-9 relative).
  StructuredMesh(double lx, double ly, double h);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double h() const { return h_; }
  double lx() const { return lx_; }
  double ly() const { return ly_; }
  int n_nodes() const { return (nx_ + 1) * (ny_ + 1); }
  int n_triangles() const { return 2 * nx_ * ny_; }

  int node_id(int i, int j) const { return j * (nx_ + 1) + i; }
  int node_i(int id) const { return id % (nx_ + 1); }
  int node_j(int id) const { return id / (nx_ + 1); }
  /// Coordinates of node `id`, cm.
  std::array<double, 2> node_coordinates(int id) const {
    return {node_i(id) * h_, node_j(id) * h_};
  }
  /// The three node ids of triangle `t`, counter-clockwise.
  std::array<int, 3> triangle(int t) const;
  /// Gradients of the three P1 hat functions of triangle `tri` (constant on it), 1/cm.
  std::array<std::array<double, 2>, 3> hat_gradients(const std::array<int, 3>& tri) const;
  /// All triangles as a flat array of 3 n_triangles node ids (for HDF5/XDMF output).
  std::vector<int> triangle_connectivity() const;
  /// SideFlag bits of node `id` (0 for an interior node).
  std::uint8_t boundary_flags(int id) const;
  bool on_boundary(int id) const { return boundary_flags(id) != 0; }

  /// O(1) point location. Contract: (x, y) must lie in the closed rectangle, up to 1e-10 h
  /// (points that far outside are clamped onto it); farther outside throws std::out_of_range.
  /// A point on an edge shared by two cells goes to the cell with the larger index (except on
  /// the right/top boundary); on a cell's diagonal it goes to the lower-right triangle. The P1
  /// weights are the same from either side of a shared edge, so interpolation is continuous.
  PointLocation locate(double x, double y) const;
  /// As locate, but first projects (x, y) onto the closed rectangle (for characteristic feet).
  PointLocation locate_clamped(double x, double y) const;
  bool contains(double x, double y) const;

 private:
  PointLocation locate_inside(double x, double y) const;

  double lx_;
  double ly_;
  double h_;
  int nx_;
  int ny_;
};

}  // namespace dlm::fluid
