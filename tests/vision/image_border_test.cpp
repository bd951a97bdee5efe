#include "image_border.hpp"

#include <gtest/gtest.h>

namespace lpvimo::vision_detail {
namespace {

TEST(ImageBorder, AcceptedPositionsRoundToAPixelOfTheImageForEveryBorder) {
  // The tracker reads its spacing mask at pixel_of(p) of every accepted position. With
  // border_px = 0 a KLT result x ∈ [W − 0.5, W) satisfies x < W − 0 but rounds to column W, one
  // past the last (at x = W − 0.5 too when W is even: half to even). Positions every 1/64 px from
  // −1 to W + 1 (exact in float) on an even and an odd size.
  for (const cv::Size size : {cv::Size(64, 48), cv::Size(65, 47)}) {
    const cv::Rect image(0, 0, size.width, size.height);
    for (const int border : {0, 1, 2, 5}) {
      int accepted = 0;
      for (int i = -64; i <= 64 * (size.width + 1); ++i) {
        for (const float y : {0.f, 10.f, static_cast<float>(size.height) - 0.5f}) {
          const cv::Point2f p(i / 64.f, y);
          if (!inside_border(p, size.width, size.height, border)) continue;
          ++accepted;
          EXPECT_TRUE(image.contains(pixel_of(p)))
              << "border " << border << ", " << size << ": (" << p.x << ", " << p.y
              << ") rounds to " << pixel_of(p);
        }
      }
      EXPECT_GT(accepted, 0);
    }
    // Transposed: rows.
    for (int i = -64; i <= 64 * (size.height + 1); ++i) {
      const cv::Point2f p(10.f, i / 64.f);
      if (inside_border(p, size.width, size.height, 0)) {
        EXPECT_TRUE(image.contains(pixel_of(p))) << size << ": (" << p.x << ", " << p.y << ")";
      }
    }
  }
}

TEST(ImageBorder, TheBorderIsMeasuredFromTheSubPixelPosition) {
  // border_px ≥ 1: b ≤ x < W − b, as before (x < W − 1 rounds to at most W − 1 anyway).
  EXPECT_TRUE(inside_border({1.f, 1.f}, 64, 48, 1));
  EXPECT_FALSE(inside_border({0.99f, 10.f}, 64, 48, 1));
  EXPECT_TRUE(inside_border({62.99f, 46.99f}, 64, 48, 1));
  EXPECT_FALSE(inside_border({63.f, 10.f}, 64, 48, 1));
  EXPECT_FALSE(inside_border({10.f, 47.f}, 64, 48, 1));
  // border_px = 0: the whole image up to the last pixel's centre + half a pixel, exclusive.
  EXPECT_TRUE(inside_border({0.f, 0.f}, 64, 48, 0));
  EXPECT_FALSE(inside_border({-0.01f, 0.f}, 64, 48, 0));
  EXPECT_TRUE(inside_border({63.49f, 47.49f}, 64, 48, 0));
  EXPECT_FALSE(inside_border({63.5f, 10.f}, 64, 48, 0));
  EXPECT_FALSE(inside_border({63.75f, 10.f}, 64, 48, 0));
  EXPECT_FALSE(inside_border({10.f, 47.5f}, 64, 48, 0));
  EXPECT_TRUE(inside_border({64.5f, 10.f}, 65, 48, 0));  // odd width: 64.5 rounds to 64
}

}  // namespace
}  // namespace lpvimo::vision_detail
