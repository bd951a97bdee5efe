#include "lpvimo/backend/estimator_config.hpp"

#include <functional>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {
namespace {
void require_positive(const ConfigReader& r, const std::string& key, double v) {
  if (!(v > 0.0)) throw ConfigError(r.where(key) + " must be > 0");
}
// A noise scale beyond 10³ leaves the IMU factors no weight (and at 1e308 overflows them).
void require_scale(const ConfigReader& r, const std::string& key, double v) {
  if (!(v > 0.0 && v <= 1e3)) throw ConfigError(r.where(key) + " must be in (0, 10^3]");
}

// The values the estimator's structure depends on; `where` names a key in the message.
void check_structure(const EstimatorConfig& c,
                     const std::function<std::string(const std::string&)>& where) {
  const auto fail = [&where](const std::string& key, const std::string& rule, double value) {
    throw ConfigError(where(key) + " must be " + rule + " (got " + message_number(value) + ")");
  };
  if (c.window.size < 2) fail("window.size", "≥ 2", c.window.size);
  if (c.window.max_iterations < 1) fail("window.max_iterations", "≥ 1", c.window.max_iterations);
  // The upper bounds keep the state clock's ns arithmetic in range and its work finite (a 1 MHz
  // state clock, or a window of 1e308 s, ran for hours).
  if (!(c.state_rate_hz > 0.0 && c.state_rate_hz <= 1000.0)) {
    fail("state_rate_hz", "in (0, 1000] Hz", c.state_rate_hz);
  }
  if (!(c.static_window_s > 0.0 && c.static_window_s <= 600.0)) {
    fail("static_window_s", "in (0, 600] s", c.static_window_s);
  }
  if (!c.allow_moving_start && c.static_window_s < c.static_init.min_duration_s) {
    // The window would fail its own duration check at every attempt: never initialized.
    fail("static_window_s",
         "≥ static_init.min_duration_s (" + message_number(c.static_init.min_duration_s) +
             " s) unless allow_moving_start is set",
         c.static_window_s);
  }
  if (!(c.imu_buffer_s > 0.0 && c.imu_buffer_s <= 3600.0)) {
    fail("imu_buffer_s", "in (0, 3600] s", c.imu_buffer_s);
  }
  if (!(c.reorder_tolerance_s >= 0.0 && c.reorder_tolerance_s <= 3600.0)) {
    fail("reorder_tolerance_s", "in [0, 3600] s", c.reorder_tolerance_s);
  }
  if (!(c.max_stamp_lead_s >= c.reorder_tolerance_s && c.max_stamp_lead_s <= 3600.0)) {
    fail("max_stamp_lead_s", "≥ reorder_tolerance_s and ≤ 3600 s", c.max_stamp_lead_s);
  }
}
}  // namespace

InitialPriorConfig InitialPriorConfig::load(const ConfigReader& r) {
  InitialPriorConfig c;
  r.get("position_sigma_m", c.position_sigma_m);
  r.get("yaw_sigma_rad", c.yaw_sigma_rad);
  r.get("tilt_sigma_rad", c.tilt_sigma_rad);
  r.get("velocity_sigma_mps", c.velocity_sigma_mps);
  r.get("acc_bias_sigma_mps2", c.acc_bias_sigma_mps2);
  r.get("gyro_bias_sigma_radps", c.gyro_bias_sigma_radps);
  r.get("reinit_inflation", c.reinit_inflation);
  r.get("gyro_bias_from_window", c.gyro_bias_from_window);
  r.get("acc_bias_from_window", c.acc_bias_from_window);
  for (const auto& [k, v] : {std::pair{"position_sigma_m", c.position_sigma_m},
                             {"yaw_sigma_rad", c.yaw_sigma_rad},
                             {"tilt_sigma_rad", c.tilt_sigma_rad},
                             {"velocity_sigma_mps", c.velocity_sigma_mps},
                             {"acc_bias_sigma_mps2", c.acc_bias_sigma_mps2},
                             {"gyro_bias_sigma_radps", c.gyro_bias_sigma_radps},
                             {"reinit_inflation", c.reinit_inflation}}) {
    require_positive(r, k, v);
  }
  return c;
}

DivergenceConfig DivergenceConfig::load(const ConfigReader& r) {
  DivergenceConfig c;
  r.get("max_speed_mps", c.max_speed_mps);
  r.get("max_acc_bias_mps2", c.max_acc_bias_mps2);
  r.get("max_gyro_bias_radps", c.max_gyro_bias_radps);
  require_positive(r, "max_speed_mps", c.max_speed_mps);
  require_positive(r, "max_acc_bias_mps2", c.max_acc_bias_mps2);
  require_positive(r, "max_gyro_bias_radps", c.max_gyro_bias_radps);
  return c;
}

WindowConfig WindowConfig::load(const ConfigReader& r) {
  WindowConfig c;
  r.get("size", c.size);
  r.get("max_iterations", c.max_iterations);
  r.get("keyframe_time_s", c.keyframe_time_s);
  r.get("lidar_huber_scale", c.lidar_huber_scale);
  require_positive(r, "keyframe_time_s", c.keyframe_time_s);
  require_positive(r, "lidar_huber_scale", c.lidar_huber_scale);
  return c;
}

