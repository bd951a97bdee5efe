// Checks a Ceres cost function's analytic Jacobians against central differences in the tangent
// space of each block's manifold (ceres::GradientChecker), failing the test with the worst
// relative error when they disagree.
#pragma once

#include <vector>

namespace ceres {
class CostFunction;
class Manifold;
}  // namespace ceres

namespace lpvimo::test {

/// `manifolds[i]` may be null (Euclidean). Returns the max relative error found.
double expect_jacobians_match(const ceres::CostFunction& cost, const std::vector<double*>& params,
                              const std::vector<const ceres::Manifold*>& manifolds,
                              double tolerance = 1e-6);

}  // namespace lpvimo::test
