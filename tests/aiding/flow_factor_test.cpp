#include "lpvimo/aiding/flow_factor.hpp"

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <random>

#include "cost_check.hpp"
#include "lpvimo/aiding/flow_gate.hpp"
#include "lpvimo/aiding/range_height.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/sim/flow_simulator.hpp"

namespace lpvimo {
namespace {

// A textured flat ground and a body hovering 1.2 m above it, moving and turning.
struct FlowScene {
  World world;
  Kinematics k;
  SE3 T_b_f;  // the simulator's convention: z_f looks down from a level body
  FlowScene() {
    Material ground;
    ground.texture_contrast = 0.2;
    world.materials.push_back(ground);
    world.finalize();
    k.T_w_b = SE3(rotation_from_rpy(0.08, -0.05, 0.9), Eigen::Vector3d(1, 2, 1.2));
    k.v_w = Eigen::Vector3d(0.7, -0.4, 0.05);
    k.omega_b = Eigen::Vector3d(0.3, -0.2, 0.5);
    T_b_f = SE3(rotation_from_rpy(M_PI, 0.0, 0.1), Eigen::Vector3d(0.04, -0.02, -0.05));
  }
};

struct Blocks {
  double pose[7], v[3], bg[3], scale[1] = {1.0};
  Blocks(const Kinematics& k, const Eigen::Vector3d& b_g, double s) {
    const Eigen::Quaterniond& q = k.T_w_b.quaternion();
    const Eigen::Vector3d& p = k.T_w_b.translation();
    double tmp[7] = {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
    std::copy(tmp, tmp + 7, pose);
    std::copy(k.v_w.data(), k.v_w.data() + 3, v);
    std::copy(b_g.data(), b_g.data() + 3, bg);
    scale[0] = s;
  }
  std::vector<double*> params(bool with_scale) {
    std::vector<double*> out{pose, v, bg};
    if (with_scale) out.push_back(scale);
    return out;
  }
};

Eigen::Vector2d residual(const ceres::CostFunction& cost, std::vector<double*> params) {
  Eigen::Vector2d r;
  EXPECT_TRUE(cost.Evaluate(params.data(), r.data(), nullptr));
  return r;
}

TEST(FlowModel, AgreesWithTheSimulatorInBothModes) {
  FlowScene s;
  std::mt19937_64 rng(7);
  FlowSimConfig cfg;
  cfg.velocity_noise_mps = cfg.height_noise_m = cfg.angular_noise_radps = 0.0;
  double d = 0.0;
  const auto vel = simulate_flow(cfg, s.world, s.k, s.T_b_f, 0, 0.0, rng, &d);
  ASSERT_TRUE(vel.has_value());
  const Eigen::Vector3d b_g(0.01, -0.02, 0.005);
  const Eigen::Vector3d omega_meas = s.k.omega_b + b_g;
  const Eigen::Matrix3d R = s.k.T_w_b.rotation();
  const FlowMount mount = FlowMount::from(s.T_b_f, FlowViewAxis::kPlusZ);
  const FlowPrediction pv = predict_flow_velocity(mount, R, s.k.v_w, omega_meas, b_g, 1.0);
  EXPECT_NEAR(pv.z.x(), vel->v_x_mps, 1e-12);
  EXPECT_NEAR(pv.z.y(), vel->v_y_mps, 1e-12);
  EXPECT_NEAR(vel->height_m, d, 1e-12);
  // The module's height is a range along its view axis (+z_f here): the height factor's beam.
  const RangeBeam beam = RangeBeam::from(s.T_b_f, Eigen::Vector3d(0, 0, 1));
  EXPECT_NEAR(range_height_innovation(beam, s.k.T_w_b.translation(), R, vel->height_m, 0.0), 0.0,
              1e-9);
  // The state-derived distance equals the ray cast's.
  double d_state = 0.0;
  ASSERT_TRUE(distance_to_ground(mount, s.k.T_w_b.translation(), R, 0.0, d_state));
  EXPECT_NEAR(d_state, d, 1e-9);

  cfg.angular = true;
  const auto ang = simulate_flow(cfg, s.world, s.k, s.T_b_f, 0, 0.0, rng);
  ASSERT_TRUE(ang.has_value());
  const FlowPrediction pa = predict_angular_flow(mount, R, s.k.v_w, omega_meas, b_g, d, 1.0);
  EXPECT_NEAR(pa.z.x(), ang->flow_x_radps, 1e-12);
  EXPECT_NEAR(pa.z.y(), ang->flow_y_radps, 1e-12);
}

TEST(FlowFactor, VelocityJacobiansMatchNumericDifferentiation) {
  FlowScene s;
  const FlowMount mount = FlowMount::from(s.T_b_f, FlowViewAxis::kPlusZ);
  const PoseManifold pm;
  for (bool with_scale : {false, true}) {
    const auto cost = make_flow_velocity_factor(mount, Eigen::Vector2d(0.3, -0.6),
                                                Eigen::Vector3d(0.3, -0.2, 0.5), 0.05, with_scale);
    Blocks b(s.k, Eigen::Vector3d(0.01, 0.02, -0.03), 0.93);
    std::vector<const ceres::Manifold*> m{&pm, nullptr, nullptr};
    if (with_scale) m.push_back(nullptr);
    test::expect_jacobians_match(*cost, b.params(with_scale), m, 1e-6);
  }
}

TEST(FlowFactor, AngularJacobiansMatchForMeasuredAndStateDistance) {
  FlowScene s;
  const PoseManifold pm;
  for (FlowViewAxis view : {FlowViewAxis::kPlusZ, FlowViewAxis::kMinusZ}) {
    // kMinusZ with a body-aligned sensor (the Crazyflie): f = b looks along −z_b.
    // (slightly rotated: with R_b_u = I some Jacobian entries are exactly zero, which the
    // gradient checker's relative error cannot compare with numeric noise).
    const SE3 T_b_f = view == FlowViewAxis::kPlusZ
                          ? s.T_b_f
                          : SE3(rotation_from_rpy(0.02, -0.03, 0.05), Eigen::Vector3d(0, 0, -0.03));
    const FlowMount mount = FlowMount::from(T_b_f, view);
    for (bool from_state : {false, true}) {
      for (bool with_scale : {false, true}) {
        FlowDistance dist;
        dist.from_state = from_state;
        dist.d_m = 1.3;
        dist.ground_z = 0.1;
        const auto cost =
            make_angular_flow_factor(mount, Eigen::Vector2d(0.4, -0.9),
                                     Eigen::Vector3d(0.3, -0.2, 0.5), 0.3, dist, with_scale);
        Blocks b(s.k, Eigen::Vector3d(0.01, 0.02, -0.03), 1.05);
        std::vector<const ceres::Manifold*> m{&pm, nullptr, nullptr};
        if (with_scale) m.push_back(nullptr);
        test::expect_jacobians_match(*cost, b.params(with_scale), m, 1e-6);
      }
    }
  }
}

TEST(FlowFactor, ResidualVanishesAtTheTruthAndScalesWithK) {
  FlowScene s;
  const Eigen::Vector3d b_g(0.01, -0.02, 0.005), omega_meas = s.k.omega_b + b_g;
  const FlowMount mount = FlowMount::from(s.T_b_f, FlowViewAxis::kPlusZ);
  const Eigen::Matrix3d R = s.k.T_w_b.rotation();
  const double k = 0.85;
  const Eigen::Vector2d z = predict_flow_velocity(mount, R, s.k.v_w, omega_meas, b_g, k).z;
  const auto cost = make_flow_velocity_factor(mount, z, omega_meas, 0.05, true);
  Blocks truth(s.k, b_g, k);
  EXPECT_LT(residual(*cost, truth.params(true)).norm(), 1e-12);
  Blocks wrong_scale(s.k, b_g, 1.0);
  EXPECT_GT(residual(*cost, wrong_scale.params(true)).norm(), 0.5);
}

TEST(FlowFactor, ScaleRandomWalkAndPrior) {
  const auto rw = make_flow_scale_random_walk_factor(0.02, 0.25);
  double ki[1] = {0.9}, kj[1] = {0.95};
  test::expect_jacobians_match(*rw, {ki, kj}, {nullptr, nullptr}, 1e-9);
  double r = 0.0;
  const double* args[2] = {ki, kj};
  ASSERT_TRUE(rw->Evaluate(args, &r, nullptr));
  EXPECT_NEAR(r, 0.05 / (0.02 * 0.5), 1e-12);
  const auto prior = make_flow_scale_prior_factor(1.0, 0.2);
  test::expect_jacobians_match(*prior, {ki}, {nullptr}, 1e-9);
  EXPECT_THROW(make_flow_scale_random_walk_factor(0.0, 1.0), InputError);
  EXPECT_THROW(
      make_angular_flow_factor(FlowMount{}, Eigen::Vector2d::Zero(), Eigen::Vector3d::Zero(), 0.3,
                               FlowDistance{false, 0.0, 0}, false),
      InputError);
}

TEST(FlowGate, CountsEachRejectionReason) {
  FlowGateConfig cfg;
  cfg.min_quality = 50;
  FlowGate gate(cfg);
  FlowSample s;
  s.angular = true;
  s.quality = 200;
  s.flow_x_radps = 1.0;
  EXPECT_EQ(gate.evaluate(s, 1.0, 1.0), FlowGateReason::kAccepted);
  s.quality = 20;
  EXPECT_EQ(gate.evaluate(s, 1.0, 1.0), FlowGateReason::kQuality);
  s.quality = 200;
  s.flow_y_radps = -7.0;
  EXPECT_EQ(gate.evaluate(s, 1.0, 1.0), FlowGateReason::kMagnitude);
  s.flow_y_radps = 0.0;
  EXPECT_EQ(gate.evaluate(s, 0.05, 1.0), FlowGateReason::kDistance);
  EXPECT_EQ(gate.evaluate(s, 1.0, std::cos(0.8)), FlowGateReason::kTilt);
  s.angular = false;
  s.v_x_mps = 5.0;
  EXPECT_EQ(gate.evaluate(s, 1.0, 1.0), FlowGateReason::kMagnitude);
  const FlowGateCounts& c = gate.counts();
  EXPECT_EQ(c.evaluated, 6u);
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.quality, 1u);
  EXPECT_EQ(c.magnitude, 2u);
  EXPECT_EQ(c.distance, 1u);
  EXPECT_EQ(c.tilt, 1u);
}

}  // namespace
}  // namespace lpvimo
