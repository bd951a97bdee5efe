#include "lpvimo/backend/lidar_measurement.hpp"

#include <gtest/gtest.h>

#include "lpvimo/core/so3.hpp"
#include "numeric_diff.hpp"

namespace lpvimo {
namespace {

// A = ∂δ_l/∂δ_b: perturb the body pose on the right, map it to the LiDAR pose through the
// extrinsic, and read the LiDAR-frame perturbation back.
TEST(LidarMeasurement, TangentMapMatchesNumericDerivative) {
  const SE3 T_w_b(quat_exp(Eigen::Vector3d(0.2, -0.4, 1.1)), Eigen::Vector3d(3, -1, 0.5));
  const SE3 T_b_l(quat_exp(Eigen::Vector3d(0.01, 0.02, -1.57)), Eigen::Vector3d(0.1, 0.0, 0.3));
  const SE3 T_w_l = T_w_b * T_b_l;
  const auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
    const SE3 T_w_b_d(T_w_b.quaternion() * quat_exp(d.tail<3>()),
                      T_w_b.translation() + d.head<3>());
    const SE3 T_w_l_d = T_w_b_d * T_b_l;
    Vector6d dl;
    dl << T_w_l_d.translation() - T_w_l.translation(),
        quat_log(T_w_l.quaternion().conjugate() * T_w_l_d.quaternion());
    return dl;
  };
  const Eigen::MatrixXd Jn = test::numeric_jacobian(f, 6);
  EXPECT_LT(test::max_relative_error(lidar_from_body_tangent(T_w_l, T_b_l), Jn), 1e-8);

  // The body information keeps the LiDAR information's meaning: δ_lᵀΛ_lδ_l = δ_bᵀΛ_bδ_b.
  Matrix6d info_l = Matrix6d::Identity();
  info_l.diagonal() << 1e4, 2e4, 3e4, 1e5, 2e5, 3e5;
  const BodyPoseMeasurement m = body_pose_from_lidar(T_w_l, info_l, T_b_l);
  EXPECT_TRUE(m.T_w_b.matrix().isApprox(T_w_b.matrix(), 1e-12));
  Vector6d db;
  db << 0.01, -0.02, 0.03, 0.001, 0.002, -0.003;
  const Vector6d dl = lidar_from_body_tangent(T_w_l, T_b_l) * db;
  EXPECT_NEAR(dl.dot(info_l * dl), db.dot(m.information * db), 1e-9);
}

}  // namespace
}  // namespace lpvimo
