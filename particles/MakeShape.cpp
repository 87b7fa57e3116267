#include "particles/MakeShape.hpp"

#include <stdexcept>

#include "particles/Disk.hpp"
#include "particles/Ellipse.hpp"

namespace dlm::particles {

std::unique_ptr<Shape> make_shape(const ParticleSpec& b) {
  if (b.shape == "disk") return std::make_unique<Disk>(b.radius);
  if (b.shape == "ellipse") return std::make_unique<Ellipse>(b.semi_major, b.semi_minor);
  throw std::invalid_argument("shape = \"" + b.shape +
                              "\": valid shapes are \"disk\", \"ellipse\"");
}

}  // namespace dlm::particles
