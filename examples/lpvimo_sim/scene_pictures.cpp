#include "scene_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

double dop_to_gray(double d) {
  d = std::clamp(d, 0.0, 1.0);
  return -255.0 * d * d + 510.0 * d;
}

double aop_to_gray(double a) { return (a + 0.5 * M_PI) * 255.0 / M_PI; }

void write_top_view(const std::string& path, const Scene& scene, const ScenePath& traj,
                    int max_px) {
  const World& w = scene.world;
  Eigen::Vector4d b = w.bounds();
  // Include the path and a margin.
  for (TimeNs t = traj.t_begin_ns(); t <= traj.t_end_ns(); t += 500'000'000) {
    const Eigen::Vector3d p = traj.at(t).T_w_b.translation();
    b.head<2>() = b.head<2>().cwiseMin(p.head<2>());
    b.tail<2>() = b.tail<2>().cwiseMax(p.head<2>());
  }
  b += Eigen::Vector4d(-3, -3, 3, 3);
  const double m_per_px = std::max(b[2] - b[0], b[3] - b[1]) / max_px;
  const int W = static_cast<int>((b[2] - b[0]) / m_per_px),
            H = static_cast<int>((b[3] - b[1]) / m_per_px);
  cv::Mat img(H, W, CV_8UC3);
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      const double x = b[0] + (c + 0.5) * m_per_px, y = b[3] - (r + 0.5) * m_per_px;
      RayHit hit;
      const bool ok = w.cast({x, y, 30.0}, {0, 0, -1}, 60.0, 0.0, hit, false);
      const int mat = ok ? hit.material : w.ground_material;
      const double z = ok ? 30.0 - hit.t : 0.0;
      const double a = w.albedo_at(mat, ok ? hit.point : Eigen::Vector3d(x, y, 0));
      // Gray by albedo, tinted blue by height (ceilings are drawn translucent below).
      const double h = std::clamp(z / 5.0, 0.0, 1.0);
      const double g = 40 + 180 * a;
      img.at<cv::Vec3b>(r, c) =
          cv::Vec3b(static_cast<uchar>(std::min(255.0, g + 60 * h)),
                    static_cast<uchar>(g * (1 - 0.3 * h)), static_cast<uchar>(g * (1 - 0.5 * h)));
    }
  }
  // Ceiling slabs hide the floor: draw walls/pillars again from just under 4 m for clarity.
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      const double x = b[0] + (c + 0.5) * m_per_px, y = b[3] - (r + 0.5) * m_per_px;
      RayHit top;
      if (!w.cast({x, y, 30.0}, {0, 0, -1}, 60.0, 0.0, top, false) || top.t > 27.0) continue;
      RayHit low;
      const bool ok = w.cast({x, y, 3.9}, {0, 0, -1}, 10.0, 0.0, low, false);
      const double a = w.albedo_at(ok ? low.material : w.ground_material,
                                   ok ? low.point : Eigen::Vector3d(x, y, 0));
      const double z = ok ? 3.9 - low.t : 0.0;
      const double g = 40 + 180 * a;
      const cv::Vec3b under(static_cast<uchar>(g), static_cast<uchar>(g * 0.95),
                            static_cast<uchar>(g * (z > 0.05 ? 0.6 : 0.9)));
      const cv::Vec3b over = img.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k)
        img.at<cv::Vec3b>(r, c)[k] = static_cast<uchar>(0.75 * under[k] + 0.25 * over[k]);
    }
  }
  auto px = [&](const Eigen::Vector3d& p) {
    return cv::Point(static_cast<int>((p.x() - b[0]) / m_per_px),
                     static_cast<int>((b[3] - p.y()) / m_per_px));
  };
  for (const Primitive& p : w.primitives) {
    if (!p.moving) continue;
    cv::line(img, px(p.center - p.walk_dir * p.walk_amplitude_m),
             px(p.center + p.walk_dir * p.walk_amplitude_m), cv::Scalar(255, 160, 0), 1,
             cv::LINE_AA);
  }
  std::vector<cv::Point> line;
  for (TimeNs t = traj.t_begin_ns(); t <= traj.t_end_ns(); t += 100'000'000)
    line.push_back(px(traj.at(t).T_w_b.translation()));
  cv::polylines(img, line, false, cv::Scalar(0, 0, 230), 2, cv::LINE_AA);
  cv::circle(img, line.front(), 5, cv::Scalar(0, 200, 0), -1, cv::LINE_AA);
  // Scale bar: 10 m.
  const int bar = static_cast<int>(10.0 / m_per_px);
  cv::line(img, {10, H - 12}, {10 + bar, H - 12}, cv::Scalar(0, 0, 0), 3);
  cv::putText(img, "10 m", {14 + bar, H - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0),
              1, cv::LINE_AA);
  if (!cv::imwrite(path, img, {cv::IMWRITE_PNG_COMPRESSION, 9}))
    throw InputError(path + ": cannot write");
}

void write_polarized_rgb(const std::string& path, const PolarizationRender& r) {
  cv::Mat img(r.s0.height, r.s0.width, CV_8UC3);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const auto clamp8 = [](double v) {
        return static_cast<uchar>(std::clamp(std::lround(v), 0L, 255L));
      };
      // OpenCV stores BGR: B = AoP, G = gray, R = DoP.
      img.at<cv::Vec3b>(y, x) =
          cv::Vec3b(clamp8(aop_to_gray(r.aop.at(x, y))), clamp8(r.s0.at(x, y)),
                    clamp8(dop_to_gray(r.dop.at(x, y))));
    }
  }
  if (!cv::imwrite(path, img, {cv::IMWRITE_PNG_COMPRESSION, 9}))
    throw InputError(path + ": cannot write");
}

}  // namespace lpvimo
