// The smallest program that links lpvimo through find_package(lpvimo CONFIG REQUIRED).
#include <lpvimo/lpvimo.hpp>

#include <cstdio>

int main() {
  const Eigen::Vector3d phi(0.1, -0.2, 0.3);
  const Eigen::Vector3d back = lpvimo::so3_log(lpvimo::so3_exp(phi));
  lpvimo::NavState state;
  state.p_w_b = {1.0, 2.0, 3.0};
  const lpvimo::SE3 T_w_b = state.T_w_b();
  const bool ok = (back - phi).norm() < 1e-12 && (T_w_b * Eigen::Vector3d::Zero()).x() == 1.0;
  std::printf("lpvimo %d.%d.%d downstream: %s\n", lpvimo::kVersionMajor, lpvimo::kVersionMinor,
              lpvimo::kVersionPatch, ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
