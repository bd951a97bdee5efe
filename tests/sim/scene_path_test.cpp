#include <gtest/gtest.h>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/sim/imu_simulator.hpp"
#include "lpvimo/sim/scene_path.hpp"
#include "lpvimo/sim/scenes.hpp"

namespace lpvimo {
namespace {

// Velocity, acceleration and body rate must be the derivatives of the pose (central differences).
void check_derivatives(const ScenePath& path) {
  const TimeNs h = 100'000;  // 0.1 ms
  int checked = 0;
  for (TimeNs t = path.t_begin_ns() + h; t < path.t_end_ns() - h; t += 733'000'000) {
    const Kinematics k = path.at(t), kp = path.at(t + h), km = path.at(t - h);
    const double dt = ns_to_s(h);
    const Eigen::Vector3d v_num = (kp.T_w_b.translation() - km.T_w_b.translation()) / (2 * dt);
    const Eigen::Vector3d a_num = (kp.v_w - km.v_w) / (2 * dt);
    const Eigen::Vector3d w_num =
        so3_log(km.T_w_b.rotation().transpose() * kp.T_w_b.rotation()) / (2 * dt);
    EXPECT_LT((v_num - k.v_w).norm(), 1e-5) << "t " << t;
    EXPECT_LT((a_num - k.a_w).norm(), 1e-4) << "t " << t;
    EXPECT_LT((w_num - k.omega_b).norm(), 1e-5) << "t " << t;
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(ScenePath, DerivativesOfCartAndHandHeldPaths) {
  const Scene a = make_scene('a');  // cart over a ramp: pitch changes
  check_derivatives(ScenePath(a.waypoints, a.world, a.rig));
  const Scene b = make_scene('b');  // hand-held gait
  check_derivatives(ScenePath(b.waypoints, b.world, b.rig));
}

// The multirotor's tilt comes from its acceleration (roll and pitch rates from the jerk): the
// same check of ω against the pose, and the physics that sets it: an ideal accelerometer on a
// multirotor without drag reads thrust only, along body z, while it flies and while it stands.
TEST(ScenePath, MultirotorTiltsWithItsAccelerationAndReadsThrustOnly) {
  const Scene g = make_scene('g');
  ASSERT_EQ(g.rig.kind, RigConfig::Kind::kMultirotor);
  const ScenePath path(g.waypoints, g.world, g.rig);
  check_derivatives(path);
  double max_tilt_rad = 0.0, max_rate_radps = 0.0, max_z = -1e9;
  for (TimeNs t = path.t_begin_ns(); t <= path.t_end_ns(); t += 20'000'000) {
    const Kinematics k = path.at(t);
    const ImuSample m = ImuSimulator::ideal_sample(k, t, g.rig.gravity_mps2);
    ASSERT_LT(m.acc_mps2.head<2>().norm(), 1e-9 * m.acc_mps2.norm()) << "t " << t;
    ASSERT_GT(m.acc_mps2.z(), 0.0);
    max_tilt_rad = std::max(max_tilt_rad, std::acos(k.T_w_b.rotation()(2, 2)));
    max_rate_radps = std::max(max_rate_radps, k.omega_b.norm());
    max_z = std::max(max_z, k.T_w_b.translation().z());
  }
  // Standing on the floor before take-off; flying between 1.1 and 1.9 m; moving like a MAV.
  EXPECT_NEAR(path.at(path.t_begin_ns()).T_w_b.translation().z(), g.rig.landed_height_m, 1e-9);
  EXPECT_NEAR(max_z, g.rig.body_height_m + g.rig.altitude_m, 0.05);
  EXPECT_GT(max_tilt_rad, 0.03);
  EXPECT_LT(max_tilt_rad, 0.35);
  EXPECT_GT(max_rate_radps, 0.5);
}

TEST(ScenePath, StandsStillAtStartAndFollowsTerrain) {
  const Scene a = make_scene('a');
  const ScenePath p(a.waypoints, a.world, a.rig);
  const Kinematics k0 = p.at(p.t_begin_ns() + s_to_ns(1.0));
  EXPECT_LT(k0.v_w.norm(), 1e-12);
  EXPECT_LT(k0.omega_b.norm(), 1e-12);
  // On the flat top of the ramp hump (x 9..12 m, 0.3 m high) the body is 0.3 m higher.
  bool on_top = false;
  for (TimeNs t = p.t_begin_ns(); t <= p.t_end_ns(); t += 50'000'000) {
    const Eigen::Vector3d x = p.at(t).T_w_b.translation();
    if (x.x() > 10.0 && x.x() < 11.0 && x.y() < -1.0) {
      EXPECT_NEAR(x.z(), 0.3 + a.rig.body_height_m, 0.01);
      on_top = true;
    }
  }
  EXPECT_TRUE(on_top);
}

TEST(Scenes, PathLengthsWithinTenPercentOfThePaper) {
  for (char id : std::string("abcde")) {
    const Scene s = make_scene(id);
    const double len = ScenePath(s.waypoints, s.world, s.rig).length_m();
    EXPECT_NEAR(len, s.paper_length_m, 0.1 * s.paper_length_m) << "scene " << id;
  }
  EXPECT_THROW(make_scene('x'), ConfigError);
  EXPECT_EQ(make_scene('f').id, 'f');
  EXPECT_EQ(make_scene('g').id, 'g');
}

// The hall's paths (scenes f and g, not from the paper) keep clear of its boxes, pillars and
// walls: horizontal rays from the path, 0.6 m above the floor (not for the multirotor, which
// flies over the low boxes) and at the body height, find nothing within 0.3 m. (The paper's
// scenes ride over ramps and up steps, which such rays hit.)
void expect_clear_of_objects(const Scene& s) {
  const ScenePath path(s.waypoints, s.world, s.rig);
  double closest_m = 1e9;
  for (TimeNs t = path.t_begin_ns(); t <= path.t_end_ns(); t += 250'000'000) {
    const Eigen::Vector3d p = path.at(t).T_w_b.translation();
    const double ground = s.world.terrain_height(p.x(), p.y());
    // A multirotor flies over the low boxes: only its own height counts.
    const bool flies = s.rig.kind == RigConfig::Kind::kMultirotor;
    for (const double z : {flies ? p.z() : ground + 0.6, p.z()}) {
      for (int k = 0; k < 16; ++k) {
        const double a = k * M_PI / 8;
        const Eigen::Vector3d o(p.x(), p.y(), z);
        RayHit hit;
        if (s.world.cast(o, {std::cos(a), std::sin(a), 0.0}, 0.5, 0.0, hit, false)) {
          closest_m = std::min(closest_m, (hit.point - o).norm());
        }
      }
    }
  }
  EXPECT_GT(closest_m, 0.3) << "scene " << s.id;
}

TEST(Scenes, HallPathKeepsClearOfItsObjects) {
  expect_clear_of_objects(make_scene('f'));
  expect_clear_of_objects(make_scene('g'));  // the flight weaves ±0.25 m about the same path
}

// The ideal IMU of the scene path integrates back to the ground truth.
TEST(ScenePath, IdealImuIntegratesBackToTheGroundTruth) {
  const Scene b = make_scene('b');
  const ScenePath p(b.waypoints, b.world, b.rig);
  ImuSimulatorConfig cfg;
  cfg.rate_hz = 1000.0;
  const TimeNs t_start = s_to_ns(2.0), t_stop = s_to_ns(12.0);
  Kinematics k = p.at(t_start);
  Eigen::Matrix3d R = k.T_w_b.rotation();
  Eigen::Vector3d pos = k.T_w_b.translation(), v = k.v_w;
  const Eigen::Vector3d g(0, 0, -cfg.gravity_mps2);
  const TimeNs step = 1'000'000;
  for (TimeNs t = t_start; t < t_stop; t += step) {
    // Midpoint rule on the ideal readings at t + ½Δt.
    const ImuSample m =
        ImuSimulator::ideal_sample(p.at(t + step / 2), t + step / 2, cfg.gravity_mps2);
    const double dt = ns_to_s(step);
    const Eigen::Matrix3d R_mid = R * so3_exp(0.5 * dt * m.gyro_radps);
    const Eigen::Vector3d a_w = R_mid * m.acc_mps2 + g;
    pos += v * dt + 0.5 * a_w * dt * dt;
    v += a_w * dt;
    R = R * so3_exp(dt * m.gyro_radps);
  }
  const Kinematics end = p.at(t_stop);
  EXPECT_LT((pos - end.T_w_b.translation()).norm(), 0.01);
  EXPECT_LT((v - end.v_w).norm(), 0.005);
  EXPECT_LT(so3_log(R.transpose() * end.T_w_b.rotation()).norm(), 1e-4);
}

}  // namespace
}  // namespace lpvimo
