// Internal: outlier rejection of frame-to-frame tracks by the epipolar constraint.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace lpvimo::vision_detail {

/// Below this many correspondences cv::findFundamentalMat runs LMedS instead of RANSAC.
constexpr std::size_t kOpenCvRansacMinPoints = 15;

/// Inlier mask (1 = inlier) of the correspondences a[i] ↔ b[i] (pixels of one pinhole camera)
/// under a fundamental matrix found by RANSAC: a point is an inlier when its distance to the
/// epipolar line is ≤ threshold_px in both images. Empty when no model was found (fewer than 8
/// points or a degenerate set).
///
/// cv::findFundamentalMat silently switches to LMedS below 15 points and then ignores the
/// threshold: its mask keeps the points within 2.5 robust standard deviations of the least
/// median, a bound that collapses on accurate tracks, so that only the 7 points of the minimal
/// sample are kept (a third of 8-14 correct tracks are thrown away each frame). There the
/// LMedS model is refined by least squares over the points near it and the inliers are
/// classified here with threshold_px. (With 8-9 points there is hardly any redundancy: an
/// outlier can only be found when it is far off.)
std::vector<std::uint8_t> epipolar_inliers(const std::vector<cv::Point2f>& a,
                                           const std::vector<cv::Point2f>& b, double threshold_px,
                                           double confidence);

}  // namespace lpvimo::vision_detail
