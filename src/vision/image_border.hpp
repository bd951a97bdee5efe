// Internal: whether a sub-pixel feature position is far enough inside the image, and the pixel
// the tracker's masks and circles address for it.
#pragma once

#include <opencv2/core.hpp>

namespace lpvimo::vision_detail {

/// The pixel of a sub-pixel position: (cvRound(x), cvRound(y)), rounded half to even as
/// cv::circle and cv::Mat::at with the tracker's masks see it.
inline cv::Point pixel_of(const cv::Point2f& p) { return {cvRound(p.x), cvRound(p.y)}; }

/// True when p is at least border_px (≥ 0) from each edge of a width × height image,
/// border_px ≤ x < width − border_px (likewise y), and pixel_of(p) is a pixel of the image.
bool inside_border(const cv::Point2f& p, int width, int height, int border_px);

}  // namespace lpvimo::vision_detail
