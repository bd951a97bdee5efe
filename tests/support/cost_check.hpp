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
/// `initial_step` is Ridders' first step relative to each coordinate (and its absolute floor);
/// Ceres starts 32× above it, so a parameter whose model ends near 0 (an inverse depth of a
/// far landmark) needs a smaller one.
double expect_jacobians_match(const ceres::CostFunction& cost, const std::vector<double*>& params,
                              const std::vector<const ceres::Manifold*>& manifolds,
                              double tolerance = 1e-6, double initial_step = 1e-3);

}  // namespace lpvimo::test
