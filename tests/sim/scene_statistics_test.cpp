#include "scene_statistics.hpp"

#include <gtest/gtest.h>

namespace lpvimo {
namespace {

// 96 × 96 render: a strong gray square in the textured left half, a faint gray square (1 %
// contrast) and a DoP and an AoP square in the low-texture right half.
PolarizationRender two_region_render() {
  const int n = 96;
  PolarizationRender r;
  r.s0 = ImageF(n, n, 1, 100.0F);
  r.dop = ImageF(n, n, 1, 0.05F);
  r.aop = ImageF(n, n, 1, 0.0F);
  r.low_texture = ImageU8(n, n, 1, 0);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const bool right = x >= 48;
      const bool strong = x >= 12 && x < 28 && y >= 40 && y < 56;
      const bool inner = x >= 64 && x < 80 && y >= 40 && y < 56;
      if (right) r.low_texture.at(x, y) = 255;
      if (strong) r.s0.at(x, y) = 200.0F;
      if (inner) {
        r.s0.at(x, y) = 101.0F;
        r.dop.at(x, y) = 0.15F;
        r.aop.at(x, y) = 0.6F;
      }
    }
  }
  return r;
}

TEST(SceneStatistics, MaskedSelectionRescalesToTheRegionWholeFrameSelectionDoesNot) {
  SceneStatistics s;
  s.add_render(two_region_render());
  ASSERT_EQ(s.frames, 1u);
  // Inside the low-texture region the faint gray square is the strongest structure: its
  // corners pass quality 0.9 relative to the region's own maximum...
  EXPECT_GE(s.corners_gray, 1u);
  // ...but not relative to the frame's, whose strongest corners lie on the textured square.
  EXPECT_EQ(s.frame_corners_gray, 0u);
  // The polarization squares exist only in the low-texture region: both selections find them.
  EXPECT_GE(s.corners_dop, 1u);
  EXPECT_EQ(s.frame_corners_dop, s.corners_dop);
  EXPECT_GE(s.corners_aop, 1u);
  EXPECT_EQ(s.frame_corners_aop, s.corners_aop);
  EXPECT_NEAR(s.low_texture_pixel_share, 0.5, 1e-9);
}

TEST(SceneStatistics, FramesWithoutLowTextureAddNoCorners) {
  PolarizationRender r = two_region_render();
  r.low_texture = ImageU8(r.s0.width, r.s0.height, 1, 0);
  SceneStatistics s;
  s.add_render(r);
  EXPECT_EQ(s.frames, 1u);
  EXPECT_EQ(s.corners_gray + s.corners_dop + s.corners_aop, 0u);
  EXPECT_EQ(s.frame_corners_gray + s.frame_corners_dop + s.frame_corners_aop, 0u);
}

}  // namespace
}  // namespace lpvimo
