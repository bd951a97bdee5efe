# IMU + optical flow + range, no LiDAR, no magnetometer: a small drone such as the Crazyflie
# (PMW3901 raw angular flow + VL53L1x ToF). Keys, units and defaults: docs/configuration.md and
# docs/factors.md.
imu_noise_scale: 10.0          # real vibration and unmodelled effects far above the datasheet
static_window_s: 1.0           # [s]
allow_moving_start: true       # a Crazyflie log starts with the rotors already spinning
use_lidar: false
state_rate_hz: 20.0            # window states without LiDAR [Hz]
initial_prior:
  velocity_sigma_mps: 0.2      # [m/s]
  acc_bias_sigma_mps2: 0.5     # [m/s²]: in-flight accelerometer offsets exist (traj1, traj13)
  gyro_bias_sigma_radps: 0.02  # [rad/s]: the firmware removes the bias; not static here
divergence:
  max_acc_bias_mps2: 5.0       # survive the 1–3 m/s² vibration offsets [m/s²]
window:
  size: 20                     # 1 s at 20 Hz
  max_iterations: 10
use_flow: true
optical_flow:
  angular_noise_radps: 0.45    # PMW3901 per-reading σ [rad/s] (docs/factors.md §10)
  estimate_scale: false        # flow scale state (measured in docs/results.md)
use_range: true
range:
  noise_m: 0.03                # [m]
  offset_m: 0.037              # the ToF reads 3.7 cm short of the mocap height [m]
  min_range_m: 0.01            # [m]: on the ground the ToF reads ~2 cm, and those readings anchor the height
  max_range_m: 4.0             # [m]
