#include "lpvimo/backend/factor.hpp"

#include <ceres/manifold.h>

namespace lpvimo {

int ParameterBlock::tangent_size() const {
  return manifold ? manifold->TangentSize() : ambient_size;
}

}  // namespace lpvimo
