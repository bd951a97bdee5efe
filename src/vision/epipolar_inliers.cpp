#include "epipolar_inliers.hpp"

#include <algorithm>
#include <opencv2/calib3d.hpp>

namespace lpvimo::vision_detail {

namespace {
// Squared distances of each pair to its epipolar lines, the larger of l₂ = F·a in image 2 and
// l₁ = Fᵀ·b in image 1 (OpenCV's RANSAC error for F).
std::vector<double> squared_epipolar_distances(const cv::Mat& F, const std::vector<cv::Point2f>& a,
                                               const std::vector<cv::Point2f>& b) {
  cv::Matx33d f;
  F.convertTo(cv::Mat(3, 3, CV_64F, f.val), CV_64F);
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const cv::Vec3d pa(a[i].x, a[i].y, 1.0), pb(b[i].x, b[i].y, 1.0);
    const cv::Vec3d l2 = f * pa, l1 = f.t() * pb;
    const double r = pb.dot(l2);  // = pa·l1
    d[i] = std::max(r * r / std::max(1e-30, l2[0] * l2[0] + l2[1] * l2[1]),
                    r * r / std::max(1e-30, l1[0] * l1[0] + l1[1] * l1[1]));
  }
  return d;
}
}  // namespace

std::vector<std::uint8_t> epipolar_inliers(const std::vector<cv::Point2f>& a,
                                           const std::vector<cv::Point2f>& b, double threshold_px,
                                           double confidence) {
  if (a.size() != b.size() || a.size() < 8) return {};
  std::vector<std::uint8_t> mask;
  const cv::Mat F = cv::findFundamentalMat(a, b, cv::FM_RANSAC, threshold_px, confidence, mask);
  if (F.rows != 3 || F.cols != 3 || mask.size() != a.size()) return {};
  if (a.size() >= kOpenCvRansacMinPoints) return mask;  // RANSAC applied threshold_px itself
  // LMedS fits 7 points exactly, so its model carries their noise. It is refined by least
  // squares (8-point) on the points near it, twice (within 4 and then 2 thresholds), and the
  // points are then classified against threshold_px.
  cv::Mat model = F;
  std::vector<double> d = squared_epipolar_distances(model, a, b);
  for (const double gate : {4.0, 2.0}) {
    std::vector<cv::Point2f> ca, cb;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (d[i] <= gate * gate * threshold_px * threshold_px) {
        ca.push_back(a[i]);
        cb.push_back(b[i]);
      }
    }
    if (ca.size() < 9) break;  // 8 points: the 8-point fit has no redundancy left
    const cv::Mat refined = cv::findFundamentalMat(ca, cb, cv::FM_8POINT);
    if (refined.rows != 3 || refined.cols != 3) break;
    model = refined;
    d = squared_epipolar_distances(model, a, b);
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    mask[i] = d[i] <= threshold_px * threshold_px ? 1 : 0;
  }
  return mask;
}

}  // namespace lpvimo::vision_detail
