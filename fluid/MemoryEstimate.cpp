#include "fluid/MemoryEstimate.hpp"

#include <algorithm>
#include <cmath>

#include "fluid/Rheology.hpp"
#include "fluid/StructuredMesh.hpp"
#include "fluid/VelocityBlockSolver.hpp"

namespace dlm::fluid {

std::size_t estimate_memory_bytes(const FluidOptions& options) {
  const StructuredMesh mesh(options.lx, options.ly, options.h);
  const StructuredMesh pressure(options.lx, options.ly, 2.0 * options.h);  // checks 2h fits
  const double n_v = mesh.n_nodes();
  const double n_interior = std::max(1.0, (mesh.nx() - 1.0) * (mesh.ny() - 1.0));
  // Cholesky factor of the velocity block with AMD ordering: non-zeros per row measured by
  // bench_fluid on the 2 x 8 cm channel, 34.4 / 44.8 / 50.6 at h = 1/48, 1/96, 1/144, i.e.
  // about 5.1 log2(n_I) - 43.5 (nested-dissection-like growth), floored at 10.
  const double per_row = std::max(10.0, 5.1 * std::log2(n_interior) - 43.5);
  const int n_factors = (options.beta > 0.0 && options.beta != options.alpha) ? 2 : 1;
  // bdf2 (FluidSolver.hpp): u^{n-1}, 2 doubles per node.
  const double history_bytes = options.time_scheme == "bdf2" ? 16.0 * n_v : 0.0;
  // velocity_solver "auto"/"multigrid" (VelocityBlockSolver): no factor when the mesh coarsens
  // at least once (even cell counts, more than 1024 interior nodes) and, for "auto", the block
  // is large enough; the multigrid keeps 2 components x (3 padded vectors per level, 4/3 for
  // all levels, + 5 CG vectors) = 18 doubles per node instead.
  const bool coarsens = mesh.nx() % 2 == 0 && mesh.ny() % 2 == 0 && mesh.nx() >= 4 &&
                        mesh.ny() >= 4 && n_interior > 1024.0;
  const auto& solver = velocity_solver_registry().at(options.velocity_solver.name);
  const bool multigrid = coarsens && solver.info.wants_multigrid(
                                         core::Parameters::with_defaults(
                                             solver.parameters, options.velocity_solver.parameters),
                                         n_interior, 1.0);  // rho / dt > 0
  // "petsc" (PetscVelocityBlock.hpp), per process: the AIJ block (7 non-zeros per row, value +
  // column) about twice over for GAMG's levels, and 8 vectors (CG's, the gathered solution).
  const bool petsc = options.velocity_solver.name == "petsc";
  const double factor_bytes = petsc       ? n_factors * (2.0 * 7.0 * 12.0 + 64.0) * n_interior
                              : multigrid ? n_factors * 18.0 * 8.0 * n_v
                                          : n_factors * 12.0 * per_row * n_interior;
  // Everything else (matrices, assembly triplets at their transient peak, fields, the pressure
  // factor): measured ~870 bytes per velocity node (ru_maxrss of bench_fluid: 49, 207, 488 MB
  // at h = 1/48, 1/96, 1/144). 20 % margin on top, plus 4 MB of fixed overhead.
  // The rheology's fields (RheologyInfo::bytes_per_node: none for newtonian).
  const double rheology_bytes =
      n_v * static_cast<double>(rheology_registry().at(options.rheology.name).info.bytes_per_node);
  const double bytes = 1.2 * (4.0e6 + 900.0 * n_v + factor_bytes + rheology_bytes + history_bytes);
  (void)pressure;
  return static_cast<std::size_t>(bytes);
}

}  // namespace dlm::fluid
