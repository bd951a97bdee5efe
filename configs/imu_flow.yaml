# IMU + optical flow + range, no LiDAR, no magnetometer: a small drone such as the Crazyflie
# (PMW3901 raw angular flow + VL53L1x ToF). Keys, units and defaults: docs/configuration.md and
# docs/factors.md.
imu_noise_scale: 10.0          # real vibration and unmodelled effects far above the datasheet
# Accelerometer white noise in flight, measured against the mocap on the clean flight traj17
# (velocity increments over 0.1–1 s: 0.06–0.08 m/s²/√Hz, docs/factors.md §10): 4.4 × 10 × the
# BMI088 datasheet 1.7e-3 = 0.076 m/s²/√Hz. The gyro keeps imu_noise_scale alone.
acc_noise_scale: 4.4
static_window_s: 1.0           # [s]
allow_moving_start: true       # a Crazyflie log starts with the rotors already spinning
use_lidar: false
state_rate_hz: 20.0            # window states without LiDAR [Hz]
initial_prior:
  velocity_sigma_mps: 0.2      # [m/s]
  acc_bias_sigma_mps2: 0.5     # [m/s²]: in-flight accelerometer offsets exist (traj1, traj13)
  # [rad/s]: the firmware calibrates the gyro bias at start-up (residual ≈ 0.1°/s). Without a
  # heading source the yaw-rate bias is unobservable; a loose prior lets it absorb velocity
  # errors and turns the yaw (0.02 rad/s: 44° of yaw error on traj17, 0.002: 5°).
  gyro_bias_sigma_radps: 0.002
divergence:
  max_acc_bias_mps2: 8.0       # the vibration offsets reach 3–5 m/s² (traj1) [m/s²]
window:
  size: 20                     # 1 s at 20 Hz
  max_iterations: 10
use_flow: true
optical_flow:
  angular_noise_radps: 0.45    # PMW3901 per-reading σ [rad/s] (docs/factors.md §10)
  # This σ was measured with the IMU noise inflation above and the scale state below: the three
  # are one set, so a σ in the calibration does not replace it (docs/results.md §"Flow noise").
  noise_from_calibration: false
  # Flow scale state (observable only through the accelerometer): held for the rest of the
  # run once an accelerometer fault has been declared (accelerometer_fault below); without
  # that hold it diverges on the faulty flights. Measured in docs/results.md.
  estimate_scale: true
  # [s] The PMW3901's frame period (median gap between the logged readings 9.9 ms): a reading
  # after dropped frames is rescaled to the mean over the gap (docs/factors.md §6.5).
  frame_period_s: 0.0099
  # No robust loss: the Huber at 1.5 σ down-weighted 9–11 % of the clean flights' readings
  # (their residuals are Gaussian-like to 2 σ), mostly in fast flight; the gates and the
  # accelerometer fault test handle the outliers. Measured in docs/results.md.
  loss: {kind: none}
accelerometer_fault:           # IMU-vs-flow mean-shift test (docs/factors.md §6.4)
  enabled: true
  window_s: 1.0                # [s]
  false_alarm_probability: 0.001
  clear_probability: 0.1
  # [m/s³/√Hz] while faulty: on traj1 the offset's spread grows ≈ 1 m/s² per √s (§10)
  fault_acc_bias_random_walk: 1.0
  # [m/s²/√Hz] while faulty: traj1's horizontal accelerometer error is broadband, 0.63 / 0.44
  # on x / y over 0.1 s windows (8× the clean flights' 0.076; docs/factors.md §10)
  fault_acc_noise_density: 0.6
  # an accelerometer that has shown a fault does not calibrate the flow scale again
  hold_scale_after_fault: true
use_range: true
range:
  noise_m: 0.03                # [m]
  offset_m: 0.037              # the ToF reads 3.7 cm short of the mocap height [m]
  min_range_m: 0.01            # [m]: on the ground the ToF reads ~2 cm, and those readings anchor the height
  max_range_m: 4.0             # [m]
