#include "scene_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "lpvimo/adapters/opencv_image.hpp"
#include "lpvimo/vision/shi_tomasi.hpp"
#include "scene_pictures.hpp"

namespace lpvimo {

namespace {
constexpr double kQuality = 0.9;  // the paper's "harsh" corner quality level
constexpr double kMinDistance = 5.0;

/// How many of `corners` (anything with pixel x, y) lie where `mask` is non-zero.
template <typename Corner>
std::size_t count_in_mask(const std::vector<Corner>& corners, const cv::Mat& mask) {
  return static_cast<std::size_t>(
      std::count_if(corners.begin(), corners.end(), [&](const Corner& c) {
        return mask.at<uchar>(static_cast<int>(std::lround(c.y)),
                              static_cast<int>(std::lround(c.x))) != 0;
      }));
}

/// Corners inside `mask`: selected in the mask (`select` = mask, quality relative to the
/// strongest corner inside it) or on the whole frame (`select` empty, as the front end detects,
/// quality relative to the frame's strongest corner) and then counted inside the mask.
std::size_t count_corners(const cv::Mat& img, const cv::Mat& select, const cv::Mat& mask) {
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(img, corners, 1000, kQuality, kMinDistance, select, 3);
  return count_in_mask(corners, mask);
}

/// AoP is an angle with period π: its corners come from the structure tensor of the locally
/// unwrapped angle, so the eq. 5 image's wrap line (θ = ±90°, where the floors' diffuse AoP sits)
/// is no edge. Same selection as count_corners.
std::size_t count_circular_corners(const ImageF& response, const cv::Mat& select,
                                   const cv::Mat& mask) {
  ShiTomasiOptions o;
  o.max_corners = 1000;
  o.quality_level = kQuality;
  o.min_distance_px = kMinDistance;
  const ImageU8 m = select.empty() ? ImageU8() : adapters::from_cv_mat<std::uint8_t>(select);
  return count_in_mask(select_shi_tomasi_corners(response, select.empty() ? nullptr : &m, o), mask);
}
}  // namespace

void SceneStatistics::add_scan(TimeNs t_ns, const Eigen::Vector3d& p_w, const LidarScanStats& s) {
  scans_.push_back({t_ns, p_w, s.lambda_min_t_per_point, s.weakest_direction_w, s.returns});
}

void SceneStatistics::add_render(const PolarizationRender& r) {
  const int W = r.s0.width, H = r.s0.height;
  cv::Mat gray(H, W, CV_32F), dop(H, W, CV_32F), aop(H, W, CV_32F), mask(H, W, CV_8U);
  int low = 0;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      gray.at<float>(y, x) = r.s0.at(x, y);
      dop.at<float>(y, x) = static_cast<float>(dop_to_gray(r.dop.at(x, y)));
      aop.at<float>(y, x) = static_cast<float>(aop_to_gray(r.aop.at(x, y)));
      mask.at<uchar>(y, x) = r.low_texture.at(x, y);
      low += r.low_texture.at(x, y) ? 1 : 0;
    }
  }
  ++frames;
  low_texture_pixel_share +=
      (static_cast<double>(low) / (W * H) - low_texture_pixel_share) / frames;
  // Keep corners away from the borders of the low-texture regions (3 px).
  cv::erode(mask, mask, cv::Mat(), cv::Point(-1, -1), 3);
  if (cv::countNonZero(mask) == 0) return;
  corners_gray += count_corners(gray, mask, mask);
  corners_dop += count_corners(dop, mask, mask);
  corners_aop_eq5_image += count_corners(aop, mask, mask);
  const ImageF aop_response = shi_tomasi_response_circular(r.aop, M_PI, 3);
  corners_aop += count_circular_corners(aop_response, mask, mask);
  const cv::Mat whole_frame;
  frame_corners_gray += count_corners(gray, whole_frame, mask);
  frame_corners_dop += count_corners(dop, whole_frame, mask);
  frame_corners_aop += count_circular_corners(aop_response, whole_frame, mask);
}

void SceneStatistics::write_lidar_csv(const std::string& path) const {
  std::ofstream f(path);
  f << "#timestamp [ns],p_x [m],p_y [m],p_z [m],lambda_min_per_point [],dir_x [],dir_y [],dir_z "
       "[],returns\n";
  for (const ScanRow& s : scans_) {
    f << s.t_ns << ',' << s.p_w.x() << ',' << s.p_w.y() << ',' << s.p_w.z() << ',' << s.lambda
      << ',' << s.dir.x() << ',' << s.dir.y() << ',' << s.dir.z() << ',' << s.returns << '\n';
  }
}

std::string SceneStatistics::summary_yaml(double threshold) const {
  std::ostringstream o;
  std::vector<double> l;
  std::size_t degenerate = 0;
  for (const ScanRow& s : scans_) {
    l.push_back(s.lambda);
    degenerate += s.lambda < threshold ? 1 : 0;
  }
  std::sort(l.begin(), l.end());
  auto q = [&](double p) {
    return l.empty() ? 0.0 : l[static_cast<std::size_t>(p * (l.size() - 1))];
  };
  o << "lidar_degeneracy:\n  scans: " << l.size() << "\n  lambda_min_per_point_min: " << q(0.0)
    << "\n  lambda_min_per_point_p10: " << q(0.1) << "\n  lambda_min_per_point_median: " << q(0.5)
    << "\n  threshold: " << threshold << "\n  scans_below_threshold: " << degenerate << "\n";
  o << "shi_tomasi_low_texture:\n  quality: " << kQuality << "\n  min_distance_px: " << kMinDistance
    << "\n  frames: " << frames << "\n  low_texture_pixel_share: " << low_texture_pixel_share
    << "\n  corners_gray: " << corners_gray << "\n  corners_dop: " << corners_dop
    << "\n  corners_aop: " << corners_aop << "  # circular (wrap-free) structure tensor"
    << "\n  corners_aop_eq5_image: " << corners_aop_eq5_image << "  # on the wrapped eq. 5 image"
    << "\n  # detected on the whole frame (quality relative to the frame's strongest corner, as"
    << "\n  # the front end detects), counted in the low-texture regions:"
    << "\n  frame_corners_gray: " << frame_corners_gray
    << "\n  frame_corners_dop: " << frame_corners_dop
    << "\n  frame_corners_aop: " << frame_corners_aop << "\n";
  return o.str();
}

}  // namespace lpvimo
