#include "lpvimo/aiding/flow_factor.hpp"

#include <ceres/cost_function.h>
#include <ceres/sized_cost_function.h>

#include <cmath>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"

namespace lpvimo {
namespace {

enum class Kind { kVelocity, kAngular };

class FlowFactor final : public ceres::CostFunction {
 public:
  FlowFactor(Kind kind, const FlowMount& mount, const Eigen::Vector2d& z,
             const Eigen::Vector3d& omega, double sigma, const FlowDistance& distance,
             bool with_scale)
      : kind_(kind),
        mount_(mount),
        z_(z),
        omega_(omega),
        inv_sigma_(1.0 / sigma),
        distance_(distance),
        with_scale_(with_scale) {
    set_num_residuals(2);
    mutable_parameter_block_sizes()->assign({7, 3, 3});
    if (with_scale) mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> p(x[0]);
    const Eigen::Map<const Eigen::Quaterniond> q(x[0] + 3);
    const Eigen::Map<const Eigen::Vector3d> v(x[1]), b_g(x[2]);
    const double k = with_scale_ ? x[3][0] : 1.0;
    const Eigen::Matrix3d R = q.toRotationMatrix();
    FlowPrediction pred;
    if (kind_ == Kind::kVelocity) {
      pred = predict_flow_velocity(mount_, R, v, omega_, b_g, k);
    } else if (distance_.from_state) {
      double d = 0.0;
      Eigen::Matrix<double, 1, 6> dd;
      if (!distance_to_ground(mount_, p, R, distance_.ground_z, d, &dd) || !(d > 1e-3)) {
        return false;  // looking up or below the ground: no valid prediction
      }
      pred = predict_angular_flow(mount_, R, v, omega_, b_g, d, k, &dd);
    } else {
      pred = predict_angular_flow(mount_, R, v, omega_, b_g, distance_.d_m, k);
    }
    Eigen::Map<Eigen::Vector2d> r(residuals);
    r = inv_sigma_ * (z_ - pred.z);
    if (!jacobians) return true;
    if (jacobians[0]) {
      Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus;
      PoseManifold().MinusJacobian(x[0], minus.data());
      Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> J(jacobians[0]);
      J = -inv_sigma_ * pred.d_pose * minus;
    }
    if (jacobians[1]) {
      Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> J(jacobians[1]);
      J = -inv_sigma_ * pred.d_v;
    }
    if (jacobians[2]) {
      Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> J(jacobians[2]);
      J = -inv_sigma_ * pred.d_bg;
    }
    if (with_scale_ && jacobians[3]) {
      Eigen::Map<Eigen::Vector2d> J(jacobians[3]);
      J = -inv_sigma_ * pred.d_scale;
    }
    return true;
  }

 private:
  Kind kind_;
  FlowMount mount_;
  Eigen::Vector2d z_;
  Eigen::Vector3d omega_;
  double inv_sigma_;
  FlowDistance distance_;
  bool with_scale_;
};

class ScaleRandomWalk final : public ceres::SizedCostFunction<1, 1, 1> {
 public:
  explicit ScaleRandomWalk(double inv_sigma) : inv_sigma_(inv_sigma) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    r[0] = inv_sigma_ * (x[1][0] - x[0][0]);
    if (J && J[0]) J[0][0] = -inv_sigma_;
    if (J && J[1]) J[1][0] = inv_sigma_;
    return true;
  }

 private:
  double inv_sigma_;
};

class ScalePrior final : public ceres::SizedCostFunction<1, 1> {
 public:
  ScalePrior(double k, double inv_sigma) : k_(k), inv_sigma_(inv_sigma) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    r[0] = inv_sigma_ * (x[0][0] - k_);
    if (J && J[0]) J[0][0] = inv_sigma_;
    return true;
  }

 private:
  double k_, inv_sigma_;
};

void check_input(const char* who, const Eigen::Vector2d& z, const Eigen::Vector3d& omega,
                 double sigma) {
  if (!(sigma > 0.0)) throw InputError(std::string(who) + ": sigma must be > 0");
  if (!z.allFinite() || !omega.allFinite()) {
    throw InputError(std::string(who) + ": measurement or gyro rate not finite");
  }
}

}  // namespace

std::shared_ptr<ceres::CostFunction> make_flow_velocity_factor(const FlowMount& mount,
                                                               const Eigen::Vector2d& v_f_mps,
                                                               const Eigen::Vector3d& omega_meas,
                                                               double sigma_mps, bool with_scale) {
  check_input("make_flow_velocity_factor", v_f_mps, omega_meas, sigma_mps);
  return std::make_shared<FlowFactor>(Kind::kVelocity, mount, v_f_mps, omega_meas, sigma_mps,
                                      FlowDistance{}, with_scale);
}

std::shared_ptr<ceres::CostFunction> make_angular_flow_factor(
    const FlowMount& mount, const Eigen::Vector2d& flow_radps, const Eigen::Vector3d& omega_meas,
    double sigma_radps, const FlowDistance& distance, bool with_scale) {
  check_input("make_angular_flow_factor", flow_radps, omega_meas, sigma_radps);
  if (!distance.from_state && !(distance.d_m > 0.0)) {
    throw InputError("make_angular_flow_factor: measured distance must be > 0");
  }
  return std::make_shared<FlowFactor>(Kind::kAngular, mount, flow_radps, omega_meas, sigma_radps,
                                      distance, with_scale);
}

std::shared_ptr<ceres::CostFunction> make_flow_scale_random_walk_factor(double sigma_per_sqrt_s,
                                                                        double dt_s) {
  if (!(sigma_per_sqrt_s > 0.0) || !(dt_s > 0.0)) {
    throw InputError("make_flow_scale_random_walk_factor: sigma and dt must be > 0");
  }
  return std::make_shared<ScaleRandomWalk>(1.0 / (sigma_per_sqrt_s * std::sqrt(dt_s)));
}

std::shared_ptr<ceres::CostFunction> make_flow_scale_prior_factor(double k_prior, double sigma) {
  if (!(sigma > 0.0)) throw InputError("make_flow_scale_prior_factor: sigma must be > 0");
  return std::make_shared<ScalePrior>(k_prior, 1.0 / sigma);
}

}  // namespace lpvimo
