#include "lpvimo/sim/scene_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {

namespace {
std::mt19937_64 sensor_rng(std::uint64_t seed, std::uint64_t k) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(k)};
  return std::mt19937_64(seq);
}

// A trajectory cut at t_end (the IMU is simulated only as far as the run goes).
class TruncatedTrajectory : public Trajectory {
 public:
  TruncatedTrajectory(const Trajectory& full, TimeNs t_end_ns) : full_(full), t_end_ns_(t_end_ns) {}
  TimeNs t_begin_ns() const override { return full_.t_begin_ns(); }
  TimeNs t_end_ns() const override { return t_end_ns_; }
  Kinematics at(TimeNs t_ns) const override { return full_.at(t_ns); }

 private:
  const Trajectory& full_;
  TimeNs t_end_ns_;
};

// The first event of a periodic stream at or after t0, and the following ones.
struct Stream {
  double period_s;
  TimeNs t0_ns;
  long k = 0;
  TimeNs next() const { return t0_ns + s_to_ns(k * period_s); }
};
}  // namespace

SE3 SensorMount::written_T_b_s() const {
  return SE3(so3_exp(calib_rotation_error_rad) * T_b_s.rotation(), T_b_s.translation());
}

SimulationConfig SimulationConfig::defaults() {
  SimulationConfig c;
  c.imu_config.rate_hz = 200.0;
  c.imu_config.initial_acc_bias = Eigen::Vector3d(0.05, -0.03, 0.08);
  c.imu_config.initial_gyro_bias = Eigen::Vector3d(0.002, -0.003, 0.001);
  // VLP-16 on a mast above the IMU, cable to the back (turned −90° about z), slightly tilted.
  c.lidar_mount.T_b_s =
      SE3(rotation_from_rpy(0.008, -0.012, -M_PI / 2), Eigen::Vector3d(0.08, 0.0, 0.32));
  c.lidar_mount.time_offset_s = 0.0025;
  // Camera looking forward and 10° down: optical axes x right, y down, z forward.
  Eigen::Matrix3d R_b_opt;
  R_b_opt << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  c.camera_mount.T_b_s = SE3(R_b_opt * rotation_from_rpy(-10.0 * M_PI / 180.0, 0.004, -0.006),
                             Eigen::Vector3d(0.12, 0.03, 0.15));
  c.camera_mount.time_offset_s = -0.006;
  // Magnetometer mounted backwards on the rear of the rig.
  c.mag_mount.T_b_s = SE3(rotation_from_rpy(0.01, 0.0, M_PI), Eigen::Vector3d(-0.15, 0.02, 0.10));
  c.mag_mount.time_offset_s = 0.001;
  // Flow module under the rig looking down (z_f = −z_b), turned 90° about its axis.
  Eigen::Matrix3d R_b_down;
  R_b_down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  c.flow_mount.T_b_s =
      SE3(R_b_down * rotation_from_rpy(0, 0, M_PI / 2), Eigen::Vector3d(0.10, -0.02, -0.25));
  c.flow_mount.time_offset_s = -0.015;
  return c;
}

SceneSimulator::SceneSimulator(Scene scene, SimulationConfig config)
    : scene_(std::move(scene)), config_(std::move(config)) {
  scene_.rig.gravity_mps2 = config_.imu_config.gravity_mps2;  // a multirotor's thrust balances it
  path_ = std::make_unique<ScenePath>(scene_.waypoints, scene_.world, scene_.rig, 0);
  t_end_ns_ = path_->t_end_ns();
  if (config_.duration_s < 0) throw ConfigError("simulation: duration_s must be ≥ 0");
  for (const SensorMount* m :
       {&config_.lidar_mount, &config_.camera_mount, &config_.mag_mount, &config_.flow_mount}) {
    if (!m->calib_rotation_error_rad.allFinite()) {
      throw ConfigError("simulation: a sensor's calib_rotation_error_rad is not finite");
    }
  }
  if (config_.duration_s > 0) t_end_ns_ = std::min(t_end_ns_, s_to_ns(config_.duration_s));
}

