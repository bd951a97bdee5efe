#include "lpvimo/vision/feature_tracker.hpp"

#include <algorithm>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <string>

#include "epipolar_inliers.hpp"
#include "feature_channels.hpp"
#include "image_border.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/vision/epipolar_distance.hpp"

namespace lpvimo {
namespace {

struct Track {
  std::uint64_t id = 0;
  FeatureChannel channel = FeatureChannel::kGray;
  cv::Point2f uv;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_px_s = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_norm_s = Eigen::Vector2d::Zero();
  int length = 1;
};

void check_image(const ImageU8* img, const char* name, const PinholeRadtanCamera& cam,
                 TimeNs stamp) {
  const std::string at = "feature tracker, frame " + std::to_string(stamp) + " ns: ";
  if (!img || img->empty()) throw InputError(at + name + " image is missing");
  if (img->width != cam.width || img->height != cam.height || img->channels != 1) {
    throw InputError(at + name + " image is " + std::to_string(img->width) + "x" +
                     std::to_string(img->height) + "x" + std::to_string(img->channels) +
                     ", the camera is " + std::to_string(cam.width) + "x" +
                     std::to_string(cam.height) + "x1");
  }
}

}  // namespace

struct FeatureTracker::Impl {
  PinholeRadtanCamera camera;
  FeatureTrackerConfig config;
  cv::Ptr<cv::CLAHE> clahe;
  bool has_previous = false;
  TimeNs previous_stamp = 0;
  vision_detail::ChannelImages previous;
  std::vector<Track> tracks;
  std::uint64_t next_id = 0;

  /// At least border_px from every edge, and on a pixel of the image (every kept track's pixel_of()
  /// addresses the spacing mask in space_out and detect).
  bool inside(const cv::Point2f& p) const {
    return vision_detail::inside_border(p, camera.width, camera.height, config.border_px);
  }

  /// KLT of every track on its own channel; survivors keep their previous position in `from`.
  void klt(const vision_detail::ChannelImages& cur, std::vector<cv::Point2f>& from,
           FeatureFrame& frame) {
    std::vector<Track> survivors;
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                    config.klt_max_iterations, config.klt_epsilon);
    for (int c = 0; c < kFeatureChannelCount; ++c) {
      std::vector<std::size_t> idx;
      std::vector<cv::Point2f> p0, p1;
      for (std::size_t i = 0; i < tracks.size(); ++i) {
        if (static_cast<int>(tracks[i].channel) == c) {
          idx.push_back(i);
          p0.push_back(tracks[i].uv);
        }
      }
      if (p0.empty()) continue;
      std::vector<std::uint8_t> status;
      std::vector<float> err;
      cv::calcOpticalFlowPyrLK(previous.klt_image[c], cur.klt_image[c], p0, p1, status, err,
                               cv::Size(config.klt_window_px, config.klt_window_px),
                               config.klt_pyramid_levels, criteria);
      // Forward-backward check: a track that the reverse KLT does not bring back to where it
      // started slid along an edge or a weak gradient (aperture problem), not with the scene.
      std::vector<std::uint8_t> back_ok(idx.size(), 1);
      if (config.klt_backward_max_px > 0.0) {
        std::vector<cv::Point2f> p0_back = p0;
        std::vector<std::uint8_t> back_status;
        cv::calcOpticalFlowPyrLK(cur.klt_image[c], previous.klt_image[c], p1, p0_back, back_status,
                                 err, cv::Size(config.klt_window_px, config.klt_window_px),
                                 config.klt_pyramid_levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
        const double max_sq = config.klt_backward_max_px * config.klt_backward_max_px;
        for (std::size_t k = 0; k < idx.size(); ++k) {
          const cv::Point2f d = p0_back[k] - p0[k];
          back_ok[k] = back_status[k] && d.dot(d) <= max_sq;
        }
      }
      for (std::size_t k = 0; k < idx.size(); ++k) {
        if (!status[k]) {
          ++frame.klt_lost;
        } else if (!back_ok[k]) {
          ++frame.klt_backward_rejected;
        } else if (!inside(p1[k])) {
          ++frame.border_rejected;
        } else {
          Track t = tracks[idx[k]];
          t.uv = p1[k];
          survivors.push_back(t);
          from.push_back(p0[k]);
        }
      }
    }
    tracks.swap(survivors);
  }

