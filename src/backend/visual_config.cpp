#include "lpvimo/backend/visual_config.hpp"

#include "../aiding/positive_key.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {

VisualConfig VisualConfig::load(const ConfigReader& s) {
  VisualConfig c;
  if (s.has("tracker")) c.tracker = FeatureTrackerConfig::load(s.section("tracker"));
  s.get("gyro_aided_outliers", c.gyro_aided_outliers);
  s.get("test_rotation_from_gyro", c.test_rotation_from_gyro);
  read_positive(s, "pixel_sigma_px", c.pixel_sigma_px);
  if (s.has("loss")) c.loss = RobustLossConfig::load(s.section("loss"));
  read_positive(s, "min_observations", c.min_observations);
  if (c.min_observations < 2) throw ConfigError(s.where("min_observations") + ": must be >= 2");
  read_positive(s, "max_landmarks", c.max_landmarks);
  read_positive(s, "outlier_sigma", c.outlier_sigma);
  read_positive(s, "max_frame_offset_s", c.max_frame_offset_s);
  s.get("zero_velocity_update", c.zero_velocity_update);
  read_positive(s, "zupt_max_motion_px", c.zupt_max_motion_px);
  read_positive(s, "zupt_motion_quantile", c.zupt_motion_quantile);
  if (c.zupt_motion_quantile > 1.0) {
    throw ConfigError(s.where("zupt_motion_quantile") + ": must be in (0, 1]");
  }
  read_positive(s, "zupt_min_features", c.zupt_min_features);
  read_positive(s, "zupt_max_acc_change_mps2", c.zupt_max_acc_change_mps2);
  read_non_negative(s, "zupt_acc_noise_sigmas", c.zupt_acc_noise_sigmas);
  read_positive(s, "zupt_max_speed_mps", c.zupt_max_speed_mps);
  read_positive(s, "zupt_sigma_mps", c.zupt_sigma_mps);
  read_positive(s, "blind_after_s", c.blind_after_s);
  read_non_negative(s, "marginalize_min_parallax_rad", c.marginalize_min_parallax_rad);
  if (s.has("velocity_check")) {
    const ConfigReader r = s.section("velocity_check");
    VisualConfig::VelocityCheck& v = c.velocity_check;
    r.get("enabled", v.enabled);
    read_positive(r, "interval_s", v.interval_s);
    read_positive(r, "max_sigma_mps", v.max_sigma_mps);
    read_positive(r, "max_correction_mps", v.max_correction_mps);
    read_positive(r, "min_correction_mps", v.min_correction_mps);
    if (!(v.min_correction_mps <= v.max_correction_mps)) {
      throw ConfigError(r.where("min_correction_mps") + " must be ≤ max_correction_mps");
    }
    read_non_negative(r, "min_chi2", v.min_chi2);
    read_positive(r, "min_tracks", v.solver.min_tracks);
    read_positive(r, "huber_rad", v.solver.huber_rad);
    read_positive(r, "outlier_rad", v.solver.outlier_rad);
    read_positive(r, "iterations", v.solver.iterations);
  }
  if (s.has("triangulation")) {
    const ConfigReader t = s.section("triangulation");
    read_non_negative(t, "min_parallax_rad", c.triangulation.min_parallax_rad);
    read_positive(t, "min_depth_m", c.triangulation.min_depth_m);
    read_positive(t, "max_depth_m", c.triangulation.max_depth_m);
    read_positive(t, "max_error_rad", c.triangulation.max_error_rad);
    if (!(c.triangulation.max_depth_m > c.triangulation.min_depth_m)) {
      throw ConfigError(t.where("max_depth_m") + ": must be > min_depth_m");
    }
  }
  return c;
}

}  // namespace lpvimo
