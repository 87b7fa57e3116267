#pragma once
/// \file ModelCatalog.hpp
/// Private to io/: the admissible names of the swappable choices that are not read with
/// JsonReader::model, with one-line descriptions. Each list comes from the module that owns
/// them, so adding one there adds it here.

#include <vector>

#include "io/JsonReader.hpp"

namespace dlm::io {

std::vector<Choice> advection_choices();
std::vector<Choice> wall_profile_choices();
/// The time modulations of a wall (fluid/WallConditions.hpp).
std::vector<Choice> wall_modulation_choices();
std::vector<Choice> rigidity_choices();
std::vector<Choice> rigidity_coupling_choices();
std::vector<Choice> rigidity_excess_inertia_choices();
std::vector<Choice> field_choices();

}  // namespace dlm::io