  /// The epipolar outlier test on undistorted points: against the given motion (its epipolar
  /// lines, or its rotation with the 2-point test), or fundamental-matrix RANSAC at a virtual
  /// focal length (VINS-Mono) when there is none.
  void reject_outliers(std::vector<cv::Point2f>& from,
                       const std::optional<CameraMotionPrior>& motion, FeatureFrame& frame) {
    frame.ransac_candidates = static_cast<int>(tracks.size());
    if (!config.ransac) return;
    const double f = config.ransac_focal_px;
    std::vector<std::uint8_t> inlier;
    if (motion) {
      // A track whose undistortion fails cannot be tested: it counts as an outlier.
      std::vector<Eigen::Vector2d> x1(tracks.size(), Eigen::Vector2d::Zero()),
          x2(tracks.size(), Eigen::Vector2d::Zero());
      std::vector<std::uint8_t> ok(tracks.size());
      for (std::size_t i = 0; i < tracks.size(); ++i) {
        ok[i] = camera.undistort(Eigen::Vector2d(from[i].x, from[i].y), x1[i]) &&
                camera.undistort(Eigen::Vector2d(tracks[i].uv.x, tracks[i].uv.y), x2[i]);
      }
      const double threshold = config.ransac_threshold_px / f;
      if (motion->translation_known) {
        inlier.resize(tracks.size());
        for (std::size_t i = 0; i < tracks.size(); ++i) {
          inlier[i] =
              ok[i] && known_motion_distance(motion->T_cprev_ccur, x1[i], x2[i]) <= threshold;
        }
      } else {
        std::vector<Eigen::Vector2d> y1, y2;  // the tracks that undistort
        for (std::size_t i = 0; i < tracks.size(); ++i) {
          if (!ok[i]) continue;
          y1.push_back(x1[i]);
          y2.push_back(x2[i]);
        }
        const std::vector<std::uint8_t> kept =
            rotation_aided_inliers(motion->T_cprev_ccur.rotation(), y1, y2, threshold);
        inlier.assign(tracks.size(), 0);
        for (std::size_t i = 0, k = 0; i < tracks.size(); ++i) {
          if (ok[i]) inlier[i] = kept[k++];
        }
      }
    } else {
      // As above, a track whose undistortion fails counts as an outlier; it stays out of the
      // fit (its iterate is no ray of the scene).
      std::vector<cv::Point2f> a, b;
      std::vector<std::size_t> testable;
      auto virtual_px = [&](const cv::Point2f& uv, cv::Point2f& out) {
        Eigen::Vector2d xy;
        if (!camera.undistort(Eigen::Vector2d(uv.x, uv.y), xy)) return false;
        out = cv::Point2f(static_cast<float>(f * xy.x() + 0.5 * camera.width),
                          static_cast<float>(f * xy.y() + 0.5 * camera.height));
        return true;
      };
      for (std::size_t i = 0; i < tracks.size(); ++i) {
        cv::Point2f pa, pb;
        if (!virtual_px(from[i], pa) || !virtual_px(tracks[i].uv, pb)) continue;
        a.push_back(pa);
        b.push_back(pb);
        testable.push_back(i);
      }
      if (testable.size() < 8) return;
      const std::vector<std::uint8_t> kept = vision_detail::epipolar_inliers(
          a, b, config.ransac_threshold_px, config.ransac_confidence);
      if (kept.size() != a.size()) return;  // degenerate: no model found, keep all
      inlier.assign(tracks.size(), 0);
      for (std::size_t k = 0; k < testable.size(); ++k) inlier[testable[k]] = kept[k];
    }
    std::size_t n = 0;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      if (inlier[i]) {
        tracks[n] = tracks[i];
        from[n] = from[i];
        ++n;
      }
    }
    frame.ransac_rejected = static_cast<int>(tracks.size() - n);
    tracks.resize(n);
    from.resize(n);
  }

  /// Keeps the longest tracks at least min_distance apart (VINS setMask); returns the mask of
  /// where new corners may go.
  cv::Mat space_out(FeatureFrame& frame) {
    cv::Mat mask(camera.height, camera.width, CV_8U, cv::Scalar(255));
    std::vector<std::size_t> order(tracks.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
      return tracks[i].length > tracks[j].length;
    });
    std::vector<Track> kept;
    const int radius = static_cast<int>(std::lround(config.min_distance_px));
    for (const std::size_t i : order) {
      const cv::Point pt = vision_detail::pixel_of(tracks[i].uv);  // in the image: inside()
      if (mask.at<std::uint8_t>(pt) != 255) {
        ++frame.spacing_rejected;
        continue;
      }
      kept.push_back(tracks[i]);
      cv::circle(mask, pt, radius, cv::Scalar(0), cv::FILLED);
    }
    tracks.swap(kept);
    return mask;
  }

  /// Tops the tracks up to max_features: gray first, then DoP, AoP cos, AoP sin.
  void detect(const vision_detail::ChannelImages& cur, cv::Mat& mask, FeatureFrame& frame) {
    const int radius = static_cast<int>(std::lround(config.min_distance_px));
    for (int c = 0; c < kFeatureChannelCount; ++c) {
      const int need = config.max_features - static_cast<int>(tracks.size());
      if (need <= 0) break;
      if (!cur.enabled[c]) continue;
      cv::Mat m = mask;
      if (!cur.detect_mask[c].empty()) cv::bitwise_and(mask, cur.detect_mask[c], m);
      std::vector<cv::Point2f> corners;
      cv::goodFeaturesToTrack(cur.image[c], corners, need, config.quality_level,
                              config.min_distance_px, m);
      for (const cv::Point2f& p : corners) {
        if (!inside(p)) continue;
        const cv::Point pt = vision_detail::pixel_of(p);
        if (mask.at<std::uint8_t>(pt) != 255) continue;
        Track t;
        t.id = next_id++;
        t.channel = static_cast<FeatureChannel>(c);
        t.uv = p;
        tracks.push_back(t);
        cv::circle(mask, pt, radius, cv::Scalar(0), cv::FILLED);
        ++frame.new_per_channel[c];
      }
    }
  }
};

