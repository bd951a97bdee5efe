#include "lpvimo/io/dataset_calib.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {

namespace {
// A 4×4 extrinsic as 16 numbers (flat or 4 rows) or as EuRoC's {cols, rows, data} mapping.
SE3 read_transform(const ConfigReader& s, const std::string& key) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  try {
    s.get(key, m);
  } catch (const ConfigError&) {
    const ConfigReader sec = s.section(key);
    std::vector<double> data;
    int rows = 4, cols = 4;
    sec.get("rows", rows);
    sec.get("cols", cols);
    sec.require("data", data);
    if (rows != 4 || cols != 4 || data.size() != 16) {
      throw ConfigError(s.where(key) + ": expected a 4×4 matrix (16 numbers)");
    }
    for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = data[static_cast<std::size_t>(i)];
  }
  // SE3::from_matrix orthonormalizes and ignores the bottom row: a transposed (column-major)
  // or garbage matrix would pass as a plausible rotation. The tolerance leaves room for values
  // written with 6-7 significant digits.
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double orthogonality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!m.allFinite() || (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6 ||
      !(orthogonality <= 1e-3) || !(R.determinant() > 0.0)) {
    throw ConfigError(s.where(key) +
                      ": not a rigid transform (bottom row [0 0 0 1], an orthonormal rotation "
                      "with det +1, row-major)");
  }
  return SE3::from_matrix(m);
}

SensorCalib read_base(const ConfigReader& s) {
  SensorCalib c;
  for (const char* key : {"T_B_S", "T_BS"}) {
    if (s.has(key)) c.T_b_s = read_transform(s, key);
  }
  s.get("time_offset_s", c.time_offset_s);
  s.get("rate_hz", c.rate_hz);
  // Beyond these the stamp arithmetic (ns, int64) overflows; no sensor is that far off or slow.
  if (!(std::abs(c.time_offset_s) <= 1e4)) {
    throw ConfigError(s.where("time_offset_s") + ": must be within ±10⁴ s");
  }
  if (!(c.rate_hz == 0.0 || (c.rate_hz >= 1e-3 && c.rate_hz <= 1e6))) {
    throw ConfigError(s.where("rate_hz") + ": must be in [10⁻³, 10⁶] Hz (or absent)");
  }
  return c;
}

// A noise or size that is stated must be finite, ≥ 0 and at most `max`: a negative noise was
// used as given, a 1e308 one overflowed the covariances.
void check_nonnegative(const ConfigReader& s, const char* key, double value, double max) {
  if (!(value >= 0.0 && value <= max)) {
    throw ConfigError(s.where(key) + ": must be in [0, " + message_number(max) + "]");
  }
}

// A strict file's `type` must name the sensor kind its key stands for (a block copied under
// the wrong name would otherwise be read as that sensor).
void check_type(const ConfigReader& s, bool strict, const char* expected) {
  std::string type;
  s.get("type", type);
  if (strict && !type.empty() && type != expected) {
    throw ConfigError(s.where("type") + ": '" + type + "', this sensor is a " + expected);
  }
}

// The reference of the body frame and of the clock (docs/conventions.md) cannot be moved:
// an offset or extrinsic here would be read and silently ignored.
void require_reference_clock(const ConfigReader& s, const SensorCalib& c, const char* what) {
  if (c.time_offset_s != 0.0) {
    throw ConfigError(s.where("time_offset_s") + ": " + what +
                      " is on the IMU clock, the reference (t_imu = t_sensor + offset); give "
                      "the other sensors' offsets relative to it");
  }
}

void write_base(std::ostream& o, const std::string& name, const std::string& type,
                const SensorCalib& c) {
  const Eigen::Matrix4d m = c.T_b_s.matrix();
  o << "  " << name << ":\n    type: " << type << "\n    T_B_S:\n";
  for (int r = 0; r < 4; ++r) {
    o << "      - [" << m(r, 0) << ", " << m(r, 1) << ", " << m(r, 2) << ", " << m(r, 3) << "]\n";
  }
  o << "    time_offset_s: " << c.time_offset_s << "\n    rate_hz: " << c.rate_hz << "\n";
}

// A YAML double-quoted scalar: backslash, quote and control characters escaped, so any text
// reads back unchanged.
std::string yaml_quoted(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

void write_vec(std::ostream& o, const std::string& key, const double* v, int n) {
  o << "    " << key << ": [";
  for (int i = 0; i < n; ++i) o << (i ? ", " : "") << v[i];
  o << "]\n";
}
}  // namespace

