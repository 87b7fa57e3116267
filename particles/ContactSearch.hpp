#pragma once
/// \file ContactSearch.hpp
/// The contacts of a configuration within a margin, for the callers that need the whole contact
/// graph at once (the non-smooth contact solve, the diagnostics of its step). Broad phase: a
/// cell list of cell side 2 R_max + margin and the bounding radii; narrow phase: ContactGeometry.
/// Visiting order of CollisionForces: per body i, its walls (left, right, bottom, top), then
/// its partners j > i ascending.

#include "particles/CellList.hpp"
#include "particles/ContactGeometry.hpp"
#include "particles/ParticleSystem.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

namespace dlm::particles {

/// Calls fn(i, j, contact) for every contact of the bodies at (x, theta) with gap <= margin
/// (cm); j < 0 is wall -1 - j.
template <class F>
void for_each_contact(const ParticleSystem& system, const Eigen::Matrix2Xd& x,
                      const Eigen::VectorXd& theta, double margin, F&& fn) {
  const int n = system.n_bodies();
  const Eigen::VectorXd& radius = system.bounding_radii();
  const double lx = system.lx(), ly = system.ly();
  CellList cells;
  cells.build(x, lx, ly, 2.0 * system.max_bounding_radius() + margin);
  std::vector<int> partners;
  for (int i = 0; i < n; ++i) {
    const Pose pi{x.col(i), theta[i]};
    const double wall_distance[n_walls] = {x(0, i), lx - x(0, i), x(1, i), ly - x(1, i)};
    for (int w = 0; w < n_walls; ++w) {
      if (wall_distance[w] > radius[i] + margin) continue;
      const Contact c = collide_wall(system.shape(i), pi, static_cast<Wall>(w), lx, ly);
      if (c.gap <= margin) fn(i, -1 - w, c);
    }
    partners.clear();
    cells.candidates_above(i, partners);
    std::sort(partners.begin(), partners.end());
    for (int j : partners) {
      const double cut = radius[i] + radius[j] + margin;
      if ((x.col(j) - x.col(i)).squaredNorm() > cut * cut) continue;
      const Contact c = collide(system.shape(i), pi, system.shape(j), Pose{x.col(j), theta[j]});
      if (c.gap <= margin) fn(i, j, c);
    }
  }
}

}  // namespace dlm::particles
