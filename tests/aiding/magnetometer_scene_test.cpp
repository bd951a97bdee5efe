// The magnetometer gates along the five simulated scenes' paths (true attitude with a 1° error,
// as an estimator would have it): readings inside the disturbance zones (steel poles, reinforced
// pillars) are rejected, clean readings accepted. Per-gate counts are printed for docs/factors.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "lpvimo/aiding/magnetometer_gate.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/sim/scene_path.hpp"
#include "lpvimo/sim/scene_simulator.hpp"
#include "lpvimo/sim/scenes.hpp"
#include "mag_test_util.hpp"

namespace lpvimo {
namespace {

struct ZoneCounts {
  std::size_t n = 0, accepted = 0, norm = 0, dip = 0, heading = 0;
  double max_true_yaw_error_deg = 0.0;  // of the accepted readings, at the true attitude
  void add(const MagnetometerGateResult& r, double true_yaw_error_rad) {
    ++n;
    accepted += r.accepted() ? 1 : 0;
    if (r.accepted()) {
      max_true_yaw_error_deg =
          std::max(max_true_yaw_error_deg, std::abs(true_yaw_error_rad) * 180.0 / M_PI);
    }
    norm += r.norm_ok ? 0 : 1;
    dip += r.dip_ok ? 0 : 1;
    heading += r.heading_ok ? 0 : 1;
  }
};

class MagnetometerSceneGates : public ::testing::TestWithParam<char> {};

TEST_P(MagnetometerSceneGates, RejectInsideZonesAcceptOutside) {
  const Scene scene = make_scene(GetParam());
  const SimulationConfig sim = SimulationConfig::defaults();
  const SE3& T_b_m = sim.mag_mount.T_b_s;
  const MagnetometerModel model(test::calib_of(sim.mag_config, T_b_m));
  MagnetometerGate gate(model, MagnetometerGateConfig{});
  const ScenePath path(scene.waypoints, scene.world, scene.rig);
  std::mt19937_64 rng(40 + static_cast<unsigned>(GetParam()));
  std::normal_distribution<double> att_err(0.0, 1.0 * M_PI / 180.0);
  // Zones: |ΔB| > 1 µT is "inside"; strongly disturbed (> 8 µT) and clean (< 0.5 µT) bounded.
  ZoneCounts inside, outside, strong, clean;
  const TimeNs step_ns = static_cast<TimeNs>(1e9 / sim.mag_config.rate_hz);
  for (TimeNs t = path.t_begin_ns(); t <= path.t_end_ns(); t += step_ns) {
    const SE3 T_w_b = path.at(t).T_w_b;
    const SE3 T_w_m = T_w_b * T_b_m;
    const MagSample s = simulate_magnetometer(sim.mag_config, scene.world, T_w_m, t, rng);
    const Eigen::Matrix3d R_est =
        T_w_b.rotation() * so3_exp(Eigen::Vector3d(att_err(rng), att_err(rng), att_err(rng)));
    const Eigen::Vector3d B_b = model.calibrated_b(s.field_uT);
    const MagnetometerGateResult r = gate.evaluate(B_b, R_est);
    const double true_err = model.yaw_error(B_b, T_w_b.rotation());
    const double dB = scene.world.disturbance_uT(T_w_m.translation()).norm();
    (dB > 1.0 ? inside : outside).add(r, true_err);
    if (dB > 8.0) strong.add(r, true_err);
    if (dB < 0.5) clean.add(r, true_err);
  }
  std::printf(
      "scene %c: inside zones (|dB| > 1 uT) %zu readings, accepted %zu, rejected by norm "
      "%zu / dip %zu / heading %zu; outside %zu, accepted %zu, rejected by norm %zu / dip "
      "%zu / heading %zu; |dB| > 8 uT: %zu of %zu rejected; max heading error of accepted "
      "readings inside %.2f deg, outside %.2f deg\n",
      GetParam(), inside.n, inside.accepted, inside.norm, inside.dip, inside.heading, outside.n,
      outside.accepted, outside.norm, outside.dip, outside.heading, strong.n - strong.accepted,
      strong.n, inside.max_true_yaw_error_deg, outside.max_true_yaw_error_deg);
  ASSERT_GT(clean.n, 1000u);
  EXPECT_GE(clean.accepted, 0.99 * static_cast<double>(clean.n));
  EXPECT_LE(strong.accepted, 0.03 * static_cast<double>(strong.n));
}

INSTANTIATE_TEST_SUITE_P(Scenes, MagnetometerSceneGates,
                         ::testing::Values('a', 'b', 'c', 'd', 'e'));

}  // namespace
}  // namespace lpvimo
