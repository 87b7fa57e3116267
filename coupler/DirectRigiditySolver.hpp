#pragma once
/// \file DirectRigiditySolver.hpp
/// "direct": exact solve of the rigidity sub-step by the reduction stated in RigiditySolver.hpp.

#include "coupler/RigiditySolver.hpp"

namespace dlm::coupler {

class DirectRigiditySolver final : public RigiditySolver {
 public:
  explicit DirectRigiditySolver(const RigidityOptions& options) : RigiditySolver(options) {}
  const char* name() const final { return "direct"; }

 protected:
  void solve_cluster(const RigidityProblem& problem, RigidityResult& result) const final;
};

/// Registry entry "direct".
RigiditySolverRegistry::Entry direct_rigidity_solver_entry();

}  // namespace dlm::coupler
