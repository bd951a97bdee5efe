// lpvimo_sim_plot DIR: draws DIR/lidar_degeneracy.csv (written by lpvimo_sim) as
// DIR/lidar_degeneracy.png: λ_min per point of each scan against time, with the threshold.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/csv_table.hpp"

int main(int argc, char** argv) {
  CLI::App app{"lpvimo_sim_plot: LiDAR degeneracy along the path"};
  app.option_defaults()->always_capture_default();  // --help shows each default
  std::string dir;
  double threshold = 0.01;
  app.add_option("dir", dir, "output folder of lpvimo_sim")->required();
  app.add_option("--threshold", threshold, "degeneracy threshold on lambda_min per point");
  CLI11_PARSE(app, argc, argv);
  try {
    if (!(threshold > 0.0 && threshold <= 1.0)) {  // λ_min per point lies in [0, 1/3]
      throw lpvimo::InputError("--threshold must be in (0, 1]");
    }
    const lpvimo::CsvTable t = lpvimo::CsvTable::read(dir + "/lidar_degeneracy.csv");
    if (t.rows() < 2) throw lpvimo::InputError(t.source() + ": fewer than two scans");
    t.require_increasing_stamps();
    const int W = 800, H = 260, L = 60, R = 20, T = 20, B = 40;
    cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
    const double t0 = lpvimo::ns_to_s(t.stamp(0)), t1 = lpvimo::ns_to_s(t.stamp(t.rows() - 1));
    const double y_max = 0.35;  // λ_min per point ≤ 1/3
    auto px = [&](double ts, double v) {
      return cv::Point(L + static_cast<int>((ts - t0) / (t1 - t0) * (W - L - R)),
                       H - B - static_cast<int>(std::clamp(v, 0.0, y_max) / y_max * (H - T - B)));
    };
    cv::rectangle(img, {L, T}, {W - R, H - B}, cv::Scalar(0, 0, 0), 1);
    cv::line(img, px(t0, threshold), px(t1, threshold), cv::Scalar(0, 0, 220), 1);
    for (double v : {0.0, 0.1, 0.2, 0.3}) {
      cv::putText(img, cv::format("%.1f", v), px(t0, v) + cv::Point(-40, 4),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
    for (int k = 0; k <= 4; ++k) {
      const double ts = t0 + k * (t1 - t0) / 4;
      cv::putText(img, cv::format("%.0f s", ts - t0), px(ts, 0) + cv::Point(-12, 18),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
    std::vector<cv::Point> line;
    for (std::size_t r = 0; r < t.rows(); ++r)
      line.push_back(px(lpvimo::ns_to_s(t.stamp(r)), t.number(r, 4)));
    cv::polylines(img, line, false, cv::Scalar(160, 80, 0), 1, cv::LINE_AA);
    cv::putText(img, "lambda_min of sum(n n^T)/N per scan (red: threshold)", {L + 5, T + 14},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    if (!cv::imwrite(dir + "/lidar_degeneracy.png", img, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
      throw lpvimo::InputError(dir + "/lidar_degeneracy.png: cannot write");
    }
  } catch (const std::exception& e) {  // lpvimo::Error, and std::filesystem errors etc.
    std::fprintf(stderr, "lpvimo_sim_plot: %s\n", e.what());
    return 1;
  }
  return 0;
}