DatasetCalib SceneSimulator::calib() const {
  const SimulationConfig& c = config_;
  DatasetCalib k;
  k.gravity_mps2 = c.imu_config.gravity_mps2;
  k.notes = std::string("lpvimo_sim scene ") + scene_.id + ", seed " + std::to_string(c.seed);
  if (c.imu) {
    ImuCalib i;
    i.base.rate_hz = c.imu_config.rate_hz;
    i.gyroscope_noise_density = c.imu_config.noise.gyro_noise_density;
    i.gyroscope_random_walk = c.imu_config.noise.gyro_bias_random_walk;
    i.accelerometer_noise_density = c.imu_config.noise.acc_noise_density;
    i.accelerometer_random_walk = c.imu_config.noise.acc_bias_random_walk;
    k.imu = i;
  }
  if (c.lidar) {
    LidarCalib l;
    l.base = {c.lidar_mount.written_T_b_s(), c.lidar_mount.time_offset_s, c.lidar_config.rate_hz};
    l.rings = c.lidar_config.rings;
    l.min_elevation_deg = c.lidar_config.min_elevation_deg;
    l.max_elevation_deg = c.lidar_config.max_elevation_deg;
    l.azimuth_step_deg = c.lidar_config.azimuth_step_deg;
    l.range_noise_m = c.lidar_config.range_noise_m;
    l.max_range_m = c.lidar_config.max_range_m;
    k.lidar = l;
  }
  if (c.camera) {
    const PolarizationCameraConfig& p = c.camera_config;
    CameraCalib cam;
    cam.base = {c.camera_mount.written_T_b_s(), c.camera_mount.time_offset_s, p.rate_hz};
    cam.width = p.width;
    cam.height = p.height;
    cam.intrinsics = {p.fx(), p.fx(), 0.5 * p.width - 0.5, 0.5 * p.height - 0.5};
    cam.polarization_mosaic = true;
    cam.polarizer_pattern_deg = p.pattern_deg;
    k.cam = cam;
  }
  if (c.mag) {
    MagCalib m;
    m.base = {c.mag_mount.written_T_b_s(), c.mag_mount.time_offset_s, c.mag_config.rate_hz};
    m.hard_iron_uT = c.mag_config.hard_iron_uT;
    m.soft_iron = c.mag_config.soft_iron;
    m.noise_uT = c.mag_config.noise_uT;
    m.field_uT = c.mag_config.field_uT;
    m.declination_deg = c.mag_config.declination_deg;
    m.inclination_deg = c.mag_config.inclination_deg;
    k.mag = m;
  }
  if (c.flow) {
    FlowCalib f;
    f.base = {c.flow_mount.written_T_b_s(), c.flow_mount.time_offset_s, c.flow_config.rate_hz};
    f.angular = c.flow_config.angular;
    f.velocity_noise_mps = c.flow_config.velocity_noise_mps;
    f.height_noise_m = c.flow_config.height_noise_m;
    f.angular_noise_radps = c.flow_config.angular_noise_radps;
    f.min_quality = c.flow_config.min_quality;
    k.flow = f;
    if (c.flow_config.angular) {
      RangeCalib r;
      r.base = f.base;
      r.direction_s = Eigen::Vector3d(0, 0, 1);
      r.noise_m = c.flow_config.range_noise_m;
      k.range = r;
    }
  }
  k.ground_truth = SensorCalib{SE3(), 0.0, c.gt_rate_hz};
  return k;
}

