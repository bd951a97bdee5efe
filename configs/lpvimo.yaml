# LPVIMO: IMU + LiDAR + magnetometer + optical flow + height + the polarization camera (the
# paper's full system). Keys, units and defaults: docs/configuration.md; the camera part:
# docs/backend.md §"Visual landmarks".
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
use_camera: true               # polarized feature tracks as landmarks (reprojection factors)
camera:
  tracker:
    quality_level: 0.01        # LVI-SAM's default (the paper's "Harsh" is 0.9)
    use_dop: true              # corners on DoP and AoP too (the polarized front end)
    use_aop: true
  pixel_sigma_px: 1.0          # reprojection σ [px of the front-end images]
