#include "lpvimo/aiding/heading_factor.hpp"

#include <ceres/sized_cost_function.h>

#include <cmath>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

class HeadingFactor final : public ceres::SizedCostFunction<1, 7> {
 public:
  HeadingFactor(const Eigen::Vector3d& B_b, double alpha_ref, double sigma)
      : B_b_(B_b), alpha_ref_(alpha_ref), inv_sigma_(1.0 / sigma) {}

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Quaterniond> q(x[0] + 3);
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d B_w = R * B_b_;
    const double h2 = B_w.x() * B_w.x() + B_w.y() * B_w.y();
    if (!(h2 > 0.0)) return false;  // field seen vertical: no heading information
    residuals[0] = inv_sigma_ * wrap_angle(std::atan2(B_w.y(), B_w.x()) - alpha_ref_);
    if (jacobians && jacobians[0]) {
      const Eigen::RowVector3d dalpha(-B_w.y() / h2, B_w.x() / h2, 0.0);
      Eigen::Matrix<double, 1, 6> J_tangent = Eigen::Matrix<double, 1, 6>::Zero();
      J_tangent.tail<3>() = -inv_sigma_ * dalpha * R * skew(B_b_);
      Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus;
      PoseManifold().MinusJacobian(x[0], minus.data());
      Eigen::Map<Eigen::Matrix<double, 1, 7>> J(jacobians[0]);
      J = J_tangent * minus;
    }
    return true;
  }

 private:
  Eigen::Vector3d B_b_;
  double alpha_ref_, inv_sigma_;
};

}  // namespace

double disturbed_heading_sigma(double sigma0_rad, double norm_deviation_uT,
                               double dip_deviation_rad, double field_norm_uT,
                               double inclination_rad, double disturbance_inflation) {
  const double horizontal_uT = field_norm_uT * std::cos(inclination_rad);
  if (!(sigma0_rad > 0.0) || !(disturbance_inflation >= 0.0) ||
      !(horizontal_uT > 1e-6 * field_norm_uT)) {
    throw InputError(
        "disturbed_heading_sigma: need sigma0 > 0, disturbance_inflation >= 0 and a field with a "
        "horizontal part");
  }
  const double across_uT = field_norm_uT * dip_deviation_rad;
  const double unseen_var = 0.5 * (norm_deviation_uT * norm_deviation_uT + across_uT * across_uT);
  const double k = disturbance_inflation / horizontal_uT;
  return std::sqrt(sigma0_rad * sigma0_rad + k * k * unseen_var);
}

std::shared_ptr<ceres::CostFunction> make_heading_factor(const Eigen::Vector3d& B_b_uT,
                                                         double reference_azimuth_rad,
                                                         double sigma_rad) {
  if (!(sigma_rad > 0.0)) throw InputError("make_heading_factor: sigma_rad must be > 0");
  if (!(B_b_uT.norm() > 0.0) || !B_b_uT.allFinite()) {
    throw InputError("make_heading_factor: the field must be finite and non-zero");
  }
  return std::make_shared<HeadingFactor>(B_b_uT, reference_azimuth_rad, sigma_rad);
}

}  // namespace lpvimo
