#include "lpvimo/lidar/degeneracy.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include <Eigen/Eigenvalues>

#include "lpvimo/core/so3.hpp"
#include "lpvimo/lidar/scan_registration.hpp"
#include "sim_pipeline.hpp"

namespace lpvimo {
namespace {

// |component of a unit tangent direction along the given tangent axis|.
double along(const Matrix6d& dirs, int col, int axis) { return std::abs(dirs(axis, col)); }

RegistrationResult register_in(const test::SimScene& scene, const SE3& T_scan, const SE3& guess,
                               const RegistrationConfig& config = RegistrationConfig()) {
  const LocalMap map = test::map_from_poses(scene, test::vlp16(), {SE3::identity()}, 0.01);
  const ScanFeatures f = test::static_scan_features(scene, test::vlp16(), T_scan, 0.01, 3);
  const RegistrationResult r = register_scan(f, map, guess, config);
  const double var = RegistrationConfig().point_noise_m * RegistrationConfig().point_noise_m;
  std::cout << "normalized eigenvalues: " << r.degeneracy.normalized_eigenvalues.transpose()
            << "\ninformation ratio: " << r.degeneracy.information_ratio.transpose()
            << "\nraw Hessian eigenvalues: "
            << Eigen::SelfAdjointEigenSolver<Matrix6d>(r.information_unreduced * var)
                   .eigenvalues()
                   .transpose()
            << "\n";
  return r;
}

// The corridor's axis is its weakest direction, but map sampling (a single-scan map, line fits
// through ring crossings) gives it about 0.005 of a correspondence's information: the default
// eigenvalue floor (1e-4) lets such weak directions through (docs/lidar.md), a conservative
// floor of 0.01 flags it; this test checks the remapping and reduction under the latter.
TEST(Degeneracy, CorridorIsDegenerateAlongItsAxisOnly) {
  const SE3 T_scan(rotation_from_rpy(0, 0, 0.05), Eigen::Vector3d(0.5, 0.2, 0.0));
  const SE3 guess(T_scan.rotation(), T_scan.translation() + Eigen::Vector3d(0.3, 0.05, 0.0));
  RegistrationConfig config;
  config.degeneracy.min_normalized_eigenvalue = 0.01;
  const RegistrationResult r = register_in(test::corridor_scene(), T_scan, guess, config);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.degeneracy.num_degenerate, 1) << r.degeneracy.normalized_eigenvalues.transpose();
  EXPECT_TRUE(r.degeneracy.degenerate[0]);
  EXPECT_GT(along(r.degeneracy.directions, 0, 0), 0.99);  // translation along x
  // The well-constrained part is recovered; along x the pose stays at the guess (remapping).
  EXPECT_LT(std::abs(r.T_m_l.translation().y() - T_scan.translation().y()), 0.02);
  EXPECT_LT(std::abs(r.T_m_l.translation().x() - guess.translation().x()), 0.02);
  // The information along the axis is reduced, across it (nearly) untouched.
  EXPECT_LT(r.information(0, 0), 0.5 * r.information_unreduced(0, 0));
  EXPECT_NEAR(r.information(1, 1), r.information_unreduced(1, 1),
              1e-3 * r.information_unreduced(1, 1));
}

TEST(Degeneracy, OpenFieldIsDegenerateInXYAndYaw) {
  const SE3 T_scan(rotation_from_rpy(0.01, 0.02, 0.3), Eigen::Vector3d(0.5, 0.2, 0.1));
  const RegistrationResult r = register_in(test::open_field_scene(), T_scan, T_scan);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.degeneracy.num_degenerate, 3) << r.degeneracy.normalized_eigenvalues.transpose();
  // The degenerate subspace is spanned by δp_x, δp_y and the rotation about the world z axis.
  Eigen::Matrix<double, 6, 3> D = r.degeneracy.directions.leftCols<3>();
  Vector6d yaw = Vector6d::Zero();
  yaw.tail<3>() = T_scan.rotation().transpose() * Eigen::Vector3d::UnitZ();  // right perturbation
  for (const Vector6d& v : {Vector6d(Vector6d::Unit(0)), Vector6d(Vector6d::Unit(1)), yaw}) {
    const Vector6d residual = v - D * (D.transpose() * D).ldlt().solve(D.transpose() * v);
    EXPECT_LT(residual.norm(), 0.05) << v.transpose();
  }
  // z, roll and pitch are still constrained: the height comes out right.
  EXPECT_LT(std::abs(r.T_m_l.translation().z() - 0.1), 0.02);
}

