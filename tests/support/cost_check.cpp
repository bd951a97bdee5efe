#include "cost_check.hpp"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace lpvimo::test {

double expect_jacobians_match(const ceres::CostFunction& cost, const std::vector<double*>& params,
                              const std::vector<const ceres::Manifold*>& manifolds,
                              double tolerance, double initial_step) {
  ceres::NumericDiffOptions options;
  options.ridders_relative_initial_step_size = initial_step;
  const ceres::GradientChecker checker(&cost, &manifolds, options);
  ceres::GradientChecker::ProbeResults results;
  std::vector<const double*> p(params.begin(), params.end());
  checker.Probe(p.data(), tolerance, &results);
  // GradientChecker's relative error flags entries that are zero by structure (e.g. the
  // diagonal of a skew matrix) when differencing leaves round-off there; entries below 1e-6 of
  // the block's largest are compared against that floor instead.
  double worst = 0.0;
  for (std::size_t b = 0; b < results.local_jacobians.size(); ++b) {
    const auto& user = results.local_jacobians[b];
    const auto& numeric = results.local_numeric_jacobians[b];
    const double floor = 1e-6 * std::max(numeric.cwiseAbs().maxCoeff(), 1e-300);
    for (Eigen::Index i = 0; i < user.size(); ++i) {
      const double a = user.data()[i], n = numeric.data()[i];
      worst = std::max(worst, std::abs(a - n) / std::max({std::abs(a), std::abs(n), floor}));
    }
  }
  EXPECT_LE(worst, tolerance) << results.error_log;
  return worst;
}

}  // namespace lpvimo::test
