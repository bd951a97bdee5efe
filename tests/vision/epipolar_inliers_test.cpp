#include "epipolar_inliers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace lpvimo::vision_detail {
namespace {

// n correspondences of random points 2-10 m in front of a camera (focal 460 px, centre
// (153, 128)) that moves 0.12 m forward and turns 0.01 rad; pixel noise noise_px in both images.
void correspondences(int n, double noise_px, unsigned seed, std::vector<cv::Point2f>& a,
                     std::vector<cv::Point2f>& b) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, noise_px);
  a.clear();
  b.clear();
  const double c = std::cos(0.01), s = std::sin(0.01);
  for (int i = 0; i < n; ++i) {
    const double x = 3 * u(rng), y = 1 + 0.5 * u(rng), z = 6 + 4 * u(rng);
    const double x2 = c * x - s * (z - 0.12), z2 = s * x + c * (z - 0.12);
    a.emplace_back(460 * x / z + 153 + g(rng), 460 * y / z + 128 + g(rng));
    b.emplace_back(460 * x2 / z2 + 153 + g(rng), 460 * y / z2 + 128 + g(rng));
  }
}

int count(const std::vector<std::uint8_t>& m) {
  int k = 0;
  for (std::uint8_t v : m) k += v ? 1 : 0;
  return k;
}

TEST(EpipolarInliers, KeepsAccurateTracksWhateverTheirNumber) {
  // OpenCV's own mask keeps only 7 of 8-14 correct tracks (LMedS below 15 points): 58-88 %.
  std::vector<cv::Point2f> a, b;
  for (int n : {8, 9, 10, 12, 14, 15, 20, 40}) {
    int kept = 0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
      correspondences(n, 0.05, seed, a, b);
      const auto m = epipolar_inliers(a, b, 1.0, 0.99);
      ASSERT_EQ(m.size(), a.size());
      kept += count(m);
    }
    EXPECT_GE(kept, 0.95 * 20 * n) << n << " points";
  }
}

TEST(EpipolarInliers, RejectsGrossOutliers) {
  // One outlier in ten, 20 px across the epipolar lines (which run through the image centre for
  // this motion). The 0.12 m baseline leaves the models loose: OpenCV's RANSAC itself rejects
  // 60 % of such outliers among 20 points and 99 % among 40; below 15 points (this file's path)
  // we ask for 60 % with 12.
  std::vector<cv::Point2f> a, b;
  for (int n : {12, 40}) {
    const int outliers = n / 10;
    int kept = 0, rejected = 0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
      correspondences(n, 0.05, seed, a, b);
      for (int i = 0; i < outliers; ++i) {
        cv::Point2f& p = b[static_cast<std::size_t>(i)];
        const cv::Point2f r = p - cv::Point2f(153, 128);
        p += cv::Point2f(-r.y, r.x) * (20.0f / std::hypot(r.x, r.y));
      }
      const auto m = epipolar_inliers(a, b, 1.0, 0.99);
      ASSERT_EQ(m.size(), a.size());
      for (int i = 0; i < n; ++i) {
        if (i < outliers) {
          rejected += m[static_cast<std::size_t>(i)] ? 0 : 1;
        } else {
          kept += m[static_cast<std::size_t>(i)] ? 1 : 0;
        }
      }
    }
    EXPECT_GE(rejected, (n < 15 ? 0.6 : 0.9) * 20 * outliers) << n << " points";
    EXPECT_GE(kept, (n < 15 ? 0.75 : 0.95) * 20 * (n - outliers)) << n << " points";
  }
}

TEST(EpipolarInliers, NoModelBelowEightPoints) {
  std::vector<cv::Point2f> a, b;
  correspondences(7, 0.0, 1, a, b);
  EXPECT_TRUE(epipolar_inliers(a, b, 1.0, 0.99).empty());
}

}  // namespace
}  // namespace lpvimo::vision_detail
