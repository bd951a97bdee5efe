#include <gtest/gtest.h>

#include <cmath>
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

/// Gray only, without CLAHE (the synthetic texture needs none), at most max_features tracks.
FeatureTrackerConfig plain_gray_config(int max_features) {
  FeatureTrackerConfig cfg;
  cfg.use_dop = cfg.use_aop = false;
  cfg.equalize_gray = false;
  cfg.max_features = max_features;
  return cfg;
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

// The content moves 2 px per frame along x: the view of a fronto-parallel plane at 5 m from a
// camera moving along −x by 2·5/300 m per frame. That motion's epipolar lines run along x (the
// tracks lie on them); a motion along y puts them across the tracks, 2 px at f = 300 (3 px at
// the test's virtual 460 px). Six tracks at most: too few for RANSAC, not for a given motion.
TEST(FeatureTracker, AGivenMotionDecidesTheOutliersForAnyNumberOfTracks) {
  const int w = 320, h = 240;
  const FeatureTrackerConfig cfg = plain_gray_config(6);
  const double step_m = 2.0 * 5.0 / 300.0;
  const SE3 along(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-step_m, 0.0, 0.0));
  const SE3 across(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.0, -step_m, 0.0));
  for (const bool right_motion : {true, false}) {
    FeatureTracker tracker(plain_camera(w, h), cfg);
    int candidates = 0, rejected = 0;
    for (int k = 0; k < 6; ++k) {
      const ImageU8 img = textured(w, h, 2.0 * k, 0.0);
      const FeatureFrame f = tracker.track(k * 50'000'000LL, FeatureImages{&img},
                                           CameraMotionPrior{right_motion ? along : across});
      candidates += f.ransac_candidates;
      rejected += f.ransac_rejected;
      if (k == 0) continue;
      if (right_motion) {
        EXPECT_GE(f.tracked_from_previous, 5);
      } else {
        EXPECT_EQ(f.tracked_from_previous, 0);
      }
    }
    EXPECT_GE(candidates, 25);
    EXPECT_EQ(rejected, right_motion ? 0 : candidates);
  }
  FeatureTracker tracker(plain_camera(w, h), cfg);
  const ImageU8 img = textured(w, h, 0.0, 0.0);
  const SE3 broken(Eigen::Quaterniond::Identity(), Eigen::Vector3d(NAN, 0.0, 0.0));
  EXPECT_THROW(tracker.track(1, FeatureImages{&img}, CameraMotionPrior{broken}), InputError);
}

// The same sequence with the rotation alone known (a gyro): the 2-point test finds the
// translation itself. The true rotation (none) keeps every track; a roll of 0.05 rad about the
// optical axis, which no translation's radial flow can explain, rejects most (the two tracks
// that define the best direction always fit it, so twelve tracks at most here, still too few
// for OpenCV's RANSAC).
TEST(FeatureTracker, AGivenRotationAloneDecidesTheOutliers) {
  const int w = 320, h = 240;
  const FeatureTrackerConfig cfg = plain_gray_config(12);
  const SE3 still(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  const SE3 rolled(Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ())),
                   Eigen::Vector3d::Zero());
  for (const bool right_rotation : {true, false}) {
    FeatureTracker tracker(plain_camera(w, h), cfg);
    int candidates = 0, rejected = 0;
    for (int k = 0; k < 6; ++k) {
      const ImageU8 img = textured(w, h, 2.0 * k, 0.0);
      const CameraMotionPrior gyro{right_rotation ? still : rolled, false};
      const FeatureFrame f = tracker.track(k * 50'000'000LL, FeatureImages{&img}, gyro);
      candidates += f.ransac_candidates;
      rejected += f.ransac_rejected;
    }
    EXPECT_GE(candidates, 50);
    if (right_rotation) {
      EXPECT_EQ(rejected, 0);
    } else {
      EXPECT_GT(rejected, candidates / 2) << rejected << " of " << candidates;
    }
  }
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

// A DoP image as the camera gives it: weak structure (a quarter of gray's contrast) under noise
// drawn anew every frame (σ 4 DN; the simulated camera's DoP noise is ≈ 6.6 DN of the eq. 3
// image at DoP ≈ 0.013), moving with the scene. Tracked on DoP alone KLT follows the noise,
// tracked on gray and DoP together (klt_with_gray, the default) gray's structure
// steadies it.
double dop_track_error_px(bool with_gray) {
  const int w = 320, h = 240;
  FeatureTrackerConfig cfg;
  cfg.use_aop = false;
  cfg.equalize_gray = false;
  cfg.quality_level = 0.9;  // about one new corner per channel and frame: DoP gets its own
  cfg.klt_with_gray = with_gray;
  FeatureTracker tracker(plain_camera(w, h), cfg);
  const double dx = 1.5, dy = 0.7;  // px per frame
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 4.0);
  double err_sum = 0.0;
  int n = 0;
  for (int k = 0; k < 20; ++k) {
    const ImageU8 gray = textured(w, h, dx * k, dy * k);
    ImageU8 dop = textured(w, h, dx * k + 137, dy * k + 71);  // other content, same motion
    for (auto& v : dop.data) {
      v = cv::saturate_cast<std::uint8_t>(128.0 + 0.25 * (v - 120.0) + noise(rng));
    }
    const FeatureFrame f = tracker.track(k * 100'000'000LL, FeatureImages{&gray, &dop, nullptr});
    for (const TrackedFeature& t : f.features) {
      if (t.channel != FeatureChannel::kDop || t.track_length < 2) continue;
      err_sum += (t.velocity_px_s * 0.1 - Eigen::Vector2d(dx, dy)).norm();
      ++n;
    }
  }
  EXPECT_GT(n, 10);
  return n > 0 ? err_sum / n : 1e9;
}

