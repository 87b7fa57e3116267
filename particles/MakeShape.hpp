#pragma once
/// \file MakeShape.hpp
/// The shape a body spec names ("disk": radius; "ellipse": semi-axes), in its body frame.
/// Throws std::invalid_argument for an unknown name (listing the valid ones) or a bad size.

#include <memory>

#include "particles/ParticleOptions.hpp"
#include "particles/Shape.hpp"

namespace dlm::particles {

std::unique_ptr<Shape> make_shape(const ParticleSpec& spec);

}  // namespace dlm::particles
