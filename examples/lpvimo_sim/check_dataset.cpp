// lpvimo_dataset_check DIR…: opens each dataset folder with lpvimo::DatasetReader, replays every
// message (every scan and frame loaded from disk) and prints the counts per sensor.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/dataset_reader.hpp"

namespace {
struct Counter : lpvimo::DatasetConsumer {
  std::size_t imu = 0, gt = 0, mag = 0, flow = 0, range = 0, lidar = 0, points = 0, cam = 0;
  void on_imu(const lpvimo::ImuSample&) override { ++imu; }
  void on_ground_truth(const lpvimo::GroundTruthSample&) override { ++gt; }
  void on_mag(const lpvimo::MagSample&) override { ++mag; }
  void on_flow(const lpvimo::FlowSample&) override { ++flow; }
  void on_range(const lpvimo::RangeSample&) override { ++range; }
  void on_lidar(const lpvimo::LidarScan& s) override {
    ++lidar;
    points += s.points.size();
  }
  void on_camera(const lpvimo::CameraFrame&) override { ++cam; }
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lpvimo_dataset_check: load dataset folders back through lpvimo::DatasetReader"};
  app.option_defaults()->always_capture_default();  // --help shows each default
  std::vector<std::string> dirs;
  app.add_option("dirs", dirs, "dataset folders")->required();
  CLI11_PARSE(app, argc, argv);
  int failures = 0;
  for (const std::string& dir : dirs) {
    try {
      const lpvimo::DatasetReader reader(dir);
      Counter c;
      reader.replay(c);
      std::printf(
          "%s: imu %zu, gt %zu, mag %zu, flow %zu, range %zu, lidar %zu (%zu points), cam %zu\n",
          dir.c_str(), c.imu, c.gt, c.mag, c.flow, c.range, c.lidar, c.points, c.cam);
    } catch (const std::exception& e) {  // lpvimo::Error, and std::filesystem errors etc.
      std::fprintf(stderr, "%s: %s\n", dir.c_str(), e.what());
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}
