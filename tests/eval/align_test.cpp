// Umeyama SE(3)/Sim(3), yaw + translation and first-pose alignment.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/eval/align.hpp"
#include "test_trajectories.hpp"

namespace lpvimo {
namespace {

double cost(const Alignment& a, const Eigen::Matrix3Xd& est, const Eigen::Matrix3Xd& ref) {
  return ((a.scale * a.R * est).colwise() + a.t - ref).squaredNorm();
}

const Eigen::Matrix3d kR = rotation_from_rpy(0.3, -0.2, 2.5);
const Eigen::Vector3d kT(10.0, -4.0, 2.0);

TEST(Umeyama, RecoversAKnownSim3AndSe3Exactly) {
  const PoseTrajectory est = test::random_walk(50, 1);
  const PoseTrajectory ref = test::transformed(est, kR, kT, 1.7);
  const Alignment sim3 = umeyama(positions_of(est), positions_of(ref), true);
  EXPECT_LT((sim3.R - kR).norm(), 1e-12);
  EXPECT_LT((sim3.t - kT).norm(), 1e-10);
  EXPECT_NEAR(sim3.scale, 1.7, 1e-12);

  const Alignment se3 =
      umeyama(positions_of(est), positions_of(test::transformed(est, kR, kT)), false);
  EXPECT_LT((se3.R - kR).norm(), 1e-12);
  EXPECT_LT((se3.t - kT).norm(), 1e-10);
  EXPECT_EQ(se3.scale, 1.0);
}

TEST(Umeyama, IsALeastSquaresMinimumOnNoisyPoints) {
  const PoseTrajectory est = test::random_walk(40, 2);
  Eigen::Matrix3Xd ref = positions_of(test::transformed(est, kR, kT, 0.8));
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (Eigen::Index i = 0; i < ref.cols(); ++i) {
    ref.col(i) += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  }
  const Eigen::Matrix3Xd x = positions_of(est);
  for (const bool with_scale : {false, true}) {
    const Alignment best = umeyama(x, ref, with_scale);
    EXPECT_NEAR(best.R.determinant(), 1.0, 1e-12);
    const double c0 = cost(best, x, ref);
    for (int k = 0; k < 7; ++k) {  // every single-parameter nudge costs more
      for (const double h : {1e-4, -1e-4}) {
        Alignment a = best;
        if (k < 3)
          a.R = best.R * so3_exp(Eigen::Vector3d::Unit(k) * h);
        else if (k < 6)
          a.t += Eigen::Vector3d::Unit(k - 3) * h;
        else if (with_scale)
          a.scale *= 1.0 + h;
        else
          continue;
        EXPECT_GT(cost(a, x, ref), c0) << "parameter " << k << " step " << h;
      }
    }
  }
}

TEST(Umeyama, ReturnsARotationForMirroredPointsAndRejectsDegenerateOnes) {
  const Eigen::Matrix3Xd x = positions_of(test::random_walk(30, 4));
  Eigen::Matrix3Xd mirrored = x;
  mirrored.row(2) *= -1.0;
  EXPECT_NEAR(umeyama(x, mirrored, false).R.determinant(), 1.0, 1e-12);

  const Eigen::Matrix3Xd collinear = positions_of(test::straight_line(10));
  EXPECT_THROW(umeyama(collinear, collinear, false), InputError);
  EXPECT_THROW(umeyama(x, collinear, false), InputError);  // sizes differ
}

TEST(AlignPositionYaw, RecoversYawAndTranslationOnly) {
  const PoseTrajectory est = test::random_walk(60, 5);
  const Eigen::Matrix3d Rz = rotation_from_rpy(0.0, 0.0, -1.2);
  const Alignment a = align(test::transformed(est, Rz, kT), est, AlignMode::kPosYaw);
  EXPECT_LT((a.R - Rz).norm(), 1e-12);
  EXPECT_LT((a.t - kT).norm(), 1e-10);

  // With roll and pitch in the true map, the 4-DoF optimum still has a pure-yaw rotation and is a
  // minimum over yaw and translation.
  const Eigen::Matrix3Xd x = positions_of(est);
  const Eigen::Matrix3Xd y = positions_of(test::transformed(est, kR, kT));
  const Alignment b = align_position_yaw(x, y);
  EXPECT_NEAR(b.R(2, 2), 1.0, 1e-15);
  const double c0 = cost(b, x, y);
  for (const double h : {1e-4, -1e-4}) {
    Alignment c = b;
    c.R = b.R * rotation_from_rpy(0.0, 0.0, h);
    c.t = (y - c.R * x).rowwise().mean();  // best translation for that yaw
    EXPECT_GT(cost(c, x, y), c0);
  }
}

TEST(Align, OriginMapsTheFirstPoseExactly) {
  const PoseTrajectory est = test::random_walk(20, 6);
  const PoseTrajectory ref = test::random_walk(20, 7);
  const PoseTrajectory aligned = apply_alignment(align(ref, est, AlignMode::kOrigin), est);
  EXPECT_LT((aligned.T_w_b[0] - ref.T_w_b[0]).norm(), 1e-12);
  // Relative motion is untouched.
  EXPECT_LT(
      ((aligned.T_w_b[0].inverse() * aligned.T_w_b[7]) - (est.T_w_b[0].inverse() * est.T_w_b[7]))
          .norm(),
      1e-10);
}

TEST(Align, ApplyScalesThenRotatesAndTranslates) {
  const PoseTrajectory est = test::random_walk(5, 8);
  Alignment a;
  a.R = kR;
  a.t = kT;
  a.scale = 2.0;
  const PoseTrajectory out = apply_alignment(a, est);
  for (std::size_t i = 0; i < est.size(); ++i) {
    EXPECT_LT((out.position(i) - (2.0 * kR * est.position(i) + kT)).norm(), 1e-12);
    EXPECT_LT((out.rotation(i) - kR * est.rotation(i)).norm(), 1e-14);
  }
  EXPECT_TRUE(apply_alignment(align(est, est, AlignMode::kNone), est).T_w_b == est.T_w_b);
  EXPECT_THROW(align(est, test::random_walk(6, 8), AlignMode::kSe3), InputError);
  EXPECT_EQ(parse_align_mode("posyaw"), AlignMode::kPosYaw);
  EXPECT_THROW(parse_align_mode("sim(3)"), ConfigError);
}

// A yaw ψ applied first and a tilt θ about a horizontal axis after it are recovered exactly,
// for small angles and for a yaw across ±π.
TEST(AlignmentAngles, SplitYawAndTilt) {
  for (const double yaw : {0.004, -0.3, 3.1}) {
    for (const double tilt : {0.0, 0.0057, 0.4}) {
      const Eigen::Vector3d axis = Eigen::Vector3d(0.6, -0.8, 0.0);  // horizontal, unit
      Alignment a;
      a.R = (Eigen::AngleAxisd(tilt, axis) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))
                .toRotationMatrix();
      const AlignmentAngles got = alignment_angles(a);
      EXPECT_NEAR(got.tilt_rad, tilt, 1e-12) << yaw << " " << tilt;
      EXPECT_NEAR(got.yaw_rad, yaw, 1e-12) << yaw << " " << tilt;
    }
  }
  Alignment flip;
  flip.R = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(std::abs(alignment_angles(flip).yaw_rad), M_PI, 1e-12);
  EXPECT_NEAR(alignment_angles(flip).tilt_rad, 0.0, 1e-12);
}

}  // namespace
}  // namespace lpvimo
