#include "lpvimo/vision/velocity_from_tracks.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

// A camera looking along the direction of travel of a ground vehicle (camera z forward, y
// down), 16 frames at 5 Hz: the truth and the window's estimate, whose velocity is off by
// `dv_error` from the first frame on (p_est = p_true − dv_error·t + an offset).
struct Scenario {
  std::vector<SE3> truth, estimate;
  std::vector<double> t_s;
};

Scenario drive(bool curved, const Eigen::Vector3d& dv_error) {
  Scenario s;
  Eigen::Matrix3d R_b_c;
  R_b_c << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera z → body x, x → −body y, y → −body z
  const double speed_mps = 1.5, radius_m = 6.0;
  for (int k = 0; k < 16; ++k) {
    const double t = 0.2 * k;
    // On the arc the vehicle also speeds up: both make the velocity observable.
    const double arc_m = speed_mps * t + 0.2 * t * t;
    Eigen::Vector3d p(arc_m, 0.0, 1.0);
    double yaw = 0.0;
    if (curved) {
      yaw = arc_m / radius_m;
      p = Eigen::Vector3d(radius_m * std::sin(yaw), radius_m * (1.0 - std::cos(yaw)), 1.0);
    } else {
      p.x() = speed_mps * t;  // constant velocity on a straight line: the scale is not seen
    }
    const SE3 T_w_c(so3_exp(Eigen::Vector3d(0, 0, yaw)) * R_b_c, p);
    s.truth.push_back(T_w_c);
    s.estimate.emplace_back(T_w_c.quaternion(), p - dv_error * t + Eigen::Vector3d(0.3, -0.2, 0.1));
    s.t_s.push_back(t);
  }
  return s;
}

// Points in front of the path; each track is the run of frames that see it (at least 3).
std::vector<std::vector<TimedView>> tracks_of(const Scenario& s, double noise_rad,
                                              double outlier_fraction, std::mt19937& rng) {
  std::uniform_real_distribution<double> ux(3.0, 25.0), uy(-10.0, 14.0), uz(-0.5, 4.0);
  std::normal_distribution<double> noise(0.0, noise_rad);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<TimedView>> tracks;
  while (tracks.size() < 60) {
    const Eigen::Vector3d p_w(ux(rng), uy(rng), uz(rng));
    const bool outlier = unit(rng) < outlier_fraction;
    std::vector<TimedView> views;
    for (std::size_t k = 0; k < s.truth.size(); ++k) {
      const Eigen::Vector3d p_c = s.truth[k].inverse() * p_w;
      const Eigen::Vector2d xy = p_c.head<2>() / p_c.z();
      const bool seen = p_c.z() > 0.5 && xy.cwiseAbs().maxCoeff() < 0.7;
      if (!seen) {
        if (views.size() >= 3) break;
        views.clear();
        continue;
      }
      TimedView v{s.estimate[k], s.t_s[k], xy + Eigen::Vector2d(noise(rng), noise(rng))};
      // An outlier track slides along the image by 2-4 px per frame (a pattern that moves
      // with the view).
      if (outlier) v.xy.x() += 0.012 * static_cast<double>(views.size());
      views.push_back(v);
    }
    if (views.size() >= 3) tracks.push_back(views);
  }
  return tracks;
}

TEST(VelocityFromTracks, ResidualJacobiansMatchCentralDifferences) {
  const Scenario s = drive(true, Eigen::Vector3d(0.3, -0.2, 0.1));
  const TimedView anchor{s.estimate[2], s.t_s[2], Eigen::Vector2d(0.1, -0.05)};
  const TimedView view{s.estimate[9], s.t_s[9], Eigen::Vector2d(0.2, 0.03)};
  const Eigen::Vector3d dv(0.2, -0.4, 0.05);
  const Eigen::Vector3d landmark(0.11, -0.06, 0.12);  // m_x, m_y, ρ
  Eigen::Vector2d r;
  Eigen::Matrix<double, 2, 3> J_dv, J_l;
  ASSERT_TRUE(velocity_track_residual(anchor, view, dv, landmark, 0.1, &r, &J_dv, &J_l));
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(i);
    Eigen::Vector2d rp, rm;
    ASSERT_TRUE(
        velocity_track_residual(anchor, view, dv + d, landmark, 0.1, &rp, nullptr, nullptr));
    ASSERT_TRUE(
        velocity_track_residual(anchor, view, dv - d, landmark, 0.1, &rm, nullptr, nullptr));
    EXPECT_LT(((rp - rm) / (2 * h) - J_dv.col(i)).norm(), 1e-7 * (1.0 + J_dv.col(i).norm()));
    ASSERT_TRUE(
        velocity_track_residual(anchor, view, dv, landmark + d, 0.1, &rp, nullptr, nullptr));
    ASSERT_TRUE(
        velocity_track_residual(anchor, view, dv, landmark - d, 0.1, &rm, nullptr, nullptr));
    EXPECT_LT(((rp - rm) / (2 * h) - J_l.col(i)).norm(), 1e-6 * (1.0 + J_l.col(i).norm()));
  }
  // At the anchor itself the residual is m − x_a.
  ASSERT_TRUE(velocity_track_residual(anchor, anchor, dv, landmark, 0.1, &r, nullptr, nullptr));
  EXPECT_LT((r - (landmark.head<2>() - anchor.xy)).norm(), 1e-12);
  // A point behind the viewing camera is refused.
  const TimedView ahead{s.estimate[2], s.t_s[2], Eigen::Vector2d(0.0, 0.0)};
  const TimedView back{
      SE3(s.estimate[2].quaternion() * Eigen::Quaterniond(0, 0, 1, 0), s.estimate[2].translation()),
      s.t_s[2], Eigen::Vector2d(0.0, 0.0)};
  EXPECT_FALSE(velocity_track_residual(ahead, back, Eigen::Vector3d::Zero(),
                                       Eigen::Vector3d(0.0, 0.0, 0.2), 0.1, &r, nullptr, nullptr));
}