FeatureTracker::FeatureTracker(const PinholeRadtanCamera& camera,
                               const FeatureTrackerConfig& config)
    : impl_(std::make_unique<Impl>()) {
  camera.validate();
  config.validate();
  impl_->camera = camera;
  impl_->config = config;
  if (config.equalize_gray) impl_->clahe = cv::createCLAHE(3.0, cv::Size(8, 8));
}

FeatureTracker::~FeatureTracker() = default;

const FeatureTrackerConfig& FeatureTracker::config() const { return impl_->config; }

FeatureFrame FeatureTracker::track(TimeNs stamp_ns, const FeatureImages& images,
                                   const std::optional<CameraMotionPrior>& motion) {
  Impl& s = *impl_;
  if (s.has_previous && stamp_ns <= s.previous_stamp) {
    throw InputError("feature tracker: frame stamp " + std::to_string(stamp_ns) +
                     " ns does not increase (previous " + std::to_string(s.previous_stamp) +
                     " ns)");
  }
  if (motion && !(motion->T_cprev_ccur.translation().allFinite() &&
                  motion->T_cprev_ccur.quaternion().coeffs().allFinite())) {
    throw InputError("feature tracker, frame " + std::to_string(stamp_ns) +
                     " ns: the given camera motion is not finite");
  }
  check_image(images.gray, "gray", s.camera, stamp_ns);
  if (s.config.use_dop || s.config.use_aop) check_image(images.dop, "DoP", s.camera, stamp_ns);
  if (s.config.use_aop) check_image(images.aop, "AoP", s.camera, stamp_ns);

  const vision_detail::ChannelImages cur =
      vision_detail::make_channels(images, s.config, s.clahe.get());
  FeatureFrame frame;
  frame.stamp_ns = stamp_ns;
  if (s.has_previous && !s.tracks.empty()) {
    std::vector<cv::Point2f> from;
    s.klt(cur, from, frame);
    s.reject_outliers(from, motion, frame);
    const double dt_s = ns_to_s(stamp_ns - s.previous_stamp);
    for (std::size_t i = 0; i < s.tracks.size(); ++i) {
      Track& t = s.tracks[i];
      ++t.length;
      t.velocity_px_s = Eigen::Vector2d(t.uv.x - from[i].x, t.uv.y - from[i].y) / dt_s;
    }
  }
  cv::Mat mask = s.space_out(frame);
  s.detect(cur, mask, frame);

  // Undistort everything once; velocities in the normalized plane from the previous xy.
  std::vector<Track> kept;
  kept.reserve(s.tracks.size());
  const double dt_s = s.has_previous ? ns_to_s(stamp_ns - s.previous_stamp) : 0.0;
  for (Track& t : s.tracks) {
    Eigen::Vector2d xy;
    if (!s.camera.undistort(Eigen::Vector2d(t.uv.x, t.uv.y), xy)) {
      ++frame.undistort_failed;
      continue;
    }
    t.velocity_norm_s =
        t.length > 1 ? Eigen::Vector2d((xy - t.xy) / dt_s) : Eigen::Vector2d::Zero();
    t.xy = xy;
    if (t.length == 1) t.velocity_px_s.setZero();
    kept.push_back(t);
    if (t.length > 1) ++frame.tracked_from_previous;
    TrackedFeature f;
    f.id = t.id;
    f.channel = t.channel;
    f.uv_px = Eigen::Vector2d(t.uv.x, t.uv.y);
    f.xy_norm = xy;
    f.velocity_px_s = t.velocity_px_s;
    f.velocity_norm_s = t.velocity_norm_s;
    f.track_length = t.length;
    frame.features.push_back(f);
  }
  s.tracks.swap(kept);
  s.previous = cur;
  s.previous_stamp = stamp_ns;
  s.has_previous = true;
  return frame;
}

}  // namespace lpvimo