TEST(Degeneracy, ThresholdDoesNotScaleWithCorrespondenceCount) {
  // The same geometry with 100× the correspondences: raw eigenvalues grow 100×, the normalized
  // ones (and the verdict) do not. A raw "λ_min < 100" rule flips between the two.
  Matrix6d H = Matrix6d::Zero();
  H.diagonal() << 1e-4, 0.3, 0.3, 0.2, 0.2, 0.2;
  DegeneracyConfig cfg;
  cfg.min_normalized_eigenvalue = 0.01;
  const DegeneracyAnalysis small = analyze_degeneracy(H * 1000, 1000, 1.0, cfg);
  const DegeneracyAnalysis large = analyze_degeneracy(H * 100000, 100000, 1.0, cfg);
  EXPECT_EQ(small.num_degenerate, 1);
  EXPECT_EQ(large.num_degenerate, 1);
  EXPECT_NEAR(small.normalized_eigenvalues[0], large.normalized_eigenvalues[0], 1e-12);
}

TEST(Degeneracy, ReductionAndProjectorAreConsistent) {
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Random();
  Matrix6d H = 0.1 * A * A.transpose() + Matrix6d::Identity();  // all eigenvalues >= 1
  H.row(2) *= 1e-2;                                             // make δp_z weak
  H.col(2) *= 1e-2;
  DegeneracyConfig cfg;
  cfg.min_normalized_eigenvalue = 0.01;
  const DegeneracyAnalysis a = analyze_degeneracy(H, 1.0, 1.0, cfg);
  ASSERT_EQ(a.num_degenerate, 1);
  EXPECT_GT(std::abs(a.directions(2, 0)), 0.99);
  // The projector removes the degenerate direction and keeps the constrained ones.
  EXPECT_LT((a.projector * a.directions.col(0)).norm(), 1e-9);
  for (int i = 1; i < 6; ++i) {
    EXPECT_LT((a.projector * a.directions.col(i) - a.directions.col(i)).norm(), 1e-9);
  }
  // Scale 1 everywhere returns the input; the reduced matrix is symmetric and PSD.
  DegeneracyAnalysis identity = a;
  identity.information_scale.setOnes();
  EXPECT_LT((reduce_information(H, identity) - H).norm(), 1e-9 * H.norm());
  const Matrix6d R = reduce_information(H, a);
  EXPECT_LT((R - R.transpose()).norm(), 1e-12 * H.norm());
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Matrix6d>(R).eigenvalues().minCoeff(), -1e-9);
  EXPECT_LT(R(2, 2), H(2, 2));
}

TEST(Degeneracy, InformationThatTheFitNoiseExplainsIsDegenerate) {
  // All eigenvalues are large, but along δp_x the noise model accounts for 90 % of the
  // information (ratio 1.1 < 3): that direction alone is degenerate, with its information
  // scaled by (ratio / min_information_ratio)².
  Matrix6d H = Matrix6d::Identity();
  H(0, 0) = 0.5;
  const SpuriousInformation noise = [&](const Matrix6d& V) {
    Vector6d out;
    for (int i = 0; i < 6; ++i) {
      const double info = V.col(i).dot(H * V.col(i));
      out[i] = std::abs(V(0, i)) > 0.9 * V.col(i).norm() ? info / 1.1 : info / 100.0;
    }
    return out;
  };
  const DegeneracyConfig cfg;
  const DegeneracyAnalysis a = analyze_degeneracy(H, 1.0, 1.0, cfg, noise);
  ASSERT_EQ(a.num_degenerate, 1) << a.information_ratio.transpose();
  EXPECT_TRUE(a.degenerate[0]);
  EXPECT_GT(along(a.directions, 0, 0), 0.99);
  EXPECT_NEAR(a.information_ratio[0], 1.1, 1e-9);
  EXPECT_NEAR(a.information_scale[0], std::pow(1.1 / cfg.min_information_ratio, 2), 1e-9);
  // Without the noise model only the eigenvalue rule applies: nothing is degenerate.
  EXPECT_EQ(analyze_degeneracy(H, 1.0, 1.0, cfg).num_degenerate, 0);
}

}  // namespace
}  // namespace lpvimo
