// The Estimator's camera (docs/backend.md §"Visual landmarks"): each frame is tracked
// (lpvimo/vision/feature_tracker.hpp; for a polarization mosaic on gray, DoP and AoP), attached
// to the window state nearest in time with the IMU's motion from that state to the frame folded
// into the camera extrinsic, and a track seen in enough frames becomes a landmark: triangulated
// on the window's poses, one inverse depth anchored at its first observation's state, one
// reprojection factor per further observation (lpvimo/vision/reprojection_factor.hpp).
// A landmark leaves with its anchor state (marginalized into the prior, or dropped for too
// little parallax), as an outlier, or when a velocity correction re-triangulates it.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "lpvimo/backend/factor.hpp"
#include "lpvimo/backend/health.hpp"
#include "lpvimo/backend/sliding_window.hpp"
#include "lpvimo/backend/visual_config.hpp"
#include "lpvimo/imu/imu_sample.hpp"
#include "lpvimo/imu/preintegration.hpp"
#include "lpvimo/io/dataset.hpp"
#include "lpvimo/io/dataset_calib.hpp"
#include "lpvimo/polarization/polarization_config.hpp"
#include "lpvimo/polarization/polarization_converter.hpp"
#include "lpvimo/vision/feature_tracker.hpp"
#include "lpvimo/vision/pinhole_radtan_camera.hpp"
#include "lpvimo/vision/triangulation.hpp"

namespace lpvimo {

class VisualFusion {
 public:
  /// ConfigError when the tracker wants DoP / AoP images from a camera that is not a
  /// polarization mosaic, or the camera calibration is unusable.
  VisualFusion(const VisualConfig& config, const CameraCalib& calib);

  /// Tracks `frames` (stamps on the IMU clock, in (prev.t, state.t]; called for every new
  /// state, `frames` possibly empty) and adds the observations, landmarks and factors they make.
  /// `prev_estimate` is prev's current value, `predicted` the new state's initial value; `imu`
  /// covers [prev.t, state.t].
  void add_frames(SlidingWindow& window, const WindowState& prev, const NavState& prev_estimate,
                  const WindowState& state, const NavState& predicted,
                  const std::vector<CameraFrame>& frames, const std::vector<ImuSample>& imu,
                  const PreintegrationParams& imu_params, Health& health);
  /// After a solve: removes the landmarks whose inverse depth is not positive or whose largest
  /// whitened residual exceeds outlier_sigma.
  void after_solve(SlidingWindow& window, Health& health);
  /// Before the window marginalizes `oldest`: removes the landmarks anchored there whose
  /// parallax is below marginalize_min_parallax_rad (the rest go into the prior with it) and
  /// forgets what is attached to it.
  void before_marginalize(SlidingWindow& window, const WindowState& oldest, Health& health);
  /// After a reinitialization (the window was cleared); the tracker keeps its tracks.
  void clear();
  /// The per-axis standard deviation of the raw specific force in the static window (noise and
  /// vibration), which the zero-velocity test's IMU part allows for (VisualConfig).
  void set_rest_vibration(const Eigen::Vector3d& acc_std_mps2);

 private:
  struct Observation {
    const WindowState* state = nullptr;
    SE3 T_b_c;  ///< the camera in the state's body frame at the frame's stamp
    Eigen::Vector2d xy = Eigen::Vector2d::Zero();
    bool fused = false;  ///< has its reprojection factor (or is the anchor)
  };
  struct Track {
    std::vector<Observation> obs;  ///< in the window, oldest first
    bool landmark = false;         ///< a window landmark with this id exists
    bool outlier = false;          ///< removed once: never made a landmark again
    bool alive = true;             ///< seen in the last tracked frame
    std::vector<Factor> factors;   ///< its reprojection factors (for the outlier check)
  };

