// Gray-only tracking (the LVI-SAM baseline: 150 features, 20 px, quality 0.01) on the real EuRoC
// V1_01 cam0 frames in ../shared/data/euroc_v101 (ASL/ETH, Burri et al. IJRR 2016).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "lpvimo/adapters/opencv_image.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "lpvimo/vision/feature_tracker.hpp"
#include "test_data.hpp"

namespace lpvimo {
namespace {

template <typename T>
double median(std::vector<T> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

TEST(EurocTracking, GrayOnlyWithLviSamDefaults) {
  LPVIMO_REQUIRE_DATA(dir, "euroc_v101/mav0/cam0");
  const PinholeRadtanCamera cam =
      PinholeRadtanCamera::load(ConfigReader::from_file(dir + "/sensor.yaml"));
  FeatureTrackerConfig cfg;  // LVI-SAM defaults
  cfg.use_dop = cfg.use_aop = false;
  FeatureTracker tracker(cam, cfg);

  std::ifstream csv(dir + "/data.csv");
  ASSERT_TRUE(csv.good());
  std::string line;
  std::vector<int> tracked;
  std::map<std::uint64_t, int> final_length;  // each track's length at its last frame
  long candidates = 0, rejected = 0;
  int frames = 0;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string stamp, file;
    std::getline(ss, stamp, ',');
    std::getline(ss, file);
    file.erase(file.find_last_not_of(" \r") + 1);
    const cv::Mat img = cv::imread(dir + "/data/" + file, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(img.empty()) << file;
    const ImageU8 gray = adapters::from_cv_mat<std::uint8_t>(img);
    const FeatureFrame f = tracker.track(std::stoll(stamp), FeatureImages{&gray});
    if (frames++ > 0) {
      tracked.push_back(f.tracked_from_previous);
      candidates += f.ransac_candidates;
      rejected += f.ransac_rejected;
    }
    EXPECT_LE(static_cast<int>(f.features.size()), cfg.max_features);
    for (const TrackedFeature& t : f.features) final_length[t.id] = t.track_length;
  }
  ASSERT_GT(frames, 50);
  std::vector<int> lengths;
  for (const auto& kv : final_length) lengths.push_back(kv.second);
  const double inlier_ratio = 1.0 - static_cast<double>(rejected) / std::max(1L, candidates);
  std::printf(
      "EuRoC V1_01 cam0, %d frames, gray-only LVI-SAM defaults: median tracked from previous "
      "frame %.1f, median track length %.1f frames (%zu tracks), RANSAC inlier ratio %.4f\n",
      frames, median(tracked), median(lengths), lengths.size(), inlier_ratio);
  EXPECT_GE(median(tracked), 100.0);
  EXPECT_GT(inlier_ratio, 0.9);
}

}  // namespace
}  // namespace lpvimo
