#include "io/ModelCatalog.hpp"

#include "coupler/RigiditySolver.hpp"
#include "fluid/AdvectionScheme.hpp"
#include "fluid/Rheology.hpp"
#include "fluid/VelocityBlockSolver.hpp"
#include "fluid/WallConditions.hpp"
#include "particles/CollisionModel.hpp"
#include "particles/ParticleIntegrator.hpp"

namespace dlm::io {

namespace {
template <class Info>
std::vector<Choice> to_choices(const std::vector<Info>& infos) {
  std::vector<Choice> out;
  for (const auto& i : infos) out.push_back({i.name, i.description});
  return out;
}
std::vector<Choice> to_choices(const std::vector<std::pair<std::string, std::string>>& infos) {
  std::vector<Choice> out;
  for (const auto& [name, description] : infos) out.push_back({name, description});
  return out;
}
}  // namespace

std::vector<Choice> rheology_choices() {
  return to_choices(fluid::rheology_registry());
}
std::vector<Choice> advection_choices() {
  return to_choices(fluid::advection_registry());
}
std::vector<Choice> velocity_solver_choices() {
  return to_choices(fluid::VelocityBlockSolver::method_registry());
}
std::vector<Choice> wall_profile_choices() {
  return to_choices(fluid::WallConditions::profile_registry());
}
std::vector<Choice> shape_choices() {
  return {{"disk", "circular disk of `radius`"},
          {"ellipse", "ellipse of `semi_major` x `semi_minor`"}};
}
std::vector<Choice> collision_choices() {
  return to_choices(particles::collision_models());
}
std::vector<Choice> integrator_choices() {
  return to_choices(particles::particle_integrators());
}
std::vector<Choice> rigidity_choices() {
  return to_choices(coupler::rigidity_solvers());
}
std::vector<Choice> rigidity_coupling_choices() {
  return to_choices(coupler::rigidity_couplings());
}
std::vector<Choice> field_choices() {
  return {{"velocity", "fluid velocity at the velocity-mesh nodes"},
          {"pressure", "pressure at the pressure-mesh (2h) nodes"},
          {"conformation",
           "polymer conformation tensor (Cxx, Cxy, Cyy) at the velocity nodes "
           "(a rheology with a stress field, e.g. oldroyd-b)"},
          {"particle_meshes", "each body's particle mesh in the world frame"}};
}

}  // namespace dlm::io
