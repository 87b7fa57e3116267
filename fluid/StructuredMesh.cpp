#include "fluid/StructuredMesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dlm::fluid {

namespace {

int cells_along(double length, double h, const char* what) {
  if (!(h > 0.0) || !(length > 0.0)) {
    throw std::invalid_argument(std::string("StructuredMesh: ") + what +
                                " and h must be positive (h = " + std::to_string(h) + ")");
  }
  const double n = length / h;
  const double n_round = std::round(n);
  if (n_round < 1.0 || std::abs(n - n_round) > 1e-9 * n) {
    throw std::invalid_argument(
        std::string("StructuredMesh: ") + what + " = " + std::to_string(length) +
        " is not a multiple of h = " + std::to_string(h) + "; choose h = " + what + "/n");
  }
  return static_cast<int>(n_round);
}

}  // namespace

StructuredMesh::StructuredMesh(double lx, double ly, double h)
    : lx_(lx), ly_(ly), h_(h), nx_(cells_along(lx, h, "lx")), ny_(cells_along(ly, h, "ly")) {}

std::array<std::array<double, 2>, 3> StructuredMesh::hat_gradients(
    const std::array<int, 3>& tri) const {
  const auto p0 = node_coordinates(tri[0]);
  const auto p1 = node_coordinates(tri[1]);
  const auto p2 = node_coordinates(tri[2]);
  const double two_a = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p2[0] - p0[0]) * (p1[1] - p0[1]);
  return {{{(p1[1] - p2[1]) / two_a, (p2[0] - p1[0]) / two_a},
           {(p2[1] - p0[1]) / two_a, (p0[0] - p2[0]) / two_a},
           {(p0[1] - p1[1]) / two_a, (p1[0] - p0[0]) / two_a}}};
}

std::array<int, 3> StructuredMesh::triangle(int t) const {
  const int cell = t / 2;
  const int i = cell % nx_;
  const int j = cell / nx_;
  if (t % 2 == 0) return {node_id(i, j), node_id(i + 1, j), node_id(i + 1, j + 1)};
  return {node_id(i, j), node_id(i + 1, j + 1), node_id(i, j + 1)};
}

std::vector<int> StructuredMesh::triangle_connectivity() const {
  std::vector<int> c(3 * static_cast<std::size_t>(n_triangles()));
  for (int t = 0; t < n_triangles(); ++t) {
    const auto tri = triangle(t);
    std::copy(tri.begin(), tri.end(), c.begin() + 3 * static_cast<std::ptrdiff_t>(t));
  }
  return c;
}

std::uint8_t StructuredMesh::boundary_flags(int id) const {
  const int i = node_i(id);
  const int j = node_j(id);
  std::uint8_t f = 0;
  if (j == 0) f |= bottom_flag;
  if (i == nx_) f |= right_flag;
  if (j == ny_) f |= top_flag;
  if (i == 0) f |= left_flag;
  return f;
}

bool StructuredMesh::contains(double x, double y) const {
  const double eps = 1e-10 * h_;
  return x >= -eps && x <= lx_ + eps && y >= -eps && y <= ly_ + eps;
}

PointLocation StructuredMesh::locate(double x, double y) const {
  if (!contains(x, y)) {
    throw std::out_of_range("StructuredMesh::locate: point (" + std::to_string(x) + ", " +
                            std::to_string(y) + ") outside [0," + std::to_string(lx_) + "]x[0," +
                            std::to_string(ly_) + "]");
  }
  return locate_inside(x, y);
}

PointLocation StructuredMesh::locate_clamped(double x, double y) const {
  return locate_inside(x, y);
}

PointLocation StructuredMesh::locate_inside(double x, double y) const {
  // Local cell coordinates; clamping also maps NaN to a valid cell (the caller checks finiteness).
  const double xs = std::clamp(x / h_, 0.0, static_cast<double>(nx_));
  const double ys = std::clamp(y / h_, 0.0, static_cast<double>(ny_));
  const int i = std::min(static_cast<int>(xs), nx_ - 1);
  const int j = std::min(static_cast<int>(ys), ny_ - 1);
  const double a = xs - i;
  const double b = ys - j;
  PointLocation loc;
  const int cell = j * nx_ + i;
  if (a >= b) {  // lower-right triangle (i,j), (i+1,j), (i+1,j+1)
    loc.triangle = 2 * cell;
    loc.nodes = {node_id(i, j), node_id(i + 1, j), node_id(i + 1, j + 1)};
    loc.weights = {1.0 - a, a - b, b};
  } else {  // upper-left triangle (i,j), (i+1,j+1), (i,j+1)
    loc.triangle = 2 * cell + 1;
    loc.nodes = {node_id(i, j), node_id(i + 1, j + 1), node_id(i, j + 1)};
    loc.weights = {1.0 - b, a, b - a};
  }
  return loc;
}

}  // namespace dlm::fluid
