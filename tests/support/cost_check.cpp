#include "cost_check.hpp"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

namespace lpvimo::test {

double expect_jacobians_match(const ceres::CostFunction& cost, const std::vector<double*>& params,
                              const std::vector<const ceres::Manifold*>& manifolds,
                              double tolerance) {
  ceres::NumericDiffOptions options;
  options.ridders_relative_initial_step_size = 1e-3;
  const ceres::GradientChecker checker(&cost, &manifolds, options);
  ceres::GradientChecker::ProbeResults results;
  std::vector<const double*> p(params.begin(), params.end());
  const bool ok = checker.Probe(p.data(), tolerance, &results);
  EXPECT_TRUE(ok) << results.error_log;
  return results.maximum_relative_error;
}

}  // namespace lpvimo::test
