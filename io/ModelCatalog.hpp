#pragma once
/// \file ModelCatalog.hpp
/// Private to io/: the admissible names of every swappable model, with one-line descriptions,
/// as the scene reader offers them. Each list comes from the registry of the module that owns
/// the models, so adding a model there adds it here.

#include <vector>

#include "io/JsonReader.hpp"

namespace dlm::io {

std::vector<Choice> rheology_choices();
std::vector<Choice> advection_choices();
std::vector<Choice> wall_profile_choices();
std::vector<Choice> velocity_solver_choices();
std::vector<Choice> shape_choices();
std::vector<Choice> collision_choices();
std::vector<Choice> integrator_choices();
std::vector<Choice> rigidity_choices();
std::vector<Choice> rigidity_coupling_choices();
std::vector<Choice> field_choices();

}  // namespace dlm::io
