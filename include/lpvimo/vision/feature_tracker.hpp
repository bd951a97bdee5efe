// Feature front end of the polarization vision subsystem (paper §III-C; design of LVI-SAM /
// VINS-Mono's feature_tracker): Shi-Tomasi corners on gray, DoP and AoP, merged with a minimum
// distance, tracked frame to frame by pyramidal KLT, outliers removed by fundamental-matrix
// RANSAC, or by the epipolar lines of the camera motion when the caller knows it. Each feature
// is detected on one channel and tracked on that channel.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "lpvimo/core/image.hpp"
#include "lpvimo/core/se3.hpp"
#include "lpvimo/core/time.hpp"
#include "lpvimo/vision/feature_tracker_config.hpp"
#include "lpvimo/vision/pinhole_radtan_camera.hpp"

namespace lpvimo {

/// The image a feature was detected on and is tracked on.
enum class FeatureChannel : std::uint8_t {
  kGray = 0,    ///< gray (eq. 1)
  kDop = 1,     ///< DoP image (eq. 3)
  kAopCos = 2,  ///< 127.5·(1 + w·cos 2θ) from the AoP image, w from the DoP: no wrap
  kAopSin = 3,  ///< 127.5·(1 + w·sin 2θ)
};
constexpr int kFeatureChannelCount = 4;

/// One feature in the current frame.
struct TrackedFeature {
  std::uint64_t id = 0;                                       ///< unique over the tracker's life
  FeatureChannel channel = FeatureChannel::kGray;             ///< detection / tracking image
  Eigen::Vector2d uv_px = Eigen::Vector2d::Zero();            ///< distorted pixel position
  Eigen::Vector2d xy_norm = Eigen::Vector2d::Zero();          ///< undistorted normalized (z = 1)
  Eigen::Vector2d velocity_px_s = Eigen::Vector2d::Zero();    ///< pixel velocity, px/s
  Eigen::Vector2d velocity_norm_s = Eigen::Vector2d::Zero();  ///< normalized velocity, 1/s
  int track_length = 1;                                       ///< frames seen, this one included
};

/// Output of one frame, with the counts of everything that was removed.
struct FeatureFrame {
  TimeNs stamp_ns = 0;
  std::vector<TrackedFeature> features;
  int tracked_from_previous = 0;  ///< survived KLT (and its backward check), border, RANSAC
  int klt_lost = 0;               ///< KLT status 0
  int klt_backward_rejected = 0;  ///< tracks that did not return (klt_backward_max_px)
  int border_rejected = 0;        ///< tracked out of the image
  int ransac_candidates = 0;      ///< tracks entering the epipolar test
  int ransac_rejected = 0;        ///< epipolar outliers (RANSAC's or the given motion's)
  int spacing_rejected = 0;       ///< tracks dropped for crowding a longer track
  int undistort_failed = 0;       ///< features dropped because undistortion did not converge
  std::array<int, kFeatureChannelCount> new_per_channel{};  ///< new detections by channel
};

/// The images of one frame; dop/aop may be null in gray-only mode. All the camera's size.
struct FeatureImages {
  const ImageU8* gray = nullptr;
  const ImageU8* dop = nullptr;  ///< eq. 3 mapping (required when use_dop or use_aop)
  const ImageU8* aop = nullptr;  ///< eq. 5 mapping (required when use_aop)
};

/// The camera's motion since the previous frame, as far as the caller knows it.
struct CameraMotionPrior {
  SE3 T_cprev_ccur;               ///< pose of this frame's camera in the previous frame's
  bool translation_known = true;  ///< false: only the rotation is known (a gyro prediction)
};

class FeatureTracker {
 public:
  /// Throws ConfigError for an invalid camera or configuration.
  FeatureTracker(const PinholeRadtanCamera& camera, const FeatureTrackerConfig& config);
  ~FeatureTracker();
  FeatureTracker(const FeatureTracker&) = delete;
  FeatureTracker& operator=(const FeatureTracker&) = delete;

  /// Processes one frame. `motion`: what the caller knows of the camera's motion since the
  /// previous frame (an IMU prediction; the ground truth in lpvimo_track). Given, the outlier
  /// test (config.ransac) uses it instead of the fundamental-matrix RANSAC, which needs 8
  /// tracks, for any number of tracks (threshold ransac_threshold_px at ransac_focal_px): the
  /// distance from that motion's epipolar lines (known_motion_distance), or with the rotation
  /// alone the 2-point test of rotation_aided_inliers. Throws InputError (naming the stamp) for
  /// a stamp that does not increase, a missing image the configuration needs, a size different
  /// from the camera's, or a motion that is not finite.
  FeatureFrame track(TimeNs stamp_ns, const FeatureImages& images,
                     const std::optional<CameraMotionPrior>& motion = std::nullopt);

  const FeatureTrackerConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lpvimo
