#pragma once
/// \file UzawaCgRigiditySolver.hpp
/// "uzawa-cg": the seed's solver of the rigidity sub-step (Section 3, "solved by a Uzawa
/// conjugate gradient algorithm similar to that used by Glowinski et al. (1999)").
///
/// Preconditioned CG on the Schur complement S = B A^{-1} B^T of
///   A u + B^T lambda = b,  B u = 0,   B = K Pi,  A = D + Pi^T E Pi   (RigidityProblem.hpp):
///   lambda_0 = 0, u_0 = A^{-1} b, g_0 = B u_0, z_0 = P g_0, w_0 = z_0;
///   q = A^{-1} B^T w_k, a = (g_k.z_k)/(w_k.B q), lambda += a w, u -= a q, g -= a B q, ...
/// A is factored once (sparse Cholesky, local nodes). S = K H K with H = Pi A^{-1} Pi^T, so
/// the preconditioner is P = K^+ diag(H)^{-1} K^+, with K^+ applied as (K + s W)^{-1} followed
/// by removal of the rigid modes (ker K). Stops when ||g|| <= tol ||g_0||.

#include "coupler/RigiditySolver.hpp"

namespace dlm::coupler {

class UzawaCgRigiditySolver final : public RigiditySolver {
 public:
  explicit UzawaCgRigiditySolver(const RigidityOptions& options) : RigiditySolver(options) {}
  const char* name() const final { return "uzawa-cg"; }

 protected:
  void solve_cluster(const RigidityProblem& problem, RigidityResult& result) const final;
};

/// Registry entry "uzawa-cg".
RigiditySolverRegistry::Entry uzawa_cg_rigidity_solver_entry();

}  // namespace dlm::coupler
