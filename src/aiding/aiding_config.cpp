#include "lpvimo/aiding/aiding_config.hpp"

#include "lpvimo/io/config_reader.hpp"
#include "positive_key.hpp"

namespace lpvimo {
namespace {

template <typename T>
void load_section(const ConfigReader& s, const char* key, T& out) {
  if (s.has(key)) out = T::load(s.section(key));
}

}  // namespace

MagnetometerAidingConfig MagnetometerAidingConfig::load(const ConfigReader& s) {
  MagnetometerAidingConfig c;
  s.get("enabled", c.enabled);
  read_positive(s, "heading_noise_deg", c.heading_noise_deg);
  read_non_negative(s, "disturbance_inflation", c.disturbance_inflation);
  read_positive(s, "static_window_s", c.static_window_s);
  load_section(s, "gate", c.gate);
  load_section(s, "loss", c.loss);
  return c;
}

FlowAidingConfig FlowAidingConfig::load(const ConfigReader& s) {
  FlowAidingConfig c;
  s.get("enabled", c.enabled);
  read_positive(s, "angular_noise_radps", c.angular_noise_radps);
  read_positive(s, "velocity_noise_mps_per_m", c.velocity_noise_mps_per_m);
  read_positive(s, "min_velocity_noise_mps", c.min_velocity_noise_mps);
  s.get("noise_from_calibration", c.noise_from_calibration);
  s.get("distance_from_state", c.distance_from_state);
  s.get("estimate_scale", c.estimate_scale);
  read_positive(s, "initial_scale", c.initial_scale);
  read_positive(s, "scale_prior_sigma", c.scale_prior_sigma);
  read_positive(s, "scale_random_walk_per_sqrt_s", c.scale_random_walk_per_sqrt_s);
  read_non_negative(s, "frame_period_s", c.frame_period_s);
  read_positive(s, "max_dropped_frames", c.max_dropped_frames);
  load_section(s, "gate", c.gate);
  load_section(s, "loss", c.loss);
  return c;
}

RangeAidingConfig RangeAidingConfig::load(const ConfigReader& s) {
  RangeAidingConfig c;
  s.get("enabled", c.enabled);
  read_positive(s, "noise_m", c.noise_m);
  s.get("offset_m", c.offset_m);
  read_non_negative(s, "min_range_m", c.min_range_m);
  read_positive(s, "max_range_m", c.max_range_m);
  read_positive(s, "max_tilt_deg", c.max_tilt_deg);
  if (c.max_tilt_deg > 90.0) throw ConfigError(s.where("max_tilt_deg") + ": must be ≤ 90");
  if (c.max_range_m <= c.min_range_m) {
    throw ConfigError(s.where("max_range_m") + ": must be > min_range_m");
  }
  load_section(s, "ground", c.ground);
  load_section(s, "loss", c.loss);
  return c;
}

}  // namespace lpvimo