LidarFrontendConfig LidarFrontendConfig::load(const ConfigReader& r) {
  LidarFrontendConfig c;
  if (r.has("preprocess")) c.preprocess = ScanPreprocessConfig::load(r.section("preprocess"));
  if (r.has("features")) c.features = FeatureConfig::load(r.section("features"));
  if (r.has("map")) c.map = LocalMapConfig::load(r.section("map"));
  if (r.has("registration")) c.registration = RegistrationConfig::load(r.section("registration"));
  r.get("deskew_knots", c.deskew_knots);
  r.get("sweep_duration_s", c.sweep_duration_s);
  r.get("global_map_voxel_m", c.global_map_voxel_m);
  r.get("use_prediction_prior", c.use_prediction_prior);
  r.get("outage_search_radius_m", c.outage_search_radius_m);
  require_positive(r, "outage_search_radius_m", c.outage_search_radius_m);
  if (c.outage_search_radius_m > 100.0) {
    throw ConfigError(r.where("outage_search_radius_m") + " must be ≤ 100 m");
  }
  r.get("outage_track_max_s", c.outage_track_max_s);
  if (!(c.outage_track_max_s >= 0.0 && c.outage_track_max_s <= 20.0)) {
    throw ConfigError(r.where("outage_track_max_s") + " must be in [0, 20] s");
  }
  if (c.deskew_knots < 2) throw ConfigError(r.where("deskew_knots") + " must be ≥ 2");
  require_positive(r, "sweep_duration_s", c.sweep_duration_s);
  require_positive(r, "global_map_voxel_m", c.global_map_voxel_m);
  return c;
}

EstimatorConfig EstimatorConfig::load(const ConfigReader& root) {
  EstimatorConfig c;
  if (root.has("imu")) c.imu = PreintegrationParams::load(root.section("imu"));
  if (root.has("static_init")) {
    const ConfigReader section = root.section("static_init");
    // Gravity is configured once, in imu.gravity_mps2 (the static window's check uses it).
    if (section.has("gravity_mps2")) {
      throw ConfigError(section.where("gravity_mps2") +
                        ": gravity is set once, in imu.gravity_mps2");
    }
    c.static_init = StaticInitParams::load(section);
  }
  c.static_init.gravity_mps2 = c.imu.gravity_mps2;
  root.get("imu_noise_scale", c.imu_noise_scale);
  require_scale(root, "imu_noise_scale", c.imu_noise_scale);
  root.get("acc_noise_scale", c.acc_noise_scale);
  require_scale(root, "acc_noise_scale", c.acc_noise_scale);
  root.get("static_window_s", c.static_window_s);
  root.get("allow_moving_start", c.allow_moving_start);
  if (root.has("initial_prior")) {
    c.initial_prior = InitialPriorConfig::load(root.section("initial_prior"));
  }
  if (root.has("divergence")) c.divergence = DivergenceConfig::load(root.section("divergence"));
  if (root.has("window")) c.window = WindowConfig::load(root.section("window"));
  root.get("use_lidar", c.use_lidar);
  if (root.has("lidar")) c.lidar = LidarFrontendConfig::load(root.section("lidar"));
  root.get("state_rate_hz", c.state_rate_hz);
  root.get("use_magnetometer", c.use_magnetometer);
  if (root.has("magnetometer")) {
    c.magnetometer = MagnetometerAidingConfig::load(root.section("magnetometer"));
  }
  root.get("use_camera", c.use_camera);
  if (root.has("camera")) c.camera = VisualConfig::load(root.section("camera"));
  root.get("use_flow", c.use_flow);
  if (root.has("optical_flow")) c.flow = FlowAidingConfig::load(root.section("optical_flow"));
  root.get("use_range", c.use_range);
  if (root.has("range")) c.range = RangeAidingConfig::load(root.section("range"));
  if (root.has("accelerometer_fault")) {
    c.acc_fault = AccFaultConfig::load(root.section("accelerometer_fault"));
  }
  if (root.has("pose_graph")) c.pose_graph = PoseGraphConfig::load(root.section("pose_graph"));
  if (root.has("non_holonomic")) {
    c.non_holonomic = NonHolonomicConfig::load(root.section("non_holonomic"));
  }
  root.get("reorder_tolerance_s", c.reorder_tolerance_s);
  root.get("imu_buffer_s", c.imu_buffer_s);
  root.get("max_stamp_lead_s", c.max_stamp_lead_s);
  root.check_no_unknown_keys();
  check_structure(c, [&root](const std::string& key) { return root.where(key); });
  return c;
}

void EstimatorConfig::validate() const {
  check_structure(*this,
                  [](const std::string& key) { return "EstimatorConfig: key '" + key + "'"; });
  non_holonomic.validate();  // load() checked a loaded section already
}

EstimatorConfig EstimatorConfig::load_file(const std::string& path,
                                           const std::vector<std::string>& overrides) {
  ConfigReader root = ConfigReader::from_file(path);
  for (const std::string& assignment : overrides) root.set(assignment);
  return load(root);
}

}  // namespace lpvimo
