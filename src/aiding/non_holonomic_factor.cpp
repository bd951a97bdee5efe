#include "lpvimo/aiding/non_holonomic_factor.hpp"

#include <ceres/sized_cost_function.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {
namespace {

// The derivation is in the header.
class NonHolonomicFactor final : public ceres::SizedCostFunction<2, 7, 3, 3> {
 public:
  NonHolonomicFactor(const Eigen::Matrix3d& R_b_v, const Eigen::Vector3d& p_b_v,
                     const Eigen::Vector3d& omega_meas, double lateral_sigma, double vertical_sigma)
      : p_b_v_(p_b_v), omega_meas_(omega_meas) {
    // W·[e_y, e_z]ᵀ·R_b_vᵀ: the rows of R_b_vᵀ are the vehicle axes in the body frame.
    select_.row(0) = R_b_v.col(1).transpose() / lateral_sigma;
    select_.row(1) = R_b_v.col(2).transpose() / vertical_sigma;
  }

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Quaterniond> q(x[0] + 3);
    const Eigen::Map<const Eigen::Vector3d> v_w(x[1]), b_g(x[2]);
    const Eigen::Matrix3d R_w_b = q.toRotationMatrix();
    const Eigen::Vector3d v_b = R_w_b.transpose() * v_w;
    const Eigen::Vector3d omega = omega_meas_ - b_g;
    Eigen::Map<Eigen::Vector2d> r(residuals);
    r = select_ * (v_b + omega.cross(p_b_v_));
    if (!jacobians) return true;
    if (jacobians[0]) {
      Eigen::Matrix<double, 2, 6> d_tangent = Eigen::Matrix<double, 2, 6>::Zero();
      d_tangent.rightCols<3>() = select_ * skew(v_b);
      Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus;
      PoseManifold().MinusJacobian(x[0], minus.data());
      Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> J(jacobians[0]);
      J = d_tangent * minus;
    }
    if (jacobians[1]) {
      Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> J(jacobians[1]);
      J = select_ * R_w_b.transpose();
    }
    if (jacobians[2]) {
      Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> J(jacobians[2]);
      J = select_ * skew(p_b_v_);
    }
    return true;
  }

 private:
  Eigen::Matrix<double, 2, 3> select_;
  Eigen::Vector3d p_b_v_, omega_meas_;
};

void check(const NonHolonomicConfig& c,
           const std::function<std::string(const std::string&)>& where) {
  for (const auto& [k, v] : {std::pair{"lateral_sigma_mps", c.lateral_sigma_mps},
                             {"vertical_sigma_mps", c.vertical_sigma_mps},
                             {"huber_scale", c.huber_scale}}) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw ConfigError(where(k) + ": must be > 0 and finite (got " + message_number(v) + ")");
    }
  }
  if (!c.vehicle_rpy_deg.allFinite()) throw ConfigError(where("vehicle_rpy_deg") + ": not finite");
  if (!c.reference_point_m.allFinite()) {
    throw ConfigError(where("reference_point_m") + ": not finite");
  }
}

}  // namespace

Eigen::Matrix3d NonHolonomicConfig::R_b_v() const {
  const Eigen::Vector3d rad = vehicle_rpy_deg * (M_PI / 180.0);
  return rotation_from_rpy(rad.x(), rad.y(), rad.z());
}

NonHolonomicConfig NonHolonomicConfig::load(const ConfigReader& r) {
  NonHolonomicConfig c;
  r.get("enabled", c.enabled);
  r.get("lateral_sigma_mps", c.lateral_sigma_mps);
  r.get("vertical_sigma_mps", c.vertical_sigma_mps);
  r.get("huber_scale", c.huber_scale);
  r.get("vehicle_rpy_deg", c.vehicle_rpy_deg);
  r.get("reference_point_m", c.reference_point_m);
  check(c, [&r](const std::string& key) { return r.where(key); });
  return c;
}

void NonHolonomicConfig::validate() const {
  check(*this, [](const std::string& key) { return "NonHolonomicConfig: key '" + key + "'"; });
}

std::shared_ptr<ceres::CostFunction> make_non_holonomic_factor(
    const Eigen::Matrix3d& R_b_v, const Eigen::Vector3d& p_b_v_m,
    const Eigen::Vector3d& omega_meas_radps, double lateral_sigma_mps, double vertical_sigma_mps) {
  if (!(lateral_sigma_mps > 0.0) || !(vertical_sigma_mps > 0.0)) {
    throw InputError("make_non_holonomic_factor: sigmas must be > 0");
  }
  if (!R_b_v.allFinite() || !p_b_v_m.allFinite() || !omega_meas_radps.allFinite()) {
    throw InputError("make_non_holonomic_factor: frame or gyro rate not finite");
  }
  return std::make_shared<NonHolonomicFactor>(R_b_v, p_b_v_m, omega_meas_radps, lateral_sigma_mps,
                                              vertical_sigma_mps);
}

}  // namespace lpvimo
