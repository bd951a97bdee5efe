#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgproc.hpp>
#include <random>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "lpvimo/vision/feature_tracker.hpp"

namespace lpvimo {
namespace {

PinholeRadtanCamera plain_camera(int w, int h) { return PinholeRadtanCamera::ideal(w, h, 300.0); }

/// A random-blob texture shifted by (dx, dy) px (bilinear), deterministic.
ImageU8 textured(int w, int h, double dx, double dy) {
  static const cv::Mat base = [] {
    cv::Mat m(400, 480, CV_8U, cv::Scalar(120));
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> px(0, 479), py(0, 399), pr(3, 9), pv(0, 255);
    for (int i = 0; i < 400; ++i) {
      cv::rectangle(m, cv::Rect(px(rng), py(rng), pr(rng), pr(rng)), cv::Scalar(pv(rng)),
                    cv::FILLED);
    }
    cv::GaussianBlur(m, m, cv::Size(3, 3), 0.8);
    return m;
  }();
  ImageU8 img(w, h);
  const cv::Matx23d A(1, 0, dx - 40, 0, 1, dy - 40);  // forward map: content moves by (dx, dy)
  cv::Mat out(h, w, CV_8U, img.data.data());
  cv::warpAffine(base, out, A, cv::Size(w, h), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return img;
}

TEST(FeatureTracker, TracksATranslatingTextureWithVelocities) {
  const int w = 320, h = 240;
  FeatureTrackerConfig cfg;
  cfg.use_dop = cfg.use_aop = false;
  cfg.equalize_gray = false;
  FeatureTracker tracker(plain_camera(w, h), cfg);
  const double vx = 40.0, vy = -20.0;  // px/s at 20 Hz: 2 px and −1 px per frame
  std::map<std::uint64_t, int> last_length;
  int n_velocities = 0, n_off = 0;
  for (int k = 0; k < 10; ++k) {
    const ImageU8 img = textured(w, h, vx * 0.05 * k, vy * 0.05 * k);
    const FeatureFrame f = tracker.track(k * 50'000'000LL, FeatureImages{&img});
    ASSERT_GT(f.features.size(), 50u);
    if (k > 0) {
      EXPECT_GT(f.tracked_from_previous, 50);
      EXPECT_EQ(f.ransac_rejected, 0);
    }
    for (const TrackedFeature& t : f.features) {
      if (t.track_length > 1) {
        // KLT is sub-pixel but not perfect: count tracks off by more than 0.2 px per frame.
        const double err = (t.velocity_px_s - Eigen::Vector2d(vx, vy)).norm();
        ++n_velocities;
        n_off += err > 4.0;
        // No distortion: the normalized velocity is the pixel velocity over the focal length.
        EXPECT_LT((t.velocity_norm_s - t.velocity_px_s / 300.0).norm(), 1e-6);
        ASSERT_TRUE(last_length.count(t.id));
        EXPECT_EQ(t.track_length, last_length[t.id] + 1);
      } else {
        EXPECT_EQ(t.velocity_px_s.norm(), 0.0);
      }
      EXPECT_NEAR(t.xy_norm.x(), (t.uv_px.x() - w / 2.0) / 300.0, 1e-9);
      last_length[t.id] = t.track_length;
    }
  }
  EXPECT_GT(n_velocities, 500);
  EXPECT_LT(n_off, 0.02 * n_velocities) << n_off << " of " << n_velocities;
}

TEST(FeatureTracker, RejectsBadInput) {
  FeatureTrackerConfig cfg;  // polarized: needs DoP and AoP
  FeatureTracker tracker(plain_camera(64, 48), cfg);
  const ImageU8 gray(64, 48), wrong(32, 48);
  EXPECT_THROW(tracker.track(1, FeatureImages{&gray}), InputError);
  EXPECT_THROW(tracker.track(1, FeatureImages{&gray, &wrong, &gray}), InputError);
  tracker.track(5, FeatureImages{&gray, &gray, &gray});
  try {
    tracker.track(5, FeatureImages{&gray, &gray, &gray});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("5 ns"), std::string::npos) << e.what();
  }
}

TEST(FeatureTrackerConfig, LoadsAndValidates) {
  const auto r = ConfigReader::from_string(
      "max_features: 200\nquality_level: 0.9\nuse_aop: false\nmin_distance_px: 15\n", "ft.yaml");
  const FeatureTrackerConfig c = FeatureTrackerConfig::load(r);
  r.check_no_unknown_keys();
  EXPECT_EQ(c.max_features, 200);
  EXPECT_DOUBLE_EQ(c.quality_level, 0.9);
  EXPECT_FALSE(c.use_aop);
  EXPECT_TRUE(c.use_dop);
  EXPECT_THROW(FeatureTrackerConfig::load(ConfigReader::from_string("quality_level: 1.5\n", "f")),
               ConfigError);
  EXPECT_THROW(FeatureTrackerConfig::load(ConfigReader::from_string("klt_window_px: 20\n", "f")),
               ConfigError);
}

}  // namespace
}  // namespace lpvimo
