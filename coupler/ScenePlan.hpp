#pragma once
/// \file ScenePlan.hpp
/// What a scene builds and how its rigidity step couples, from the options alone (nothing is
/// built): the lines `dlmfd check` prints and run.json records, and the per-body traction
/// shares of the auto coupling (Scene.hpp explains the couplings).

#include <string>
#include <vector>

#include "coupler/SceneOptions.hpp"

namespace dlm::coupler {

/// Archimedes number |rho_s - rho_f| rho_f |g| d^3 / eta^2 of body `body` of a scene with fluid
/// and particles (d = 2 sqrt(area / pi)): the buoyant weight over the viscous force scale.
double archimedes_number(const SceneOptions& options, int body);
/// Ar_c of the auto coupling (measured crossover, docs/validation.md).
inline constexpr double kArchimedesForTraction = 200.0;
/// Auto shares below this are 0 (Ar > 31.6 Ar_c = 6.3e3): no traction is spread
/// for bodies that settle inertially, whose step is then the seed's exactly.
inline constexpr double kNegligibleTractionShare = 1e-3;
/// Each body's traction share s (above) for the scene's rigidity.coupling; empty without a
/// fluid or bodies. Throws std::invalid_argument for an unknown coupling name.
std::vector<double> traction_shares(const SceneOptions& options);
/// The auto coupling holds the free bodies (the held coupling, Scene.hpp) where every free body
/// settles creeping (0 < Ar < Ar_c; a neutral body, Ar = 0, does not tell whether the flow is
/// creeping) and there are at most this many: the held coupling stores 3 responses per free
/// body and solves them again whenever a body has moved two cells.
inline constexpr int kMaxAutoHeldBodies = 8;
/// The held coupling needs a few fluid nodes inside each free body (its 3 rigid modes must move
/// them independently): an equivalent radius of at least this many cells. auto holds no scene
/// with a smaller body; the reader refuses one under "held".
inline constexpr double kMinHeldRadiusCells = 2.0;
/// True if the scene's free bodies are held in Eq. 28 (rigidity.coupling "held", or "auto" with
/// every free body settling creeping, at most kMaxAutoHeldBodies of them, and fluid.beta = 0).
bool holds_free_bodies(const SceneOptions& options);
/// One line on the coupling for `dlmfd check` and run.json: the shares and why.
std::string describe_coupling(const SceneOptions& options);

/// What a scene with these options builds, one line per module (e.g. "rigidity: direct"), then
/// the fields it stores and "not built: ..." lines for what it leaves out.
std::vector<std::string> plan_scene(const SceneOptions& options);

}  // namespace dlm::coupler
