#include "lpvimo/lidar/scan_registration.hpp"

#include <gtest/gtest.h>

#include <limits>

#include <iostream>

#include <Eigen/Eigenvalues>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "lpvimo/lidar/deskew.hpp"
#include "sim_pipeline.hpp"

namespace lpvimo {
namespace {

using test::BeamPattern;

double angle_deg(const SE3& a, const SE3& b) {
  return quat_log((a.inverse() * b).quaternion()).norm() * 180.0 / M_PI;
}

SE3 perturbed(const SE3& T, double dx, double dy, double dz, double droll, double dpitch,
              double dyaw) {
  return SE3(T.rotation() * rotation_from_rpy(droll, dpitch, dyaw),
             T.translation() + Eigen::Vector3d(dx, dy, dz));
}

const SE3 kMapPose(rotation_from_rpy(0, 0, 0.2), Eigen::Vector3d(0, 0, 0));
const SE3 kScanPose(rotation_from_rpy(0.02, -0.01, 0.35), Eigen::Vector3d(1.2, -0.6, 0.05));

TEST(ScanRegistration, RecoversThePoseInARoom) {
  const test::SimScene scene = test::room_scene();
  const LocalMap map = test::map_from_poses(scene, test::vlp16(), {kMapPose}, 0.01);
  const ScanFeatures f = test::static_scan_features(scene, test::vlp16(), kScanPose, 0.01, 7);
  const RegistrationResult r = register_scan(
      f, map, perturbed(kScanPose, 0.3, -0.2, 0.1, 0.03, -0.02, 0.08), RegistrationConfig());
  ASSERT_TRUE(r.ok()) << r.message;
  std::cout << "normalized eigenvalues: " << r.degeneracy.normalized_eigenvalues.transpose()
            << "\ninformation ratio: " << r.degeneracy.information_ratio.transpose() << "\n";
  EXPECT_TRUE(r.converged);
  EXPECT_LT((r.T_m_l.translation() - kScanPose.translation()).norm(), 0.02);
  EXPECT_LT(angle_deg(r.T_m_l, kScanPose), 0.2);
  EXPECT_EQ(r.degeneracy.num_degenerate, 0) << r.degeneracy.normalized_eigenvalues.transpose();
  EXPECT_LT(r.fitness_rms_m, 0.03);
  EXPECT_GT(r.plane_correspondences, 500u);
  EXPECT_GT(r.edge_correspondences, 10u);
  // Information: symmetric, positive definite, unchanged when nothing is degenerate.
  EXPECT_LT((r.information - r.information.transpose()).norm(), 1e-9 * r.information.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(r.information).eigenvalues().minCoeff(), 0.0);
  EXPECT_LT((r.information - r.information_unreduced).norm(), 1e-9 * r.information.norm());
}

TEST(ScanRegistration, DeskewedMovingScanAgainstATwoKeyframeMap) {
  const test::SimScene scene = test::room_scene();
  const SE3 kf2 = perturbed(kMapPose, 2.0, 1.0, 0, 0, 0, 0.3);
  const LocalMap map = test::map_from_poses(scene, test::vlp16(), {kMapPose, kf2});
  EXPECT_EQ(map.num_keyframes(), 2u);
  const Eigen::Vector3d omega(0.0, 0.0, 1.0), v(3.0, 0.5, 0.0);
  test::SimScan sim =
      test::simulate_scan(scene, test::vlp16(), test::constant_twist(kScanPose, omega, v));
  deskew_scan(sim.scan, ConstantTwistMotion(omega, v), SE3::identity());
  const ScanFeatures f =
      extract_features(preprocess_scan(sim.scan, ScanPreprocessConfig()), 16, FeatureConfig());
  const RegistrationResult r =
      register_scan(f, map, perturbed(kScanPose, -0.2, 0.2, 0, 0, 0, -0.05), RegistrationConfig());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT((r.T_m_l.translation() - kScanPose.translation()).norm(), 0.02);
  EXPECT_LT(angle_deg(r.T_m_l, kScanPose), 0.2);
}

TEST(ScanRegistration, FailsClearlyWithoutMapOrCorrespondences) {
  const ScanFeatures f = test::static_scan_features(test::room_scene(), test::vlp16(), kScanPose);
  const RegistrationResult empty = register_scan(f, LocalMap(), kScanPose, RegistrationConfig());
  EXPECT_EQ(empty.status, RegistrationStatus::kEmptyMap);
  EXPECT_FALSE(empty.message.empty());
  // A map of a different place 1 km away: nothing within the gates.
  const LocalMap far = test::map_from_poses(test::room_scene(), test::vlp16(), {kMapPose});
  const RegistrationResult none =
      register_scan(f, far, perturbed(kScanPose, 1000, 0, 0, 0, 0, 0), RegistrationConfig());
  EXPECT_EQ(none.status, RegistrationStatus::kTooFewCorrespondences);
  EXPECT_NE(none.message.find("correspondences"), std::string::npos) << none.message;
  EXPECT_FALSE(none.ok());
  // Too few features to reach min_correspondences.
  ScanFeatures few;
  few.planes.assign(f.planes.begin(), f.planes.begin() + 20);
  EXPECT_EQ(register_scan(few, far, kScanPose, RegistrationConfig()).status,
            RegistrationStatus::kTooFewCorrespondences);
  // A non-finite guess (lpvimo_register --init ... nan) used to run 50 iterations and print a
  // NaN transform as a result.
  const SE3 nan_guess(Eigen::Quaterniond::Identity(),
                      Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
  EXPECT_THROW(register_scan(f, far, nan_guess, RegistrationConfig()), InputError);
}

// A failed registration returns the guess and no information, whichever check failed last.
TEST(ScanRegistration, TooFewInliersReturnsTheGuess) {
  const test::SimScene scene = test::room_scene();
  const LocalMap map = test::map_from_poses(scene, test::vlp16(), {kMapPose}, 0.01);
  const ScanFeatures f = test::static_scan_features(scene, test::vlp16(), kScanPose, 0.01, 7);
  RegistrationConfig config;
  config.min_inlier_ratio = 1.0;     // every feature an inlier,
  config.inlier_threshold_m = 1e-4;  // within 0.1 mm, under 1 cm of range noise
  const SE3 guess = perturbed(kScanPose, 0.3, -0.2, 0.1, 0.03, -0.02, 0.08);
  const RegistrationResult r = register_scan(f, map, guess, config);
  EXPECT_EQ(r.status, RegistrationStatus::kLowInlierRatio);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.T_m_l.matrix().isApprox(guess.matrix(), 1e-12));
  EXPECT_TRUE(r.measurement_T_m_l.matrix().isApprox(guess.matrix(), 1e-12));
  EXPECT_EQ(r.information.norm(), 0.0);
}

TEST(ScanRegistration, ConfigLoadsWithItsDegeneracySection) {
  const auto reader = ConfigReader::from_string(
      "max_iterations: 12\nrobust_scale_m: 0.2\ndegeneracy:\n  min_normalized_eigenvalue: 0.05\n",
      "lidar.yaml");
  const RegistrationConfig c = RegistrationConfig::load(reader);
  EXPECT_EQ(c.max_iterations, 12);
  EXPECT_EQ(c.robust_scale_m, 0.2);
  EXPECT_EQ(c.degeneracy.min_normalized_eigenvalue, 0.05);
  EXPECT_TRUE(reader.unknown_keys().empty());
  const auto bad = ConfigReader::from_string("knn: 2\n", "lidar.yaml");
  try {
    RegistrationConfig::load(bad);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lidar.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("knn"), std::string::npos) << e.what();
  }
  // A negative convergence bound would never stop the iterations early (it was accepted).
  EXPECT_THROW(RegistrationConfig::load(
                   ConfigReader::from_string("converged_translation_m: -1\n", "lidar.yaml")),
               ConfigError);
}

// The same front end for 16-, 32-, 64- and 128-ring sensors.
class RegistrationAcrossSensors : public ::testing::TestWithParam<BeamPattern> {};

TEST_P(RegistrationAcrossSensors, RecoversThePose) {
  const test::SimScene scene = test::room_scene();
  const LocalMap map = test::map_from_poses(scene, GetParam(), {kMapPose}, 0.01);
  const ScanFeatures f = test::static_scan_features(scene, GetParam(), kScanPose, 0.01, 9);
  const RegistrationResult r = register_scan(
      f, map, perturbed(kScanPose, 0.2, 0.2, -0.1, -0.02, 0.03, 0.05), RegistrationConfig());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT((r.T_m_l.translation() - kScanPose.translation()).norm(), 0.02);
  EXPECT_LT(angle_deg(r.T_m_l, kScanPose), 0.2);
  EXPECT_FALSE(r.degenerate()) << r.degeneracy.normalized_eigenvalues.transpose();
}

INSTANTIATE_TEST_SUITE_P(Sensors, RegistrationAcrossSensors,
                         ::testing::Values(test::vlp16(), test::hdl32(), test::ring64(),
                                           test::ring128()),
                         test::beam_pattern_name);

}  // namespace
}  // namespace lpvimo
