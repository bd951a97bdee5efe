#include "lpvimo/core/pose_manifold.hpp"

#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include <random>

#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

TEST(PoseManifold, InvariantsHold) {
  using namespace ceres;  // the Ceres macro names its helpers unqualified
  const PoseManifold manifold;
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Quaterniond q = quat_exp(Eigen::Vector3d(n(rng), n(rng), n(rng)));
    Eigen::Matrix<double, 7, 1> x;
    x << n(rng), n(rng), n(rng), q.x(), q.y(), q.z(), q.w();
    Eigen::Matrix<double, 7, 1> y;
    const Eigen::Quaterniond qy = q * quat_exp(0.3 * Eigen::Vector3d(n(rng), n(rng), n(rng)));
    y << x.head<3>() + Eigen::Vector3d(n(rng), n(rng), n(rng)), qy.x(), qy.y(), qy.z(), qy.w();
    Eigen::Matrix<double, 6, 1> delta;
    for (int i = 0; i < 6; ++i) delta(i) = 0.5 * n(rng);
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-9);
  }
}

TEST(PoseManifold, PlusPerturbsRotationOnTheRightAndPositionInTheParent) {
  const PoseManifold manifold;
  const Eigen::Quaterniond q = quat_exp(Eigen::Vector3d(0.1, 0.7, -0.3));
  const double x[7] = {1.0, 2.0, 3.0, q.x(), q.y(), q.z(), q.w()};
  const double delta[6] = {0.1, -0.2, 0.3, 0.0, 0.0, 0.5};
  double out[7];
  ASSERT_TRUE(manifold.Plus(x, delta, out));
  EXPECT_NEAR(out[0], 1.1, 1e-15);
  EXPECT_NEAR(out[1], 1.8, 1e-15);
  EXPECT_NEAR(out[2], 3.3, 1e-15);
  const Eigen::Quaterniond expected =
      q * Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond got(out[6], out[3], out[4], out[5]);
  EXPECT_NEAR(got.angularDistance(expected), 0.0, 1e-12);
}

}  // namespace
}  // namespace lpvimo
