# LIOMO: IMU + LiDAR + magnetometer heading + optical-flow velocity and height (the paper's
# LIOMO-SAM). Keys, units and defaults: docs/configuration.md and docs/factors.md.
imu:
  gravity_mps2: 9.81
static_window_s: 1.0
window:
  size: 10
  max_iterations: 10
  keyframe_time_s: 5.0
use_lidar: true
lidar:
  preprocess:
    num_rings: 16
    min_elevation_deg: -15.0
    max_elevation_deg: 15.0
    min_range_m: 1.0
    max_range_m: 100.0
use_magnetometer: true         # heading factors; the world frame is ENU
magnetometer:
  heading_noise_deg: 3.0       # σ of one heading reading [deg]
use_flow: true                 # module output: velocity in the sensor frame + height
use_range: true                # height factors (from the flow module's height)
range:
  noise_m: 0.02                # [m]
  ground:
    max_mean_offset_m: 0.1     # LiDAR holds the height: a slow ramp re-anchors the ground [m]
pose_graph:
  enabled: true                # lpvimo_run also writes trajectory_smoothed.tum (docs/backend.md)
