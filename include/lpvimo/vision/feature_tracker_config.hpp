// Settings of the polarized feature front end (defaults: LVI-SAM's feature_tracker).
#pragma once

namespace lpvimo {

class ConfigReader;

/// Detection, KLT and RANSAC settings. Gray-only (the LVI-SAM baseline) = use_dop and use_aop
/// both false; everything else is the same code.
struct FeatureTrackerConfig {
  int max_features = 150;         ///< max_cnt: tracked + new features per frame
  double min_distance_px = 20.0;  ///< minimum distance between features (all channels), px
  double quality_level = 0.01;    ///< Shi-Tomasi quality relative to the image's best corner
  bool use_dop = true;            ///< detect (and track) corners on the DoP image too
  bool use_aop = true;            ///< detect (and track) corners on the AoP cos/sin images too
  double aop_min_dop = 0.05;      ///< AoP corners only where DoP ≥ this (AoP is noise below)
  /// > 0: the AoP cos/sin images weighted by min(1, gain·DoP) (docs/vision.md); 0 = unweighted
  double aop_dop_gain = 5.0;
  bool equalize_gray = true;    ///< CLAHE (clip 3, 8×8 tiles) on gray before use (LVI-SAM)
  int klt_window_px = 21;       ///< KLT window side, px
  bool klt_with_gray = true;    ///< KLT of DoP / AoP features on (gray, own image) jointly
  int klt_pyramid_levels = 3;   ///< KLT pyramid levels above the base image
  int klt_max_iterations = 30;  ///< KLT iterations per level
  double klt_epsilon = 0.01;    ///< KLT convergence threshold, px
  /// > 0: each track is tracked back from the new frame to the previous one and dropped when it
  /// does not return within this distance (forward-backward check), px; 0 = no check
  double klt_backward_max_px = 0.0;
  int border_px = 1;                 ///< tracks closer than this to the border are dropped
  bool ransac = true;                ///< fundamental-matrix RANSAC between consecutive frames
  double ransac_threshold_px = 1.0;  ///< epipolar distance at the virtual focal length, px
  double ransac_confidence = 0.99;   ///< RANSAC confidence
  double ransac_focal_px = 460.0;    ///< virtual focal length the threshold refers to, px

  /// Throws ConfigError for out-of-range values.
  void validate() const;
  /// Every member is an optional key of the same name.
  static FeatureTrackerConfig load(const ConfigReader& reader);
};

}  // namespace lpvimo