TEST(VelocityFromTracks, RecoversTheVelocityErrorOfACurvedDriveExactly) {
  const Eigen::Vector3d dv_true(0.4, -0.3, 0.1);
  std::mt19937 rng(1);
  const auto tracks = tracks_of(drive(true, dv_true), 0.0, 0.0, rng);
  const VelocityFromTracks v = velocity_from_tracks(tracks);
  ASSERT_TRUE(v.ok);
  EXPECT_EQ(v.tracks_dropped, 0);
  EXPECT_LT((v.dv_w - dv_true).norm(), 1e-6) << v.dv_w.transpose();
  EXPECT_LT(v.rms_rad, 1e-8);
  // The window's own velocity fits far worse: the likelihood ratio is large.
  EXPECT_GT(v.cost_at_zero, 1e-4);
  EXPECT_LT(v.cost, 1e-12);
}

// Without a velocity error the free fit gains only what its 3 extra unknowns buy from the
// noise: the likelihood ratio in σ² is about χ²(3), far below the check's min_chi2.
TEST(VelocityFromTracks, AWindowWithoutErrorHasASmallLikelihoodRatio) {
  const double sigma = 0.5 / 220.0;
  std::mt19937 rng(11);
  double sum = 0.0, largest = 0.0;
  const int kTrials = 10;
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto tracks = tracks_of(drive(true, Eigen::Vector3d::Zero()), sigma, 0.0, rng);
    const VelocityFromTracks v = velocity_from_tracks(tracks);
    ASSERT_TRUE(v.ok);
    const double chi2 = (v.cost_at_zero - v.cost) / (sigma * sigma);
    EXPECT_GT(chi2, -1e-6);  // the free fit is never worse
    sum += chi2;
    largest = std::max(largest, chi2);
  }
  std::printf("likelihood ratio: mean %.2f, largest %.2f sigma^2\n", sum / kTrials, largest);
  EXPECT_LT(sum / kTrials, 9.0);
  EXPECT_LT(largest, 25.0);
}

TEST(VelocityFromTracks, NoiseAndMovingPatternsGiveAnEstimateWithinItsCovariance) {
  // σ 0.5 px at f = 220 px, a sixth of the tracks sliding along the image.
  const Eigen::Vector3d dv_true(-0.5, 0.6, -0.15);
  const double sigma = 0.5 / 220.0;
  std::mt19937 rng(7);
  int runs = 0, within = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto tracks = tracks_of(drive(true, dv_true), sigma, 1.0 / 6.0, rng);
    const VelocityFromTracks v = velocity_from_tracks(tracks);
    ASSERT_TRUE(v.ok);
    ++runs;
    const Eigen::Vector3d e = v.dv_w - dv_true;
    const double mahalanobis2 = e.dot(v.information * e) / (sigma * sigma);
    if (mahalanobis2 < 11.3) ++within;  // χ²(3) at 99 %
    EXPECT_LT(e.norm(), 0.1) << "trial " << trial << ": " << v.dv_w.transpose();
    EXPECT_GE(v.tracks_dropped, 3) << "trial " << trial;
    EXPECT_LT(v.rms_rad, 2.0 * sigma);
  }
  std::printf("within the 99 %% ellipsoid: %d of %d\n", within, runs);
  EXPECT_GE(within, 16);
}

TEST(VelocityFromTracks, OnAStraightLineAtConstantSpeedOnlyTheScaleIsUnseen) {
  const Eigen::Vector3d dv_true(0.0, 0.3, -0.2);  // across the motion: observable
  std::mt19937 rng(3);
  const auto tracks = tracks_of(drive(false, dv_true), 0.0, 0.0, rng);
  const VelocityFromTracks v = velocity_from_tracks(tracks);
  ASSERT_TRUE(v.ok);
  // Every dv_true + (s − 1)·v_true fits (s > 0: the scene scaled by s); y and z are fixed.
  EXPECT_LT((v.dv_w - dv_true).tail<2>().norm(), 1e-4) << v.dv_w.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(v.information);
  // The weakest direction is the direction of travel (world x), far weaker than the others.
  EXPECT_GT(std::abs(eig.eigenvectors().col(0).x()), 0.99);
  EXPECT_LT(eig.eigenvalues()(0), 1e-6 * eig.eigenvalues()(1));
}

TEST(VelocityFromTracks, TooFewTracksOrBadInputSayWhy) {
  std::mt19937 rng(5);
  auto tracks = tracks_of(drive(true, Eigen::Vector3d::Zero()), 0.0, 0.0, rng);
  tracks.resize(5);
  EXPECT_FALSE(velocity_from_tracks(tracks).ok);
  // One-view tracks and tracks seen at one time only carry nothing.
  std::vector<std::vector<TimedView>> none{{tracks[0][0]}, {tracks[0][0], tracks[0][0]}};
  const VelocityFromTracks empty = velocity_from_tracks(none);
  EXPECT_FALSE(empty.ok);
  EXPECT_EQ(empty.tracks_used, 0);
  tracks[1][1].xy.x() = std::nan("");
  EXPECT_THROW(velocity_from_tracks(tracks), InputError);
  VelocityFromTracksConfig bad;
  bad.max_depth_m = 0.05;
  EXPECT_THROW(velocity_from_tracks({}, bad), InputError);
}

}  // namespace
}  // namespace lpvimo
