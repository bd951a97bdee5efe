#include "lpvimo/vision/shi_tomasi.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>

#include "lpvimo/adapters/opencv_image.hpp"
#include "lpvimo/core/error.hpp"

namespace lpvimo {
namespace {

// Smoothed random blobs: many corners of unequal strength.
ImageF blob_image(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0F, 255.0F);
  cv::Mat m(h, w, CV_32F);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) m.at<float>(y, x) = u(rng);
  }
  cv::GaussianBlur(m, m, cv::Size(0, 0), 2.5);
  return adapters::from_cv_mat<float>(m);
}

TEST(ShiTomasi, SelectionMatchesGoodFeaturesToTrack) {
  for (unsigned seed : {1U, 2U, 3U}) {
    const ImageF img = blob_image(160, 120, seed);
    for (double quality : {0.01, 0.3, 0.9}) {
      ShiTomasiOptions o;
      o.quality_level = quality;
      o.min_distance_px = 5.0;
      o.max_corners = 200;
      const auto ours = select_shi_tomasi_corners(shi_tomasi_response(img, 3), nullptr, o);
      std::vector<cv::Point2f> cv_corners;
      cv::goodFeaturesToTrack(adapters::as_cv_mat(img), cv_corners, o.max_corners, quality, 5.0,
                              cv::noArray(), 3);
      ASSERT_GT(cv_corners.size(), 0U);
      // Same set up to ties between equal responses: at most one corner of difference.
      EXPECT_NEAR(static_cast<double>(ours.size()), static_cast<double>(cv_corners.size()), 1.0)
          << "seed " << seed << " quality " << quality;
      int matched = 0;
      for (const auto& c : cv_corners) {
        for (const auto& p : ours) {
          if (std::abs(p.x - c.x) < 0.5F && std::abs(p.y - c.y) < 0.5F) {
            ++matched;
            break;
          }
        }
      }
      EXPECT_GE(matched, static_cast<int>(cv_corners.size()) - 1);
    }
  }
}

TEST(ShiTomasi, MaskAndMinimumDistanceAreHonoured) {
  const ImageF img = blob_image(160, 120, 4);
  ImageU8 mask(160, 120, 1, 0);
  for (int y = 0; y < 120; ++y) {
    for (int x = 80; x < 160; ++x) mask.at(x, y) = 255;
  }
  ShiTomasiOptions o;
  o.min_distance_px = 12.0;
  const auto corners = select_shi_tomasi_corners(shi_tomasi_response(img, 3), &mask, o);
  ASSERT_GT(corners.size(), 5U);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    EXPECT_GE(corners[i].x, 80.0F);
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE(std::hypot(corners[i].x - corners[j].x, corners[i].y - corners[j].y), 12.0);
    }
  }
}

// An angle field with period π: a bump on a V-shaped ramp that crosses the wrap ±π/2 along a
// bent line, as the floor's AoP does in the eq. 5 image; the bend of the wrap line is a corner of
// the wrapped image (a jump of π) far stronger than the bump.
TEST(ShiTomasi, CircularResponseIgnoresTheWrapAndKeepsTheCorners) {
  const int w = 120, h = 100;
  ImageF wrapped(w, h), unwrapped(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      // A bump at (60, 50) (peak 1.47 rad, below the wrap); the wrap line runs from (72, 0) to its
      // bend at (89, 50) to (72, 99).
      const double bump =
          0.25 * std::exp(-((x - 60.0) * (x - 60.0) + (y - 50.0) * (y - 50.0)) / 30.0);
      const double a = 0.5 + 0.012 * x + 0.004 * std::abs(y - 50.0) + bump;
      unwrapped.at(x, y) = static_cast<float>(a);
      wrapped.at(x, y) = static_cast<float>(std::remainder(a, M_PI));  // into [−π/2, π/2]
    }
  }
  const ImageF plain_wrapped = shi_tomasi_response(wrapped, 3);
  const ImageF circular = shi_tomasi_response_circular(wrapped, M_PI, 3);
  const ImageF plain_smooth = shi_tomasi_response(unwrapped, 3);
  // Away from the wrap the circular tensor is the plain one of the unwrapped angle (up to the
  // finite-difference error of the Sobel gradient on cos and sin: O(Δφ²) relative, ≈ 0.4 % here).
  for (int y = 40; y < 60; ++y) {
    for (int x = 5; x < 80; ++x) {
      ASSERT_NEAR(circular.at(x, y), plain_smooth.at(x, y), 1e-7 + 1e-2 * plain_smooth.at(x, y));
    }
  }
  ShiTomasiOptions o;
  o.quality_level = 0.5;
  auto near_bump = [](const std::vector<PixelCorner>& cs) {
    int k = 0;
    for (const auto& c : cs) k += std::hypot(c.x - 60.0, c.y - 50.0) < 10.0 ? 1 : 0;
    return k;
  };
  // On the wrapped image the plain tensor finds the wrap line only, the circular one the bump.
  const auto plain_corners = select_shi_tomasi_corners(plain_wrapped, nullptr, o);
  const auto circular_corners = select_shi_tomasi_corners(circular, nullptr, o);
  EXPECT_EQ(near_bump(plain_corners), 0);
  EXPECT_GE(near_bump(circular_corners), 1);
  EXPECT_EQ(near_bump(circular_corners), static_cast<int>(circular_corners.size()));
}

TEST(ShiTomasi, BadInputIsRejected) {
  const ImageF img = blob_image(40, 30, 5);
  EXPECT_THROW(shi_tomasi_response(ImageF(), 3), InputError);
  EXPECT_THROW(shi_tomasi_response(img, 4), InputError);
  EXPECT_THROW(shi_tomasi_response_circular(img, 0.0, 3), InputError);
  ImageF with_nan = img;
  with_nan.at(7, 9) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(shi_tomasi_response(with_nan, 3), InputError);
  EXPECT_THROW(shi_tomasi_response_circular(with_nan, M_PI, 3), InputError);
  ImageU8 small_mask(20, 30);
  EXPECT_THROW(select_shi_tomasi_corners(img, &small_mask, ShiTomasiOptions{}), InputError);
  ShiTomasiOptions bad;
  bad.quality_level = 0.0;
  EXPECT_THROW(select_shi_tomasi_corners(img, nullptr, bad), InputError);
}

}  // namespace
}  // namespace lpvimo
