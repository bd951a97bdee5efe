// Registration with a Gaussian prior (the IMU prediction): the MAP solve keeps the prior along
// degenerate directions, and the reported measurement is the LiDAR-only one.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "lpvimo/core/so3.hpp"
#include "lpvimo/lidar/scan_registration.hpp"
#include "sim_pipeline.hpp"

namespace lpvimo {
namespace {

RegistrationPrior prior_at(const SE3& T, double sigma_m, double sigma_rad) {
  RegistrationPrior p;
  p.T_m_l = T;
  p.information.diagonal() << Eigen::Vector3d::Constant(1.0 / (sigma_m * sigma_m)),
      Eigen::Vector3d::Constant(1.0 / (sigma_rad * sigma_rad));
  return p;
}

TEST(RegistrationPrior, CorridorKeepsThePriorAlongItsAxisAndTheScanAcross) {
  const test::SimScene scene = test::corridor_scene();  // degenerate along x
  const LocalMap map = test::map_from_poses(scene, test::vlp16(), {SE3::identity()}, 0.01);
  const SE3 T_scan(rotation_from_rpy(0, 0, 0.05), Eigen::Vector3d(0.5, 0.2, 0.0));
  const SE3 guess(T_scan.rotation(), T_scan.translation() + Eigen::Vector3d(0.3, 0.05, 0.0));
  const ScanFeatures f = test::static_scan_features(scene, test::vlp16(), T_scan, 0.01, 3);
  const RegistrationPrior prior = prior_at(guess, 0.5, 0.1);
  RegistrationConfig config;  // flag the axis (see degeneracy_test.cpp)
  config.degeneracy.min_normalized_eigenvalue = 0.01;
  const RegistrationResult r = register_scan(f, map, guess, config, &prior);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.degenerate());  // still reported for health
  // Across the corridor the scan wins over the loose prior; along it the prior stays.
  EXPECT_LT(std::abs(r.T_m_l.translation().y() - T_scan.translation().y()), 0.02);
  EXPECT_LT(std::abs(r.T_m_l.translation().x() - guess.translation().x()), 0.02);
  // The information is reduced along the axis only.
  EXPECT_LT(r.information(0, 0), 0.5 * r.information_unreduced(0, 0));
  EXPECT_NEAR(r.information(1, 1), r.information_unreduced(1, 1),
              1e-3 * r.information_unreduced(1, 1));
  EXPECT_LT(std::abs(r.measurement_T_m_l.translation().y() - T_scan.translation().y()), 0.02);
}

TEST(RegistrationPrior, StrongPriorPullsTheEstimateButNotTheMeasurement) {
  const test::SimScene scene = test::room_scene();
  const SE3 T_map(rotation_from_rpy(0, 0, 0.2), Eigen::Vector3d::Zero());
  const LocalMap map = test::map_from_poses(scene, test::vlp16(), {T_map}, 0.0);
  const SE3 T_scan(rotation_from_rpy(0.02, -0.01, 0.35), Eigen::Vector3d(1.2, -0.6, 0.05));
  const ScanFeatures f = test::static_scan_features(scene, test::vlp16(), T_scan, 0.0, 7);
  const SE3 prior_mean(T_scan.rotation(), T_scan.translation() + Eigen::Vector3d(0.03, 0, 0));

  const RegistrationResult free = register_scan(f, map, prior_mean, RegistrationConfig());
  ASSERT_TRUE(free.ok()) << free.message;
  // A prior about as informative as the scan along x: the MAP estimate lies between the two.
  const double sigma_m = 1.0 / std::sqrt(free.information_unreduced(0, 0));
  const RegistrationPrior prior = prior_at(prior_mean, sigma_m, 1e-3);
  const RegistrationResult r = register_scan(f, map, prior_mean, RegistrationConfig(), &prior);
  ASSERT_TRUE(r.ok()) << r.message;
  const double x_map = r.T_m_l.translation().x() - T_scan.translation().x();
  EXPECT_GT(x_map, 0.005) << "the prior should pull the MAP estimate";
  EXPECT_LT(x_map, 0.025);
  // The measurement undoes the prior's pull: it is the LiDAR-only solution again.
  EXPECT_LT((r.measurement_T_m_l.translation() - free.T_m_l.translation()).norm(), 0.003);
  EXPECT_LT((r.measurement_T_m_l.translation() - T_scan.translation()).norm(), 0.005);
}

}  // namespace
}  // namespace lpvimo
