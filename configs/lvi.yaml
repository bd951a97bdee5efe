# LVI: IMU + LiDAR + the camera's gray image only (the LVI-SAM row of the paper's Table 1):
# configs/lio.yaml with the same front end as configs/lpvimo.yaml, DoP and AoP switched off.
# Keys, units and defaults: docs/configuration.md; the camera: docs/backend.md §"Visual
# landmarks". The paper's "Harsh" rows:
#   lpvimo_run ... --config configs/lvi.yaml --set camera.tracker.quality_level=0.9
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
use_camera: true                  # gray feature tracks as landmarks (reprojection factors)
camera:
  tracker:
    quality_level: 0.01           # LVI-SAM's default (the paper's "Harsh" is 0.9)
    use_dop: false                # gray only: the LVI-SAM baseline
    use_aop: false
  pixel_sigma_px: 1.0             # reprojection σ [px of the front-end images]
