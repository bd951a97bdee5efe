#include "lpvimo/aiding/range_height.hpp"

#include <ceres/sized_cost_function.h>

#include <cmath>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

// r = e/σ on the pose block x (7 doubles); `jacobian` (1×7, may be null) gets ∂r/∂x.
double evaluate_height(const RangeBeam& beam, double range, double ground_z, double inv_sigma,
                       const double* x, double* jacobian) {
  const Eigen::Map<const Eigen::Vector3d> p(x);
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Quaterniond>(x + 3).toRotationMatrix();
  if (jacobian) {
    Eigen::Matrix<double, 1, 6> J_tangent;
    J_tangent << 0, 0, 1, 0, 0, 0;
    J_tangent.tail<3>() = -Eigen::RowVector3d::UnitZ() * R * skew(beam.p_b_r + range * beam.u_b);
    Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus;
    PoseManifold().MinusJacobian(x, minus.data());
    Eigen::Map<Eigen::Matrix<double, 1, 7>> J(jacobian);
    J = inv_sigma * J_tangent * minus;
  }
  return inv_sigma * range_height_innovation(beam, p, R, range, ground_z);
}

class RangeHeightFactor final : public ceres::SizedCostFunction<1, 7> {
 public:
  RangeHeightFactor(const RangeBeam& beam, double range, double ground_z, double sigma)
      : beam_(beam), range_(range), ground_z_(ground_z), inv_sigma_(1.0 / sigma) {}

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    residuals[0] = evaluate_height(beam_, range_, ground_z_, inv_sigma_, x[0],
                                   jacobians ? jacobians[0] : nullptr);
    return true;
  }

 private:
  RangeBeam beam_;
  double range_, ground_z_, inv_sigma_;
};

class RangeHeightLevelFactor final : public ceres::SizedCostFunction<1, 7, 1> {
 public:
  RangeHeightLevelFactor(const RangeBeam& beam, double range, double sigma)
      : beam_(beam), range_(range), inv_sigma_(1.0 / sigma) {}

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    residuals[0] = evaluate_height(beam_, range_, x[1][0], inv_sigma_, x[0],
                                   jacobians ? jacobians[0] : nullptr);
    if (jacobians && jacobians[1]) jacobians[1][0] = -inv_sigma_;
    return true;
  }

 private:
  RangeBeam beam_;
  double range_, inv_sigma_;
};

}  // namespace

RangeBeam RangeBeam::from(const SE3& T_b_r, const Eigen::Vector3d& direction_s) {
  if (!(direction_s.norm() > 0.0) || !direction_s.allFinite()) {
    throw InputError("range beam: direction_s must be finite and non-zero");
  }
  RangeBeam b;
  b.p_b_r = T_b_r.translation();
  b.u_b = T_b_r.rotation() * direction_s.normalized();
  return b;
}

double range_height_innovation(const RangeBeam& beam, const Eigen::Vector3d& p_w_b,
                               const Eigen::Matrix3d& R_w_b, double range_m, double ground_z) {
  return (p_w_b + R_w_b * (beam.p_b_r + range_m * beam.u_b)).z() - ground_z;
}

double beam_cos_to_down(const RangeBeam& beam, const Eigen::Matrix3d& R_w_b) {
  return -(R_w_b * beam.u_b).z();
}

std::shared_ptr<ceres::CostFunction> make_range_height_factor(const RangeBeam& beam, double range_m,
                                                              double ground_z, double sigma_m) {
  if (!(sigma_m > 0.0)) throw InputError("make_range_height_factor: sigma_m must be > 0");
  if (!std::isfinite(range_m) || !std::isfinite(ground_z)) {
    throw InputError("make_range_height_factor: range or ground height not finite");
  }
  return std::make_shared<RangeHeightFactor>(beam, range_m, ground_z, sigma_m);
}

std::shared_ptr<ceres::CostFunction> make_range_height_level_factor(const RangeBeam& beam,
                                                                    double range_m,
                                                                    double sigma_m) {
  if (!(sigma_m > 0.0)) throw InputError("make_range_height_level_factor: sigma_m must be > 0");
  if (!std::isfinite(range_m)) throw InputError("make_range_height_level_factor: range not finite");
  return std::make_shared<RangeHeightLevelFactor>(beam, range_m, sigma_m);
}

}  // namespace lpvimo
