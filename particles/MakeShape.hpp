#pragma once
/// \file MakeShape.hpp
/// The shape registry: every body shape by name with its own parameters (disk: radius;
/// ellipse: semi-axes; polygon: vertices), and the shape a body spec names, in its body frame.
/// Adding a shape = one new file deriving from Shape and defining its registry entry + one line
/// in MakeShape.cpp (ContactGeometry handles it through its generic routine).

#include <memory>

#include "core/Registry.hpp"
#include "particles/ParticleOptions.hpp"
#include "particles/Shape.hpp"

namespace dlm::particles {

using ShapeRegistry = core::Registry<Shape>;

/// Every shape, in registry order.
const ShapeRegistry& shape_registry();

/// The shape spec.shape names, built from its parameters. Throws std::invalid_argument for an
/// unknown name (listing the valid ones) or a bad size.
std::unique_ptr<Shape> make_shape(const ParticleSpec& spec);

}  // namespace dlm::particles
