// Internal: the images the front end detects and tracks on, built from gray / DoP / AoP.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "lpvimo/vision/feature_tracker.hpp"

namespace lpvimo::vision_detail {

/// One frame's channel images (CV_8U, all the camera's size) and detection masks.
struct ChannelImages {
  std::array<cv::Mat, kFeatureChannelCount> image;
  std::array<cv::Mat, kFeatureChannelCount> detect_mask;  ///< empty = everywhere
  /// What KLT follows a channel's features on: the channel itself, or for DoP / AoP with
  /// klt_with_gray the 2-channel (gray, channel) image (Lucas-Kanade sums the two channels'
  /// gradient products and differences, so either channel's structure counts).
  std::array<cv::Mat, kFeatureChannelCount> klt_image;
  std::array<bool, kFeatureChannelCount> enabled{};
};

/// Builds the channels the configuration enables. AoP is circular (g = 0 and g = 255 are both
/// θ = ∓π/2), so corners are not taken on it directly: with φ = 2θ + π = g·2π/255 the two
/// images 127.5·(1 + cos φ) and 127.5·(1 + sin φ) are continuous across the wrap and together
/// keep every AoP edge. With aop_dop_gain > 0 both are weighted about mid-gray by
/// min(1, gain·DoP). They are masked to DoP ≥ aop_min_dop, where AoP is not noise.
ChannelImages make_channels(const FeatureImages& images, const FeatureTrackerConfig& config,
                            cv::CLAHE* clahe);

}  // namespace lpvimo::vision_detail