DatasetCalib DatasetCalib::load(const ConfigReader& root) {
  DatasetCalib c;
  c.format.clear();
  root.get("format", c.format);
  root.get("gravity", c.gravity_mps2);
  if (!(c.gravity_mps2 > 0.0 && c.gravity_mps2 <= 100.0)) {
    throw ConfigError(root.where("gravity") + ": must be in (0, 100] m/s^2");
  }
  root.get("notes", c.notes);
  const bool strict = c.format == "lpvimo-dataset-1";
  if (!c.format.empty() && !strict) {
    throw ConfigError(root.where("format") + ": unknown format '" + c.format + "'");
  }
  if (!root.has("sensors")) {
    if (strict) throw ConfigError(root.where("sensors") + ": missing");
    return c;
  }
  const ConfigReader sensors = root.section("sensors");
  if (sensors.has("imu0")) {
    const ConfigReader s = sensors.section("imu0");
    check_type(s, strict, "imu");
    ImuCalib i;
    i.base = read_base(s);
    require_reference_clock(s, i.base, "imu0");
    if (!i.base.T_b_s.matrix().isIdentity(1e-9)) {
      throw ConfigError(s.where("T_B_S") +
                        ": the body frame is the IMU's (docs/conventions.md), so imu0's T_B_S "
                        "must be the identity; give the other sensors' extrinsics relative to it");
    }
    s.get("gyroscope_noise_density", i.gyroscope_noise_density);
    s.get("gyroscope_random_walk", i.gyroscope_random_walk);
    s.get("accelerometer_noise_density", i.accelerometer_noise_density);
    s.get("accelerometer_random_walk", i.accelerometer_random_walk);
    check_nonnegative(s, "gyroscope_noise_density", i.gyroscope_noise_density, 10.0);
    check_nonnegative(s, "gyroscope_random_walk", i.gyroscope_random_walk, 10.0);
    check_nonnegative(s, "accelerometer_noise_density", i.accelerometer_noise_density, 100.0);
    check_nonnegative(s, "accelerometer_random_walk", i.accelerometer_random_walk, 100.0);
    c.imu = i;
  }
  if (sensors.has("cam0")) {
    const ConfigReader s = sensors.section("cam0");
    check_type(s, strict, "camera");
    CameraCalib k;
    k.base = read_base(s);
    std::vector<double> v;
    s.get("resolution", v);
    if (!v.empty() &&
        (v.size() != 2 || !(v[0] >= 1.0 && v[1] >= 1.0) || !(v[0] <= 65535.0 && v[1] <= 65535.0) ||
         v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]))) {
      throw ConfigError(s.where("resolution") +
                        ": [width, height] in whole pixels (1..65535) expected");
    }
    if (v.size() == 2) {
      k.width = static_cast<int>(v[0]);
      k.height = static_cast<int>(v[1]);
    }
    v.clear();
    s.get("intrinsics", v);
    if (!v.empty() && v.size() != 4)
      throw ConfigError(s.where("intrinsics") + ": [fx, fy, cx, cy] expected");
    if (v.size() == 4) std::copy(v.begin(), v.end(), k.intrinsics.begin());
    s.get("distortion_model", k.distortion_model);
    // The front end models radial-tangential distortion only: any other model (a fisheye's
    // equidistant, say) would be undistorted with the wrong equations.
    if (k.distortion_model == "radtan" || k.distortion_model == "plumb_bob") {
      k.distortion_model = "radial-tangential";
    }
    if (k.distortion_model != "none" && k.distortion_model != "radial-tangential") {
      throw ConfigError(s.where("distortion_model") + ": '" + k.distortion_model +
                        "' is not supported (none or radial-tangential)");
    }
    s.get("distortion_coefficients", k.distortion);
    s.get("polarization_mosaic", k.polarization_mosaic);
    v.clear();
    s.get("polarizer_pattern_deg", v);
    if (!v.empty() && v.size() != 4)
      throw ConfigError(s.where("polarizer_pattern_deg") + ": 4 angles expected");
    for (const double angle : v) {  // whole degrees: they are cast to int for the pattern
      if (!(angle == 0.0 || angle == 45.0 || angle == 90.0 || angle == 135.0)) {
        throw ConfigError(s.where("polarizer_pattern_deg") +
                          ": each angle must be 0, 45, 90 or 135 deg");
      }
    }
    if (v.size() == 4) std::copy(v.begin(), v.end(), k.polarizer_pattern_deg.begin());
    s.get("exposure_s", k.exposure_s);
    check_nonnegative(s, "exposure_s", k.exposure_s, 10.0);
    c.cam = k;
  }
  if (sensors.has("lidar0")) {
    const ConfigReader s = sensors.section("lidar0");
    check_type(s, strict, "lidar");
    LidarCalib l;
    l.base = read_base(s);
    s.get("rings", l.rings);
    s.get("min_elevation_deg", l.min_elevation_deg);
    s.get("max_elevation_deg", l.max_elevation_deg);
    s.get("azimuth_step_deg", l.azimuth_step_deg);
    s.get("range_noise_m", l.range_noise_m);
    s.get("max_range_m", l.max_range_m);
    if (l.rings < 1 || l.rings > 1024)
      throw ConfigError(s.where("rings") + ": must be in [1, 1024]");
    if (!(std::abs(l.min_elevation_deg) <= 90.0 && std::abs(l.max_elevation_deg) <= 90.0 &&
          l.min_elevation_deg <= l.max_elevation_deg)) {
      throw ConfigError(s.where("min_elevation_deg") +
                        ": the elevations must lie in [-90, 90] deg, min ≤ max");
    }
    check_nonnegative(s, "azimuth_step_deg", l.azimuth_step_deg, 360.0);
    check_nonnegative(s, "range_noise_m", l.range_noise_m, 100.0);
    check_nonnegative(s, "max_range_m", l.max_range_m, 1e5);
    c.lidar = l;
  }
  if (sensors.has("mag0")) {
    const ConfigReader s = sensors.section("mag0");
    check_type(s, strict, "magnetometer");
    MagCalib m;
    m.base = read_base(s);
    s.get("hard_iron_uT", m.hard_iron_uT);
    std::vector<double> v;
    s.get("soft_iron", v);
    if (!v.empty() && v.size() != 9)
      throw ConfigError(s.where("soft_iron") + ": 9 numbers expected");
    for (std::size_t i = 0; i < v.size(); ++i)
      m.soft_iron(static_cast<int>(i / 3), static_cast<int>(i % 3)) = v[i];
    s.get("noise_uT", m.noise_uT);
    s.get("field_uT", m.field_uT);
    s.get("declination_deg", m.declination_deg);
    s.get("inclination_deg", m.inclination_deg);
    check_nonnegative(s, "noise_uT", m.noise_uT, 1e4);
    check_nonnegative(s, "field_uT", m.field_uT, 1e4);  // 0 = not stated; the Earth's: 25-65
    if (!(std::abs(m.declination_deg) <= 180.0)) {
      throw ConfigError(s.where("declination_deg") + ": must be in [-180, 180] deg");
    }
    if (!(std::abs(m.inclination_deg) <= 90.0)) {
      throw ConfigError(s.where("inclination_deg") + ": must be in [-90, 90] deg");
    }
    if (!m.hard_iron_uT.allFinite() || m.hard_iron_uT.cwiseAbs().maxCoeff() > 1e5 ||
        !m.soft_iron.allFinite() || !(std::abs(m.soft_iron.determinant()) > 1e-12)) {
      throw ConfigError(s.where("soft_iron") +
                        ": hard_iron_uT and soft_iron must be finite, soft_iron invertible");
    }
    c.mag = m;
  }
  if (sensors.has("flow0")) {
    const ConfigReader s = sensors.section("flow0");
    check_type(s, strict, "optical_flow");
    FlowCalib f;
    f.base = read_base(s);
    std::string meas;
    s.get("measurement", meas);
    if (!meas.empty() && meas != "angular" && meas != "velocity_height") {
      throw ConfigError(s.where("measurement") + ": 'angular' or 'velocity_height' expected");
    }
    f.angular = meas == "angular";
    f.measurement_stated = !meas.empty();
    s.get("velocity_noise_mps", f.velocity_noise_mps);
    s.get("height_noise_m", f.height_noise_m);
    s.get("angular_noise_radps", f.angular_noise_radps);
    s.get("min_quality", f.min_quality);
    check_nonnegative(s, "velocity_noise_mps", f.velocity_noise_mps, 100.0);
    check_nonnegative(s, "height_noise_m", f.height_noise_m, 100.0);
    check_nonnegative(s, "angular_noise_radps", f.angular_noise_radps, 100.0);
    c.flow = f;
  }
  if (sensors.has("range0")) {
    const ConfigReader s = sensors.section("range0");
    check_type(s, strict, "range");
    RangeCalib r;
    r.base = read_base(s);
    for (const char* key : {"direction_S", "direction_s"}) s.get(key, r.direction_s);
    s.get("noise_m", r.noise_m);
    check_nonnegative(s, "noise_m", r.noise_m, 100.0);
    c.range = r;
  }
  if (sensors.has("state_groundtruth_estimate0")) {
    const ConfigReader s = sensors.section("state_groundtruth_estimate0");
    check_type(s, strict, "ground_truth");
    c.ground_truth = read_base(s);
    require_reference_clock(s, *c.ground_truth, "the ground truth");
  }
  if (strict) root.check_no_unknown_keys();
  return c;
}

