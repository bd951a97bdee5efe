// Settings of the visual part of the Estimator (config section `camera`, docs/configuration.md):
// the feature front end and how its tracks become landmarks with reprojection factors in the
// window (docs/backend.md §"Visual landmarks").
#pragma once

#include "lpvimo/aiding/robust_loss.hpp"
#include "lpvimo/vision/feature_tracker_config.hpp"
#include "lpvimo/vision/triangulation.hpp"
#include "lpvimo/vision/velocity_from_tracks.hpp"

namespace lpvimo {

class ConfigReader;

struct VisualConfig {
  FeatureTrackerConfig tracker;  ///< section `tracker` (gray-only: use_dop, use_aop false)
  /// Give the tracker the IMU's rotation since the previous frame, so that its outlier test
  /// is the gyro-aided 2-point test (works from 3 tracks) instead of the F-RANSAC.
  bool gyro_aided_outliers = true;
  /// That rotation from the gyro alone (bias of the first state) instead of the window's
  /// estimates; off by default: better in flight, worse on the ground (docs/results.md
  /// §"A multirotor in the hall").
  bool test_rotation_from_gyro = false;
  double pixel_sigma_px = 1.0;          ///< σ of a reprojection residual [px]
  RobustLossConfig loss{"huber", 2.0};  ///< section `loss`, in units of pixel_sigma_px
  int min_observations = 3;  ///< frames of a track in the window before it becomes a landmark
  int max_landmarks = 120;   ///< landmarks in the window at most (solve time bound)
  /// After each solve, a landmark with a residual above this many σ (or a non-positive inverse
  /// depth) is removed with its factors and its track is not used again.
  double outlier_sigma = 5.0;
  /// A frame is attached to the window state nearest in time, at most this far from it [s].
  double max_frame_offset_s = 0.06;
  TriangulationConfig triangulation;  ///< section `triangulation`
  /// Standing still, seen by camera and IMU together: at least zupt_min_features tracks moved
  /// by less than zupt_max_motion_px since the previous frame at the zupt_motion_quantile of
  /// their motions (0.5: the median; a lower quantile asks only that some tracks stand still,
  /// for scenes whose weak corners jitter by tenths of a pixel at rest), the mean specific force
  /// over that interval is within zupt_max_acc_change_mps2 of the last rest's, carried into the
  /// present body frame by the estimated attitudes (the first still frame sets it; on a vibrating
  /// IMU, e.g. a drone with its motors running, within zupt_acc_noise_sigmas σ of the difference of
  /// two such means that the static window's vibration makes, when that is more), and the state's
  /// current velocity is below zupt_max_speed_mps: the frame's state gets a zero-velocity prior of
  /// σ zupt_sigma_mps. Without it nothing holds the position at rest (no parallax, no landmarks).
  /// The image alone cannot tell rest from slow motion past far features, the IMU alone rest from
  /// constant velocity, and both together not from cruising past far features: hence the speed
  /// bound.
  bool zero_velocity_update = true;
  double zupt_max_motion_px = 0.15;
  double zupt_motion_quantile = 0.5;
  int zupt_min_features = 10;
  double zupt_max_acc_change_mps2 = 0.05;
  double zupt_acc_noise_sigmas = 4.0;
  double zupt_max_speed_mps = 0.1;
  double zupt_sigma_mps = 0.01;
  /// A landmark whose anchor state leaves the window is marginalized into the prior with it
  /// when its parallax (over its observations, at the current estimates) is at least this,
  /// and dropped otherwise: a depth from a short baseline is too poorly linearized to freeze
  /// (docs/backend.md §"Visual landmarks"). 0 marginalizes all [rad].
  double marginalize_min_parallax_rad = 0.05;
  /// The camera is "blind" when for this long no landmark was in the window and no
  /// zero-velocity update held a state: the estimate then runs on the other sensors (or the
  /// IMU alone), and the camera's status is degraded until a landmark returns [s].
  double blind_after_s = 3.0;
  /// The velocity check (docs/backend.md §"Visual landmarks", item 8): at most once per
  /// interval_s the window's velocity error is estimated from its tracks alone, their depths
  /// free (vision/velocity_from_tracks.hpp). Where the window disagrees with its own tracks —
  /// in the directions the tracks determine to σ ≤ max_sigma_mps, by at least
  /// min_correction_mps and a likelihood ratio of min_chi2 σ², by at most max_correction_mps —
  /// the correction is applied to the window (SlidingWindow::shift_velocity), kept as a prior
  /// on the newest velocity, and the landmarks are triangulated again on the corrected poses.
  struct VelocityCheck {
    bool enabled = false;  ///< on in configs/vio.yaml
    double interval_s = 1.0;
    double max_sigma_mps = 0.2;
    double min_correction_mps = 0.3;
    double min_chi2 = 100.0;
    double max_correction_mps = 5.0;
    VelocityFromTracksConfig solver;  ///< min_tracks, huber_rad, outlier_rad, iterations
  };
  VelocityCheck velocity_check;  ///< section `velocity_check`
  static VisualConfig load(const ConfigReader& section);
};

}  // namespace lpvimo
