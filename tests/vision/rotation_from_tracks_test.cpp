// The rotation error lpvimo_track reads from a frame's tracks
// (examples/lpvimo_track/rotation_from_tracks.hpp).
#include "rotation_from_tracks.hpp"

#include <gtest/gtest.h>

#include <random>

#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

// Points 3–12 m ahead seen from two cameras (X1 = R·X2 + t) 10 cm apart along the view; the
// second view is rendered with the rotation Exp(δ)·R, so its tracks imply δ. Without noise the
// fit returns δ (to its linearization); with 0.3 px of noise a single frame's fit scatters by
// several 10⁻⁴ rad, and what lpvimo_track reports, the mean over many frames, must keep δ with
// a tenth of the tracks gross outliers, which the later passes leave out.
TEST(RotationFromTracks, RecoversTheRotationErrorOfTheTracks) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), depth(3.0, 12.0);
  const SE3 T_c1_c2(Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0.01, -0.05, 0.02))),
                    Eigen::Vector3d(0.01, 0.005, 0.1));  // forward, as a VIO moves
  const Eigen::Vector3d delta_true(0.002, -0.003, 0.0015);
  // The tracks' second view: camera 2 turned so that R' = Exp(δ)·R maps it into camera 1.
  const Eigen::Matrix3d R_wrong = so3_exp(delta_true) * T_c1_c2.rotation();
  std::vector<Eigen::Vector2d> x1, x2;
  const auto make_tracks = [&](double noise_px, bool outliers) {
    std::normal_distribution<double> noise(0.0, noise_px / 220.0);  // f = 220 px
    x1.clear();
    x2.clear();
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d X1 = Eigen::Vector3d(u(rng), 0.7 * u(rng), 1.0) * depth(rng);
      const Eigen::Vector3d X2 = R_wrong.transpose() * (X1 - T_c1_c2.translation());
      x1.emplace_back(X1.x() / X1.z(), X1.y() / X1.z());
      Eigen::Vector2d b(X2.x() / X2.z(), X2.y() / X2.z());
      if (noise_px > 0.0) b += Eigen::Vector2d(noise(rng), noise(rng));
      if (outliers && i % 10 == 0) b += Eigen::Vector2d(0.03, -0.02);  // ≈ 8 px off
      x2.push_back(b);
    }
  };
  make_tracks(0.0, false);
  const auto exact = lpvimo_track::rotation_error_from_tracks(T_c1_c2, x1, x2, 2.0 / 220.0);
  ASSERT_TRUE(exact.has_value());
  EXPECT_LT((*exact - delta_true).norm(), 3e-5) << exact->transpose();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  constexpr int kFrames = 100;
  for (int k = 0; k < kFrames; ++k) {
    make_tracks(0.3, true);
    const auto d = lpvimo_track::rotation_error_from_tracks(T_c1_c2, x1, x2, 2.0 / 220.0);
    ASSERT_TRUE(d.has_value());
    mean += *d / kFrames;
  }
  // The outliers whose offset runs along their epipolar line stay within the trim and pull a
  // little (measured 1.6·10⁻⁴ rad without noise): a tenth of |δ|.
  EXPECT_LT((mean - delta_true).norm(), 4e-4) << mean.transpose();
  // The true rotation's tracks give no error.
  std::vector<Eigen::Vector2d> y2;
  for (std::size_t i = 0; i < x1.size(); ++i) {
    const Eigen::Vector3d X1(x1[i].x() * 5.0, x1[i].y() * 5.0, 5.0);
    const Eigen::Vector3d X2 = T_c1_c2.rotation().transpose() * (X1 - T_c1_c2.translation());
    y2.emplace_back(X2.x() / X2.z(), X2.y() / X2.z());
  }
  const auto none = lpvimo_track::rotation_error_from_tracks(T_c1_c2, x1, y2, 2.0 / 220.0);
  ASSERT_TRUE(none.has_value());
  EXPECT_LT(none->norm(), 1e-9);
  // Too few tracks, or no baseline: nothing.
  EXPECT_FALSE(lpvimo_track::rotation_error_from_tracks(T_c1_c2, {x1.begin(), x1.begin() + 5},
                                                        {x2.begin(), x2.begin() + 5}, 1.0));
  EXPECT_FALSE(lpvimo_track::rotation_error_from_tracks(SE3(), x1, x2, 1.0));
}

}  // namespace
}  // namespace lpvimo