std::string DatasetCalib::to_yaml() const {
  std::ostringstream o;
  o << std::setprecision(12);
  o << "# lpvimo dataset calibration (docs/dataset-format.md). T_B_S maps sensor points into the\n"
       "# body (IMU) frame, row-major 4x4; t_imu = t_sensor + time_offset_s.\n";
  o << "format: lpvimo-dataset-1\ngravity: " << gravity_mps2 << "\n";
  if (!notes.empty()) o << "notes: " << yaml_quoted(notes) << "\n";
  const bool any = imu || cam || lidar || mag || flow || range || ground_truth;
  o << (any ? "sensors:\n" : "sensors: {}\n");  // a bare "sensors:" would read back as null
  if (imu) {
    write_base(o, "imu0", "imu", imu->base);
    o << "    gyroscope_noise_density: " << imu->gyroscope_noise_density
      << "  # rad/s/sqrt(Hz)\n    gyroscope_random_walk: " << imu->gyroscope_random_walk
      << "  # rad/s^2/sqrt(Hz)\n    accelerometer_noise_density: "
      << imu->accelerometer_noise_density
      << "  # m/s^2/sqrt(Hz)\n    accelerometer_random_walk: " << imu->accelerometer_random_walk
      << "  # m/s^3/sqrt(Hz)\n";
  }
  if (cam) {
    write_base(o, "cam0", "camera", cam->base);
    o << "    resolution: [" << cam->width << ", " << cam->height << "]\n";
    write_vec(o, "intrinsics", cam->intrinsics.data(), 4);
    o << "    distortion_model: " << cam->distortion_model << "\n";
    write_vec(o, "distortion_coefficients", cam->distortion.data(),
              static_cast<int>(cam->distortion.size()));
    o << "    polarization_mosaic: " << (cam->polarization_mosaic ? "true" : "false") << "\n";
    write_vec(o, "polarizer_pattern_deg", cam->polarizer_pattern_deg.data(), 4);
    o << "    exposure_s: " << cam->exposure_s << "\n";
  }
  if (lidar) {
    write_base(o, "lidar0", "lidar", lidar->base);
    o << "    rings: " << lidar->rings << "\n    min_elevation_deg: " << lidar->min_elevation_deg
      << "\n    max_elevation_deg: " << lidar->max_elevation_deg
      << "\n    azimuth_step_deg: " << lidar->azimuth_step_deg
      << "\n    range_noise_m: " << lidar->range_noise_m
      << "\n    max_range_m: " << lidar->max_range_m << "\n";
  }
  if (mag) {
    write_base(o, "mag0", "magnetometer", mag->base);
    write_vec(o, "hard_iron_uT", mag->hard_iron_uT.data(), 3);
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> S = mag->soft_iron;
    write_vec(o, "soft_iron", S.data(), 9);
    o << "    noise_uT: " << mag->noise_uT << "\n    field_uT: " << mag->field_uT
      << "\n    declination_deg: " << mag->declination_deg
      << "\n    inclination_deg: " << mag->inclination_deg << "\n";
  }
  if (flow) {
    write_base(o, "flow0", "optical_flow", flow->base);
    o << "    measurement: " << (flow->angular ? "angular" : "velocity_height") << '\n';
    if (flow->angular) {
      o << "    angular_noise_radps: " << flow->angular_noise_radps << '\n';
    } else {
      o << "    velocity_noise_mps: " << flow->velocity_noise_mps
        << "\n    height_noise_m: " << flow->height_noise_m << '\n';
    }
    o << "    min_quality: " << flow->min_quality << "\n";
  }
  if (range) {
    write_base(o, "range0", "range", range->base);
    write_vec(o, "direction_S", range->direction_s.data(), 3);
    o << "    noise_m: " << range->noise_m << "\n";
  }
  if (ground_truth) write_base(o, "state_groundtruth_estimate0", "ground_truth", *ground_truth);
  return o.str();
}

}  // namespace lpvimo
