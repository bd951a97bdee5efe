// The real HDL-32E pair in ../shared/data/lidar: 20 guesses about the reference transform.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "lpvimo/core/so3.hpp"
#include "lpvimo/lidar/cloud_alignment.hpp"
#include "lpvimo/lidar/cloud_io.hpp"
#include "test_data.hpp"

namespace lpvimo {
namespace {

Eigen::Matrix4d read_matrix(const std::string& path) {
  std::ifstream in(path);
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) in >> m(i / 4, i % 4);
  EXPECT_TRUE(in.good() || in.eof()) << path;
  return m;
}

TEST(RealScans, LoadsThePlyPairWithItsMissedReturns) {
  LPVIMO_REQUIRE_DATA(dir, "lidar");
  const LidarScan source = load_point_cloud(dir + "/source.ply");
  EXPECT_EQ(source.points.size(), 69792u);
  EXPECT_FALSE(source.has_ring);
  EXPECT_FALSE(source.has_time);
  ScanHealth health;
  preprocess_scan(source, pairwise_alignment_defaults().preprocess, &health);
  EXPECT_GT(health.dropped_origin, 4000u);
  EXPECT_EQ(health.kept_points + health.dropped_origin + health.dropped_nonfinite +
                health.dropped_range + health.dropped_bad_ring,
            health.input_points);
  EXPECT_TRUE(health.ring_from_elevation);
  EXPECT_TRUE(health.time_missing);
  EXPECT_EQ(health.warnings.size(), 2u + (health.dropped_bad_ring > 0 ? 1u : 0u));
}

TEST(RealScans, TwentyPerturbedGuessesLandOnTheReference) {
  LPVIMO_REQUIRE_DATA(dir, "lidar");
  const CloudAlignmentConfig config = pairwise_alignment_defaults();
  const AlignmentTarget target(load_point_cloud(dir + "/target.ply"), config);
  const ScanFeatures source =
      prepare_alignment_source(load_point_cloud(dir + "/source.ply"), config);
  const SE3 T_ref = SE3::from_matrix(read_matrix(dir + "/T_target_source.txt"));
  std::mt19937 rng(20240321);
  std::uniform_real_distribution<double> dt(-0.5, 0.5), da(-10.0 * M_PI / 180, 10.0 * M_PI / 180);
  int landed = 0;
  for (int k = 0; k < 20; ++k) {
    const SE3 perturbation(rotation_from_rpy(da(rng), da(rng), da(rng)),
                           Eigen::Vector3d(dt(rng), dt(rng), dt(rng)));
    const SE3 guess = SE3(T_ref.rotation() * perturbation.rotation(),
                          T_ref.translation() + perturbation.translation());
    const RegistrationResult r = align_clouds(source, target, guess, config);
    const SE3 err = T_ref.inverse() * r.T_m_l;
    const double dp_m = (r.T_m_l.translation() - T_ref.translation()).norm();
    const double dth_deg = quat_log(err.quaternion()).norm() * 180.0 / M_PI;
    const bool ok = r.ok() && dp_m < 0.05 && dth_deg < 1.0;
    landed += ok ? 1 : 0;
    if (ok) {
      EXPECT_LT(r.fitness_rms_m, 0.06);
      EXPECT_EQ(r.degeneracy.num_degenerate, 0);
    }
    RecordProperty("guess_" + std::to_string(k),
                   std::to_string(dp_m) + " m " + std::to_string(dth_deg) + " deg");
    std::cout << "guess " << k << ": " << to_string(r.status) << ", " << dp_m << " m, " << dth_deg
              << " deg, fitness " << r.fitness_rms_m << " m, " << r.iterations << " iterations\n";
  }
  EXPECT_GE(landed, 19);
}

}  // namespace
}  // namespace lpvimo