  /// Returns whether the image stood still since the previous frame (zero-velocity test).
  /// R_bprev_bcur: the body's rotation since the previous frame, for the outlier test.
  bool track_frame(const CameraFrame& frame, const std::optional<Eigen::Matrix3d>& R_bprev_bcur,
                   Health& health, std::vector<std::uint64_t>& ids,
                   std::vector<Eigen::Vector2d>& xy);
  /// The gyro's rotation over [t0, t1] with the reference bias (identity for t1 <= t0).
  Eigen::Matrix3d gyro_rotation(const std::vector<ImuSample>& imu, TimeNs t0_ns, TimeNs t1_ns,
                                const PreintegrationParams& imu_params) const;
  /// The track's observations as cameras at the window's current poses.
  static std::vector<BearingView> views_of(const Track& t);
  /// The parallax of the track's landmark (vision/triangulation.hpp parallax_rad) at the
  /// window's current poses and inverse depth.
  static double landmark_parallax_rad(const SlidingWindow& window, std::uint64_t id,
                                      const Track& t);
  /// R_w_b, b_a: the body's attitude at t1 and the accelerometer bias, as estimated.
  bool imu_at_rest(const std::vector<ImuSample>& imu, TimeNs t0_ns, TimeNs t1_ns,
                   const Eigen::Matrix3d& R_w_b, const Eigen::Vector3d& b_a);
  void fuse(SlidingWindow& window, std::uint64_t id, Track& t, Health& health);
  /// Removes the track's landmark with its factors; the track keeps its observations.
  void remove_landmark(SlidingWindow& window, std::uint64_t id, Track& t);
  /// Removes the track's landmark with its factors; the track is not made a landmark again.
  void reject(SlidingWindow& window, std::uint64_t id, Track& t, Health& health);
  /// Velocity recovery of a window without landmarks (VisualConfig::VelocityCheck). Returns
  /// the ids of the landmarks a correction removed (to be triangulated again by the caller).
  std::vector<std::uint64_t> check_velocity(SlidingWindow& window, Health& health);
  /// Blindness bookkeeping at a new state (VisualConfig::blind_after_s).
  void update_blind(const SlidingWindow& window, TimeNs t_ns, bool held_at_rest, Health& health);
  Factor make_factor(SlidingWindow& window, std::uint64_t id, const Observation& anchor,
                     const Observation& o) const;

  VisualConfig cfg_;
  bool mosaic_ = false;
  PolarizationConfig polarization_;
  PolarizedImages images_;
  PinholeRadtanCamera camera_;
  SE3 T_b_c_;
  Eigen::Matrix2d sqrt_info_;
  std::shared_ptr<ceres::LossFunction> loss_;
  std::unique_ptr<FeatureTracker> tracker_;
  // With test_rotation_from_gyro, the gyro-aided test's rotation since the previous frame: the
  // gyro alone with the bias of the first state, accumulated from frame to frame.
  std::optional<Eigen::Vector3d> gyro_bias_ref_;
  Eigen::Matrix3d R_b_since_frame_ = Eigen::Matrix3d::Identity();  // last frame → gyro cursor
  std::optional<TimeNs> gyro_cursor_ns_;
  // The previous frame's body, as propagated then (none since clear(): no rotation to test).
  std::optional<SE3> last_T_w_bf_;
  std::optional<TimeNs> last_frame_ns_;
  std::optional<TimeNs> last_zupt_state_ns_;      // one zero-velocity prior per state
  std::optional<Eigen::Vector3d> rest_f_w_mps2_;  // R_w_b·(f̄ − b_a) at the last rest
  double rest_acc_std_mps2_ = 0.0;                // the static window's noisiest axis, raw samples
  std::optional<TimeNs> constrained_ns_;          // the last state with a landmark or a rest update
  std::optional<TimeNs> last_state_ns_;
  std::optional<TimeNs> last_velocity_check_ns_;
  bool blind_ = false;
  std::map<std::uint64_t, Track> tracks_;
};

}  // namespace lpvimo