TEST(FeatureTracker, PolarizedFeaturesTrackedWithGrayAreSteadierOnANoisyDopImage) {
  const double alone = dop_track_error_px(false), with_gray = dop_track_error_px(true);
  std::printf("DoP track error per frame: DoP alone %.3f px, with gray %.3f px\n", alone,
              with_gray);
  EXPECT_LT(with_gray, 0.8 * alone);  // measured 0.107 against 0.151 px
}

// Frame 2 moves the left half of frame 1 by 2 px and shows unrelated content on the right
// half (a pattern that does not move with the scene: a reflection, shading that changes with
// the view). KLT still converges on many right-half windows; tracked back to frame 1 they do
// not return to where they started, and the forward-backward check drops them.
TEST(FeatureTracker, TheForwardBackwardCheckDropsTracksThatDoNotReturn) {
  const int w = 320, h = 240;
  const ImageU8 first = textured(w, h, 0.0, 0.0);
  ImageU8 second = textured(w, h, 2.0, 0.0);
  const ImageU8 unrelated = textured(w, h, -37.0, 53.0);
  for (int y = 0; y < h; ++y) {
    for (int x = w / 2; x < w; ++x) second.at(x, y) = unrelated.at(x, y);
  }
  struct Count {
    int left = 0, right = 0, right_off = 0, backward_rejected = 0;
  };
  const auto run = [&](double backward_max_px) {
    FeatureTrackerConfig cfg = plain_gray_config(150);
    cfg.ransac = false;  // the check alone
    cfg.klt_backward_max_px = backward_max_px;
    FeatureTracker tracker(plain_camera(w, h), cfg);
    tracker.track(0, FeatureImages{&first});
    const FeatureFrame f = tracker.track(50'000'000LL, FeatureImages{&second});
    Count c;
    c.backward_rejected = f.klt_backward_rejected;
    for (const TrackedFeature& t : f.features) {
      if (t.track_length < 2) continue;
      const Eigen::Vector2d from = t.uv_px - t.velocity_px_s * 0.05;
      // Windows that straddle the seam see both halves: leave a window's width around it.
      if (from.x() < w / 2.0 - 12) ++c.left;
      if (from.x() > w / 2.0 + 12) {
        ++c.right;
        c.right_off += (t.velocity_px_s * 0.05 - Eigen::Vector2d(2.0, 0.0)).norm() > 0.5;
      }
    }
    return c;
  };
  const Count off = run(0.0), on = run(0.5);
  std::printf(
      "tracks left / right (off by > 0.5 px): without the check %d / %d (%d), with %d / "
      "%d (%d), %d dropped\n",
      off.left, off.right, off.right_off, on.left, on.right, on.right_off, on.backward_rejected);
  EXPECT_EQ(off.backward_rejected, 0);
  EXPECT_GT(off.right_off, 10);  // KLT alone keeps wrong tracks on the unrelated half
  EXPECT_LE(on.right_off, off.right_off / 4);
  EXPECT_GE(on.left, off.left - 2);  // the rigid half keeps its tracks
  EXPECT_GE(on.backward_rejected, off.right_off - on.right_off);
}

TEST(FeatureTrackerConfig, LoadsAndValidates) {
  const auto r = ConfigReader::from_string(
      "max_features: 200\nquality_level: 0.9\nuse_aop: false\nmin_distance_px: 15\n"
      "klt_with_gray: false\nklt_backward_max_px: 0.5\n",
      "ft.yaml");
  const FeatureTrackerConfig c = FeatureTrackerConfig::load(r);
  r.check_no_unknown_keys();
  EXPECT_EQ(c.max_features, 200);
  EXPECT_DOUBLE_EQ(c.quality_level, 0.9);
  EXPECT_FALSE(c.use_aop);
  EXPECT_TRUE(c.use_dop);
  EXPECT_FALSE(c.klt_with_gray);
  EXPECT_DOUBLE_EQ(c.klt_backward_max_px, 0.5);
  EXPECT_EQ(FeatureTrackerConfig{}.klt_backward_max_px, 0.0);
  EXPECT_TRUE(FeatureTrackerConfig{}.klt_with_gray);
  EXPECT_THROW(FeatureTrackerConfig::load(ConfigReader::from_string("quality_level: 1.5\n", "f")),
               ConfigError);
  EXPECT_THROW(FeatureTrackerConfig::load(ConfigReader::from_string("klt_window_px: 20\n", "f")),
               ConfigError);
  EXPECT_THROW(
      FeatureTrackerConfig::load(ConfigReader::from_string("klt_backward_max_px: -1\n", "f")),
      ConfigError);
}

}  // namespace
}  // namespace lpvimo
