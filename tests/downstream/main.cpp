// The smallest program that links lpvimo through find_package(lpvimo CONFIG REQUIRED): it runs
// the Estimator (IMU only, no LiDAR) over two seconds of a resting IMU and prints the state,
// after loading every installed config preset (lpvimo_PRESETS_DIR).
#include <lpvimo/lpvimo.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

int main() {
  for (const char* preset : {"lio", "liomo", "imu_flow", "vio", "lpvimo", "lvi"}) {
    const std::string path = std::string(LPVIMO_PRESETS_DIR) + "/" + preset + ".yaml";
    try {
      lpvimo::EstimatorConfig::load_file(path);
    } catch (const std::exception& e) {
      std::printf("preset %s: %s\n", path.c_str(), e.what());
      return 1;
    }
  }
  lpvimo::EstimatorConfig config;
  config.use_lidar = false;  // states at config.state_rate_hz from the IMU alone
  lpvimo::Estimator estimator(config, lpvimo::DatasetCalib{});
  for (int i = 0; i <= 400; ++i) {  // 2 s at 200 Hz, at rest: the accelerometer reads +g up
    lpvimo::ImuSample s;
    s.t_ns = 1'000'000'000 + i * 5'000'000LL;
    s.acc_mps2 = {0.0, 0.0, 9.81};
    s.gyro_radps = {0.001, -0.002, 0.0005};
    estimator.add_imu(s);
  }
  estimator.flush();
  const auto latest = estimator.latest_state();
  const bool ok = latest && latest->state.is_valid() && latest->state.p_w_b.norm() < 0.01 &&
                  (latest->state.b_g - Eigen::Vector3d(0.001, -0.002, 0.0005)).norm() < 1e-4;
  std::printf("lpvimo %d.%d.%d downstream: %s\n", lpvimo::kVersionMajor, lpvimo::kVersionMinor,
              lpvimo::kVersionPatch, ok ? "ok" : "FAILED");
  if (latest) {
    std::printf("  p_w_b = %.4f %.4f %.4f m, sigma_p = %.4f m\n", latest->state.p_w_b.x(),
                latest->state.p_w_b.y(), latest->state.p_w_b.z(),
                std::sqrt(latest->covariance(0, 0)));
  }
  return ok ? 0 : 1;
}
