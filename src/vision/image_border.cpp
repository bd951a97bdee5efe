#include "image_border.hpp"

namespace lpvimo::vision_detail {

bool inside_border(const cv::Point2f& p, int width, int height, int border_px) {
  const float b = static_cast<float>(border_px);
  if (!(p.x >= b && p.y >= b && p.x < width - b && p.y < height - b)) return false;
  // For b ≥ 1, x < W − b ≤ W − 1 rounds to at most W − 1 and x ≥ b to at least b, so the pixel
  // is in the image. For b = 0, x ∈ [W − 0.5, W) rounds to W (x = W − 0.5 when W is even, half
  // to even): the rounded pixel is checked itself.
  const cv::Point px = pixel_of(p);
  return px.x >= 0 && px.y >= 0 && px.x < width && px.y < height;
}

}  // namespace lpvimo::vision_detail
