#include "io/ModelCatalog.hpp"

#include "core/Modulation.hpp"
#include "coupler/RigiditySolver.hpp"
#include "fluid/AdvectionScheme.hpp"
#include "fluid/Rheology.hpp"
#include "fluid/WallConditions.hpp"

namespace dlm::io {

namespace {
std::vector<Choice> to_choices(const std::vector<std::pair<std::string, std::string>>& infos) {
  std::vector<Choice> out;
  for (const auto& [name, description] : infos) out.push_back({name, description});
  return out;
}
}  // namespace

std::vector<Choice> advection_choices() {
  return registry_choices(fluid::advection_registry());
}
std::vector<Choice> wall_profile_choices() {
  return to_choices(fluid::WallConditions::profile_registry());
}
std::vector<Choice> wall_modulation_choices() {
  return to_choices(core::modulation_registry());
}
std::vector<Choice> rigidity_choices() {
  return registry_choices(coupler::rigidity_solver_registry());
}
std::vector<Choice> rigidity_coupling_choices() {
  std::vector<Choice> out;
  for (const auto& c : coupler::rigidity_couplings()) out.push_back({c.name, c.description});
  return out;
}
std::vector<Choice> rigidity_excess_inertia_choices() {
  std::vector<Choice> out;
  for (const auto& c : coupler::rigidity_excess_inertia_forms())
    out.push_back({c.name, c.description});
  return out;
}
std::vector<Choice> field_choices() {
  std::vector<Choice> out = {{"velocity", "fluid velocity at the velocity-mesh nodes"},
                             {"pressure", "pressure at the pressure-mesh (2h) nodes"}};
  for (const auto& e : fluid::rheology_registry().entries()) {  // the rheologies' own fields
    if (e.info.field.empty()) continue;
    bool listed = false;
    for (const auto& c : out) listed = listed || c.name == e.info.field;
    if (!listed) out.push_back({e.info.field, e.info.field_doc + " (rheology " + e.name + ")"});
  }
  out.push_back({"particle_meshes", "each body's particle mesh in the world frame"});
  return out;
}

}  // namespace dlm::io
