// The non-holonomic constraint (aiding/non_holonomic_factor.hpp, docs/factors.md §12).
#include "lpvimo/aiding/non_holonomic_factor.hpp"

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cost_check.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {
namespace {

struct Blocks {
  double pose[7];
  Eigen::Vector3d v_w, b_g;
  Blocks(const Eigen::Matrix3d& R_w_b, const Eigen::Vector3d& v, const Eigen::Vector3d& bg)
      : v_w(v), b_g(bg) {
    const Eigen::Quaterniond q(R_w_b);
    const double x[7] = {1.0, -2.0, 0.5, q.x(), q.y(), q.z(), q.w()};
    std::copy(x, x + 7, pose);
  }
  std::vector<double*> params() { return {pose, v_w.data(), b_g.data()}; }
  Eigen::Vector2d residual(const ceres::CostFunction& f) {
    Eigen::Vector2d r;
    const std::vector<double*> p = params();
    EXPECT_TRUE(f.Evaluate(p.data(), r.data(), nullptr));
    return r;
  }
};

// A vehicle frame turned and offset in the body (an IMU mounted sideways, ahead of the axle),
// at a state that moves and turns: every block's Jacobian against central differences.
TEST(NonHolonomicFactor, JacobiansMatchNumericDifferentiation) {
  const Eigen::Matrix3d R_b_v = rotation_from_rpy(0.1, -0.2, 1.4);
  const auto cost = make_non_holonomic_factor(R_b_v, Eigen::Vector3d(-0.4, 0.1, -0.3),
                                              Eigen::Vector3d(0.05, -0.1, 0.6), 0.05, 0.1);
  Blocks b(rotation_from_rpy(0.05, 0.03, 0.7), Eigen::Vector3d(1.1, -0.4, 0.2),
           Eigen::Vector3d(0.01, -0.02, 0.03));
  const PoseManifold pm;
  test::expect_jacobians_match(*cost, b.params(), {&pm, nullptr, nullptr}, 1e-6);
}

// A car driving forward and turning at 0.5 rad/s: its rear axle (1.2 m behind the IMU) moves
// along its heading, so the residual vanishes there, while the IMU itself slides sideways at
// ω·1.2 m; a sideways slip of 0.1 m/s reads 0.1/σ.
TEST(NonHolonomicFactor, VanishesForARollingWheelAndMeasuresASlip) {
  const double yaw = 0.8, speed = 2.0, rate = 0.5, arm = 1.2;
  const Eigen::Matrix3d R_w_b = rotation_from_rpy(0.0, 0.0, yaw);
  const Eigen::Vector3d b_g(0.002, -0.001, 0.003);
  const Eigen::Vector3d omega_meas = Eigen::Vector3d(0.0, 0.0, rate) + b_g;
  const Eigen::Vector3d p_b_v(-arm, 0.0, 0.0);
  // The IMU's velocity: the axle's (speed along x) plus ω × (−p_b_v).
  const Eigen::Vector3d v_b =
      Eigen::Vector3d(speed, 0.0, 0.0) + Eigen::Vector3d(0, 0, rate).cross(-p_b_v);
  const double sigma = 0.05;
  const auto at_axle =
      make_non_holonomic_factor(Eigen::Matrix3d::Identity(), p_b_v, omega_meas, sigma, sigma);
  Blocks rolling(R_w_b, R_w_b * v_b, b_g);
  EXPECT_LT(rolling.residual(*at_axle).norm(), 1e-12);
  const auto at_imu = make_non_holonomic_factor(Eigen::Matrix3d::Identity(),
                                                Eigen::Vector3d::Zero(), omega_meas, sigma, sigma);
  EXPECT_NEAR(rolling.residual(*at_imu).x(), rate * arm / sigma, 1e-9);
  Blocks slipping(R_w_b, R_w_b * (v_b + Eigen::Vector3d(0.0, 0.1, 0.0)), b_g);
  EXPECT_NEAR(slipping.residual(*at_axle).x(), 0.1 / sigma, 1e-9);
  EXPECT_NEAR(slipping.residual(*at_axle).y(), 0.0, 1e-12);
}

// The vehicle frame's axes, not the body's, decide what is sideways: an IMU mounted with its x
// axis pointing left (yaw 90° from the vehicle) sees the forward motion along its −y.
TEST(NonHolonomicFactor, TheVehicleFrameDecidesWhatIsSideways) {
  const Eigen::Matrix3d R_b_v = rotation_from_rpy(0.0, 0.0, -M_PI / 2);  // v's x = b's −y
  const auto cost = make_non_holonomic_factor(R_b_v, Eigen::Vector3d::Zero(),
                                              Eigen::Vector3d::Zero(), 0.05, 0.05);
  Blocks forward(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, -1.5, 0.0),
                 Eigen::Vector3d::Zero());
  EXPECT_LT(forward.residual(*cost).norm(), 1e-12);
  Blocks sideways(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.5, 0.0, 0.0),
                  Eigen::Vector3d::Zero());
  EXPECT_NEAR(std::abs(sideways.residual(*cost).x()), 1.5 / 0.05, 1e-9);
}

TEST(NonHolonomicFactor, RejectsBadInput) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  EXPECT_THROW(make_non_holonomic_factor(I, z, z, 0.0, 0.05), InputError);
  EXPECT_THROW(make_non_holonomic_factor(I, z, z, 0.05, -1.0), InputError);
  Eigen::Vector3d nan = z;
  nan.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make_non_holonomic_factor(I, z, nan, 0.05, 0.05), InputError);
  EXPECT_THROW(make_non_holonomic_factor(I, nan, z, 0.05, 0.05), InputError);
}

TEST(NonHolonomicConfig, LoadsItsKeysAndRejectsBadValues) {
  const NonHolonomicConfig c = NonHolonomicConfig::load(ConfigReader::from_string(
      "enabled: true\nlateral_sigma_mps: 0.1\nvertical_sigma_mps: 0.02\nhuber_scale: 3\n"
      "vehicle_rpy_deg: [0, 0, 90]\nreference_point_m: [-0.5, 0, -0.2]\n",
      "test"));
  EXPECT_TRUE(c.enabled);
  EXPECT_DOUBLE_EQ(c.lateral_sigma_mps, 0.1);
  EXPECT_DOUBLE_EQ(c.vertical_sigma_mps, 0.02);
  EXPECT_DOUBLE_EQ(c.huber_scale, 3.0);
  EXPECT_LT((c.R_b_v() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_EQ(c.reference_point_m, Eigen::Vector3d(-0.5, 0.0, -0.2));
  EXPECT_THROW(NonHolonomicConfig::load(ConfigReader::from_string("lateral_sigma_mps: 0", "t")),
               ConfigError);
  EXPECT_THROW(NonHolonomicConfig::load(ConfigReader::from_string("huber_scale: -1", "t")),
               ConfigError);
  NonHolonomicConfig bad;
  bad.vertical_sigma_mps = std::numeric_limits<double>::infinity();
  EXPECT_THROW(bad.validate(), ConfigError);
}

}  // namespace
}  // namespace lpvimo
