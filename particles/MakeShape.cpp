#include "particles/MakeShape.hpp"

#include "particles/Disk.hpp"
#include "particles/Ellipse.hpp"
#include "particles/Polygon.hpp"

namespace dlm::particles {

const ShapeRegistry& shape_registry() {
  static const ShapeRegistry registry(
      "shape", "particles.list.*.shape",
      {disk_shape_entry(), ellipse_shape_entry(), polygon_shape_entry()});
  return registry;
}

std::unique_ptr<Shape> make_shape(const ParticleSpec& spec) {
  return shape_registry().make(spec.shape);
}

}  // namespace dlm::particles