SimulationStats SceneSimulator::run(DatasetConsumer& out) const {
  const SimulationConfig& c = config_;
  const ScenePath& traj = *path_;
  const TimeNs t0 = traj.t_begin_ns(), t1 = t_end_ns_;
  SimulationStats stats;

  // The IMU over the whole run first (with its true biases for the ground truth).
  ImuSimulatorConfig imu_cfg = c.imu_config;
  imu_cfg.seed = sensor_rng(c.seed, 1)();
  const SimulatedImu imu = ImuSimulator(imu_cfg).simulate(TruncatedTrajectory(traj, t1));
  std::mt19937_64 rng_lidar = sensor_rng(c.seed, 2), rng_cam = sensor_rng(c.seed, 3),
                  rng_mag = sensor_rng(c.seed, 4), rng_flow = sensor_rng(c.seed, 5);
  LidarSimConfig lidar_cfg = c.lidar_config;
  lidar_cfg.intrinsic_seed = sensor_rng(c.seed, 6)();  // this LiDAR's calibration residuals
  const LidarSimulator lidar(lidar_cfg);
  stats.lidar_ring_elevation_error_rad = lidar.ring_elevation_error_rad();
  stats.lidar_ring_range_offset_m = lidar.ring_range_offset_m();
  const PolarizationCamera camera(c.camera_config);
  const TimeNs sweep_ns = s_to_ns(1.0 / c.lidar_config.rate_hz);

  // Streams on the IMU clock; a scan is delivered at its sweep end.
  constexpr TimeNs kNever = std::numeric_limits<TimeNs>::max();
  std::size_t k_imu = 0;
  Stream gt{1.0 / c.gt_rate_hz, t0}, mag{1.0 / c.mag_config.rate_hz, t0},
      flow{1.0 / c.flow_config.rate_hz, t0}, scan{1.0 / c.lidar_config.rate_hz, t0},
      cam{1.0 / c.camera_config.rate_hz, t0};
  auto key = [&](int s) -> TimeNs {
    switch (s) {
      case 0:
        return c.imu && k_imu < imu.noisy.size() && imu.noisy[k_imu].t_ns <= t1
                   ? imu.noisy[k_imu].t_ns
                   : kNever;
      case 1:
        return gt.next() <= t1 ? gt.next() : kNever;
      case 2:
        return c.mag && mag.next() <= t1 ? mag.next() : kNever;
      case 3:
        return c.flow && flow.next() <= t1 ? flow.next() : kNever;
      case 4:
        return c.lidar && scan.next() + sweep_ns <= t1 ? scan.next() + sweep_ns : kNever;
      default:
        return c.camera && cam.next() <= t1 ? cam.next() : kNever;
    }
  };
  auto bias_index = [&](TimeNs t) {
    const double u = ns_to_s(t - t0) * c.imu_config.rate_hz;
    return std::min(imu.acc_bias.size() - 1,
                    static_cast<std::size_t>(std::max(0.0, std::round(u))));
  };
  double next_progress = 0.05;
  while (true) {
    int best = -1;
    TimeNs t_best = kNever;
    for (int s = 0; s < 6; ++s) {
      const TimeNs t = key(s);
      if (t < t_best) {
        t_best = t;
        best = s;
      }
    }
    if (best < 0) break;
    const double t_s = ns_to_s(t_best - t0);
    switch (best) {
      case 0:
        out.on_imu(imu.noisy[k_imu++]);
        ++stats.imu;
        break;
      case 1: {
        GroundTruthSample g;
        g.state = traj.state_at(t_best);
        const std::size_t i = bias_index(t_best);
        g.state.b_a = imu.acc_bias[i];
        g.state.b_g = imu.gyro_bias[i];
        out.on_ground_truth(g);
        ++gt.k;
        ++stats.gt;
        break;
      }
      case 2: {
        const SE3 T_w_m = traj.at(t_best).T_w_b * c.mag_mount.T_b_s;
        out.on_mag(simulate_magnetometer(c.mag_config, scene_.world, T_w_m,
                                         t_best - s_to_ns(c.mag_mount.time_offset_s), rng_mag));
        ++mag.k;
        ++stats.mag;
        break;
      }
      case 3: {
        double range = 0.0;
        const auto f = simulate_flow(
            c.flow_config, scene_.world, traj.at(t_best), c.flow_mount.T_b_s,
            t_best - s_to_ns(c.flow_mount.time_offset_s), t_s, rng_flow, nullptr, &range);
        if (f) {
          out.on_flow(*f);
          ++stats.flow;
          if (c.flow_config.angular) {
            out.on_range({f->t_ns, range});
            ++stats.range;
          }
        } else {
          ++stats.flow_dropouts;
        }
        ++flow.k;
        break;
      }
      case 4: {
        const TimeNs t_start = scan.next();
        LidarScanStats st;
        LidarScan s =
            lidar.sweep(scene_.world, traj, c.lidar_mount.T_b_s, t_start, t0, rng_lidar, &st);
        s.t_ns = t_start - s_to_ns(c.lidar_mount.time_offset_s);
        out.on_lidar(s);
        if (on_lidar_stats) on_lidar_stats(t_start, st);
        stats.lidar_points += static_cast<std::size_t>(st.returns);
        stats.lidar_missed += static_cast<std::size_t>(st.missed);
        ++scan.k;
        ++stats.lidar;
        break;
      }
      default: {
        const SE3 T_w_c = traj.at(t_best).T_w_b * c.camera_mount.T_b_s;
        PolarizationRender render;
        CameraFrame frame;
        frame.t_ns = t_best - s_to_ns(c.camera_mount.time_offset_s);
        frame.image =
            camera.capture(scene_.world, T_w_c, t_s, rng_cam, on_render ? &render : nullptr);
        out.on_camera(frame);
        if (on_render) on_render(frame, render);
        ++cam.k;
        ++stats.camera;
        break;
      }
    }
    const double frac =
        static_cast<double>(t_best - t0) / static_cast<double>(std::max<TimeNs>(1, t1 - t0));
    if (on_progress && frac >= next_progress) {
      on_progress(frac);
      next_progress += 0.05;
    }
  }
  if (on_progress) on_progress(1.0);
  return stats;
}

}  // namespace lpvimo
