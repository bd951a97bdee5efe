# VIO: IMU + polarization camera, no LiDAR (the visual-inertial subsystem on its own, VINS-Mono
# style). Every key, its unit and its default is documented in docs/configuration.md.
imu:
  gravity_mps2: 9.81               # |g| [m/s²]
  max_sample_gap_s: 0.1            # longer IMU gaps are reported and restart the window [s]
static_window_s: 1.0               # IMU history for static initialisation [s]
initial_prior:
  acc_bias_from_window: true       # the bias along gravity from the static window: nothing
                                   # else here measures the vertical at rest
  gyro_bias_from_window: true      # the gyro bias from the static window (± its standard
                                   # error), not ± 5e-3 rad/s: the tracks' rotation errors
                                   # would otherwise be learnt as a bias
window:
  size: 15                         # states in the sliding window (3 s at 5 Hz)
  max_iterations: 10               # Ceres iterations per state
use_lidar: false
state_rate_hz: 5.0                 # window states [Hz]; each camera frame joins the nearest
use_camera: true
camera:
  tracker:
    quality_level: 0.01            # LVI-SAM's default (the paper's "Harsh" is 0.9)
    use_dop: true                  # corners on DoP and AoP too (the polarized front end)
    use_aop: true
    klt_backward_max_px: 0.5       # forward-backward KLT check [px] (VINS-Fusion's flow back)
  pixel_sigma_px: 1.0              # reprojection σ [px of the front-end images]
  min_observations: 3              # frames of a track before it becomes a landmark
  max_landmarks: 120
  velocity_check:
    enabled: true                  # the window's velocity against its own tracks, every 1 s
                                   # (docs/backend.md §"Visual landmarks", item 8)
