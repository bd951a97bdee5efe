// A residual block of the smoother as data: cost, optional robust loss, and the parameter blocks
// it reads. Keeping factors as records (instead of only inside a ceres::Problem) lets the
// sliding window rebuild its problem deterministically and marginalize by Schur complement.
#pragma once

#include <memory>
#include <vector>

namespace ceres {
class CostFunction;
class LossFunction;
class Manifold;
}  // namespace ceres

namespace lpvimo {

/// One residual block. The cost and loss are shared so copies of a record stay cheap.
struct Factor {
  std::shared_ptr<ceres::CostFunction> cost;
  std::shared_ptr<ceres::LossFunction> loss;  ///< null = plain squared loss
  std::vector<double*> blocks;                ///< parameter blocks in the cost's order
};

/// A parameter block: where it lives, its ambient size and its manifold (null = Euclidean).
struct ParameterBlock {
  double* data = nullptr;
  int ambient_size = 0;
  const ceres::Manifold* manifold = nullptr;
  int tangent_size() const;
};

}  // namespace lpvimo
