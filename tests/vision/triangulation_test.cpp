#include "lpvimo/vision/triangulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

// Cameras (z forward) along a 1 m baseline in x, looking along world +y with a slight yaw each.
std::vector<SE3> camera_row(int n, double baseline_m) {
  Eigen::Matrix3d R_w_c0;
  R_w_c0 << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // camera x → world x, z → world y, y → world −z
  std::vector<SE3> cams;
  for (int k = 0; k < n; ++k) {
    const double s = n > 1 ? static_cast<double>(k) / (n - 1) : 0.0;
    cams.emplace_back(so3_exp(Eigen::Vector3d(0, 0, 0.05 * (s - 0.5))) * R_w_c0,
                      Eigen::Vector3d(baseline_m * s, 0.0, 1.5));
  }
  return cams;
}

std::vector<BearingView> views_of(const Eigen::Vector3d& p_w, const std::vector<SE3>& cams) {
  std::vector<BearingView> views;
  for (const SE3& T_w_c : cams) {
    const Eigen::Vector3d p_c = T_w_c.inverse() * p_w;
    views.push_back({T_w_c, p_c.head<2>() / p_c.z()});
  }
  return views;
}

TEST(Triangulation, RecoversAPointExactlyFromNoiseFreeViews) {
  const Eigen::Vector3d p_w(0.7, 8.0, 2.1);
  const std::vector<SE3> cams = camera_row(4, 1.0);
  const Triangulation t = triangulate(views_of(p_w, cams));
  ASSERT_TRUE(t.ok()) << to_string(t.status);
  EXPECT_LT((t.p_w - p_w).norm(), 1e-9);
  EXPECT_NEAR(t.anchor_depth_m, (cams[0].inverse() * p_w).z(), 1e-9);
  EXPECT_LT(t.max_error_rad, 1e-10);
  // Parallax at the point between the first and the last centre, 1 m apart, 8 m away.
  EXPECT_NEAR(t.parallax_rad, std::atan2(1.0 - 0.7, 8.0) + std::atan2(0.7, 8.0), 0.02);
}

TEST(Triangulation, NoisyViewsGiveTheDepthToTheExpectedPrecision) {
  // σ = 1 px at f = 300 px, 6 views spread evenly over 3 m, the point 10 m ahead. To first
  // order the rays' angles are θ_k ≈ (x − c_k)/d, so with the lateral position x unknown the
  // depth's information is n·var(c)/(d⁴σ²): σ_d = d²·σ/(√n·std(c)) = 100·(1/300)/(√6·1.025)
  // = 0.133 m.
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0 / 300.0);
  const std::vector<SE3> cams = camera_row(6, 3.0);
  double sum_sq = 0.0;
  const int kTrials = 200;
  int ok = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Vector3d p_w(1.5, 10.0, 1.0);
    std::vector<BearingView> views = views_of(p_w, cams);
    for (BearingView& v : views) v.xy += Eigen::Vector2d(noise(rng), noise(rng));
    TriangulationConfig config;
    config.max_error_rad = 0.02;
    const Triangulation t = triangulate(views, config);
    if (!t.ok()) continue;
    ++ok;
    sum_sq += std::pow(t.anchor_depth_m - (cams[0].inverse() * p_w).z(), 2);
  }
  EXPECT_EQ(ok, kTrials);
  const double rms = std::sqrt(sum_sq / ok);
  const double predicted = 100.0 * (1.0 / 300.0) / (std::sqrt(6.0) * 1.0247);
  EXPECT_NEAR(rms / predicted, 1.0, 0.2);  // 200 trials: the rms is good to about 5 %
}

TEST(Triangulation, EachGeometricFailureHasItsStatus) {
  const Eigen::Vector3d p_w(0.5, 6.0, 1.8);
  // A pure rotation: all rays from one centre.
  std::vector<SE3> rotating = camera_row(3, 0.0);
  const Triangulation rot = triangulate(views_of(p_w, rotating));
  EXPECT_TRUE(rot.status == TriangulationStatus::kLowParallax ||
              rot.status == TriangulationStatus::kDegenerate)
      << to_string(rot.status);

  // A baseline of 2 cm at 6 m: 3.3 mrad of parallax, below the default 10 mrad.
  EXPECT_EQ(triangulate(views_of(p_w, camera_row(3, 0.02))).status,
            TriangulationStatus::kLowParallax);

  // A point 300 m away triangulates, but beyond max_depth_m.
  EXPECT_EQ(triangulate(views_of(Eigen::Vector3d(0.5, 300.0, 1.8), camera_row(3, 10.0))).status,
            TriangulationStatus::kTooFar);

  // One view's observation 0.05 rad off: the point no longer fits every ray.
  std::vector<BearingView> outlier = views_of(p_w, camera_row(4, 1.0));
  outlier[2].xy.x() += 0.05;
  EXPECT_EQ(triangulate(outlier).status, TriangulationStatus::kLargeError);

  // Rays that meet behind the cameras.
  std::vector<BearingView> behind = views_of(Eigen::Vector3d(0.5, -6.0, 1.8), camera_row(3, 1.0));
  EXPECT_EQ(triangulate(behind).status, TriangulationStatus::kBehindCamera);

  EXPECT_EQ(triangulate(views_of(p_w, camera_row(1, 0.0))).status,
            TriangulationStatus::kTooFewViews);
  EXPECT_EQ(triangulate({}).status, TriangulationStatus::kTooFewViews);
}

TEST(Triangulation, RefusesNonFiniteInputAndBadConfig) {
  std::vector<BearingView> views = views_of(Eigen::Vector3d(0.5, 6.0, 1.8), camera_row(3, 1.0));
  TriangulationConfig bad;
  bad.min_depth_m = 0.0;
  EXPECT_THROW(triangulate(views, bad), InputError);
  views[1].xy.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(triangulate(views), InputError);
}

}  // namespace
}  // namespace lpvimo
