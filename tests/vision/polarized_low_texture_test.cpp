// The paper's claim (§III-C, "Harsh" quality 0.9): in a low-texture scene whose surfaces differ
// in polarization but hardly in intensity, DoP/AoP corners keep the front end tracking where
// gray-only starves. The scene is rendered here as raw IMX250MZR mosaics by Malus's law (the
// simulator-based sequence of issue #9 follows when sim/ lands), the camera translating.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <opencv2/imgproc.hpp>
#include <random>

#include "lpvimo/polarization/polarization_converter.hpp"
#include "lpvimo/vision/feature_tracker.hpp"
#include "malus_render.hpp"

namespace lpvimo {
namespace {

constexpr int kW = 320, kH = 240;  // output (superpixel) resolution
constexpr int kFrames = 30;

/// World canvas of Stokes (S0, S1, S2), normalised, at superpixel resolution: a uniform wall
/// (S0 = 0.5, DoP 0.02) with 120 patches of S0 within ±1 % of it but DoP 0.15–0.6 and any AoP.
cv::Mat stokes_canvas() {
  cv::Mat s(kH + 200, kW + 200, CV_32FC3, cv::Scalar(0.5, 0.01, 0.0));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0, kW + 200), uy(0, kH + 200), usz(8, 30),
      us0(0.495, 0.505), ud(0.15, 0.6), ua(-M_PI / 2, M_PI / 2);
  for (int i = 0; i < 120; ++i) {
    const double s0 = us0(rng), d = ud(rng), a = ua(rng);
    const cv::Scalar stokes(s0, s0 * d * std::cos(2 * a), s0 * d * std::sin(2 * a));
    const cv::Point c(static_cast<int>(ux(rng)), static_cast<int>(uy(rng)));
    const int r = static_cast<int>(usz(rng));
    if (i % 2) {
      cv::rectangle(s, cv::Rect(c.x, c.y, r, static_cast<int>(usz(rng))), stokes, cv::FILLED);
    } else {
      cv::ellipse(s, c, cv::Size(r, static_cast<int>(usz(rng))), ux(rng), 0, 360, stokes,
                  cv::FILLED);
    }
  }
  cv::GaussianBlur(s, s, cv::Size(0, 0), 0.7);  // optics: no infinitely sharp edges
  return s;
}

/// Frame k: the canvas shifted by (1.5, 0.7)·k superpixels, as a raw mosaic with read noise
/// σ = 1 count (fixed seed per frame).
ImageU8 render_frame(const cv::Mat& canvas, int k) {
  cv::Mat view;
  const cv::Matx23d A(1, 0, -(20 + 1.5 * k), 0, 1, -(20 + 0.7 * k));
  cv::warpAffine(canvas, view, A, cv::Size(kW, kH), cv::INTER_LINEAR);
  std::mt19937 rng(100 + k);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto scene = [&](int x, int y) {
    const cv::Vec3f s = view.at<cv::Vec3f>(y, x);
    return test::LightState{s[0], std::hypot(s[1], s[2]) / s[0], 0.5 * std::atan2(s[2], s[1])};
  };
  return test::render_mosaic<std::uint8_t>(kW, kH, MosaicPattern{}, 255, scene,
                                           [&](int, int) { return noise(rng); });
}

struct RunResult {
  double median_tracked = 0.0;
  double median_features = 0.0;
  std::array<long, kFeatureChannelCount> observations_by_channel{};  ///< over all frames
};

RunResult run(bool polarized, const std::vector<PolarizedImages>& frames) {
  const PinholeRadtanCamera cam = PinholeRadtanCamera::ideal(kW, kH, 300.0);
  FeatureTrackerConfig cfg;
  cfg.quality_level = 0.9;  // the paper's "Harsh" setting
  cfg.use_dop = cfg.use_aop = polarized;
  FeatureTracker tracker(cam, cfg);
  std::vector<int> tracked, count;
  RunResult result;
  for (int k = 0; k < kFrames; ++k) {
    const PolarizedImages& p = frames[k];
    const FeatureFrame f = tracker.track(k * 50'000'000LL, FeatureImages{&p.gray, &p.dop, &p.aop});
    for (const TrackedFeature& t : f.features)
      ++result.observations_by_channel[static_cast<int>(t.channel)];
    if (k > 0) {
      tracked.push_back(f.tracked_from_previous);
      count.push_back(static_cast<int>(f.features.size()));
    }
  }
  auto median = [](std::vector<int> v) {
    std::sort(v.begin(), v.end());
    return 0.5 * (v[(v.size() - 1) / 2] + v[v.size() / 2]);
  };
  result.median_tracked = median(tracked);
  result.median_features = median(count);
  return result;
}

TEST(PolarizedLowTexture, PolarizedTracksThreeTimesGrayOnlyAtQuality09) {
  const cv::Mat canvas = stokes_canvas();
  std::vector<PolarizedImages> frames(kFrames);
  for (int k = 0; k < kFrames; ++k)
    convert_mosaic(render_frame(canvas, k), PolarizationConfig{}, frames[k]);
  const RunResult gray = run(false, frames);
  const RunResult pol = run(true, frames);
  std::printf(
      "low-texture polarized scene, %d frames, quality 0.9: median tracked from previous "
      "frame gray-only %.1f, polarized %.1f (features per frame %.1f vs %.1f)\n",
      kFrames, gray.median_tracked, pol.median_tracked, gray.median_features, pol.median_features);
  const auto& c = pol.observations_by_channel;
  std::printf("polarized observations by channel: gray %ld, DoP %ld, AoP-cos %ld, AoP-sin %ld\n",
              c[0], c[1], c[2], c[3]);
  EXPECT_GE(pol.median_tracked, 20.0);
  EXPECT_GE(pol.median_tracked, 3.0 * std::max(1.0, gray.median_tracked));
}

}  // namespace
}  // namespace lpvimo
