# LIO: IMU + LiDAR (the LIO-SAM row of the paper's Table 1). Every key, its unit and its default
# is documented in docs/configuration.md; keys left out take their defaults.
imu:
  gravity_mps2: 9.81               # |g| [m/s²]
  max_sample_gap_s: 0.1            # longer IMU gaps are reported and restart the window [s]
static_window_s: 1.0               # IMU history for static initialisation [s]
window:
  size: 10                         # states in the sliding window
  max_iterations: 10               # Ceres iterations per scan
  keyframe_time_s: 5.0             # at least one keyframe this often [s]
use_lidar: true
lidar:
  preprocess:
    num_rings: 16                  # VLP-16
    min_elevation_deg: -15.0
    max_elevation_deg: 15.0
    min_range_m: 1.0
    max_range_m: 100.0
  map:
    max_keyframes: 25
    radius_m: 50.0
    keyframe_distance_m: 1.0
    keyframe_angle_rad: 0.2
pose_graph:
  enabled: true                   # lpvimo_run also writes trajectory_smoothed.tum (docs/backend.md)
