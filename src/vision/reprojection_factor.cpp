#include "lpvimo/vision/reprojection_factor.hpp"

#include <ceres/sized_cost_function.h>

#include <cmath>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

using Matrix23d = Eigen::Matrix<double, 2, 3>;
using PoseJacobian = Eigen::Matrix<double, 2, 7, Eigen::RowMajor>;

// The chain of the header, kept for the Jacobians.
struct LandmarkChain {
  Eigen::Vector3d ray_ci, P_bi, P_bj, P_cj;
};

// A camera's extrinsic as a rotation matrix and a translation.
struct Extrinsic {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  explicit Extrinsic(const SE3& T) : R(T.rotation()), p(T.translation()) {}
};

LandmarkChain chain(const Eigen::Vector2d& xy_anchor, double rho, const Eigen::Matrix3d& R_i,
                    const Eigen::Vector3d& p_i, const Eigen::Matrix3d& R_j,
                    const Eigen::Vector3d& p_j, const Extrinsic& ci, const Extrinsic& cj) {
  LandmarkChain c;
  c.ray_ci = Eigen::Vector3d(xy_anchor.x(), xy_anchor.y(), 1.0);
  c.P_bi = ci.R * (c.ray_ci / rho) + ci.p;
  c.P_bj = R_j.transpose() * (R_i * c.P_bi + p_i - p_j);
  c.P_cj = cj.R.transpose() * (c.P_bj - cj.p);
  return c;
}

class ReprojectionFactor final : public ceres::SizedCostFunction<2, 7, 7, 1> {
 public:
  ReprojectionFactor(const ReprojectionObservation& obs, const SE3& T_bi_ci, const SE3& T_bj_cj,
                     const Eigen::Matrix2d& sqrt_info)
      : obs_(obs), ci_(T_bi_ci), cj_(T_bj_cj), W_(sqrt_info) {}

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> p_i(x[0]), p_j(x[1]);
    const Eigen::Matrix3d R_i = Eigen::Map<const Eigen::Quaterniond>(x[0] + 3).toRotationMatrix();
    const Eigen::Matrix3d R_j = Eigen::Map<const Eigen::Quaterniond>(x[1] + 3).toRotationMatrix();
    const double rho = x[2][0];
    if (!(rho > 0.0)) return false;
    const LandmarkChain c = chain(obs_.xy_anchor, rho, R_i, p_i, R_j, p_j, ci_, cj_);
    const double Z = c.P_cj.z();
    if (!(Z > 1e-6 * c.P_cj.norm())) return false;  // behind or beside camera j
    Eigen::Map<Eigen::Vector2d> r(residuals);
    r = W_ * (c.P_cj.head<2>() / Z - obs_.xy_observed);
    if (!jacobians) return true;

    Matrix23d J_proj;
    J_proj << 1.0 / Z, 0.0, -c.P_cj.x() / (Z * Z), 0.0, 1.0 / Z, -c.P_cj.y() / (Z * Z);
    const Matrix23d d_r_d_Pbj = W_ * J_proj * cj_.R.transpose();
    const Matrix23d d_r_d_Pw = d_r_d_Pbj * R_j.transpose();
    // Tangent Jacobians [δp, δθ], mapped to the 7 ambient coordinates by MinusJacobian (the
    // left inverse of the PoseManifold's PlusJacobian, which Ceres multiplies by).
    const auto to_ambient = [](const Eigen::Matrix<double, 2, 6>& J_tangent, const double* pose,
                               double* out) {
      Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus;
      PoseManifold().MinusJacobian(pose, minus.data());
      Eigen::Map<PoseJacobian> J_ambient(out);
      J_ambient = J_tangent * minus;
    };
    if (jacobians[0]) {
      Eigen::Matrix<double, 2, 6> J;
      J << d_r_d_Pw, -d_r_d_Pw * R_i * skew(c.P_bi);
      to_ambient(J, x[0], jacobians[0]);
    }
    if (jacobians[1]) {
      Eigen::Matrix<double, 2, 6> J;
      J << -d_r_d_Pw, d_r_d_Pbj * skew(c.P_bj);
      to_ambient(J, x[1], jacobians[1]);
    }
    if (jacobians[2]) {
      Eigen::Map<Eigen::Vector2d> J_rho(jacobians[2]);
      J_rho = d_r_d_Pw * (R_i * ci_.R * c.ray_ci) * (-1.0 / (rho * rho));
    }
    return true;
  }

 private:
  ReprojectionObservation obs_;
  Extrinsic ci_, cj_;  // the anchor's and the observing camera's T_b_c
  Eigen::Matrix2d W_;
};

}  // namespace

Eigen::Matrix2d reprojection_sqrt_information(double fx_px, double fy_px, double sigma_px) {
  for (const double v : {fx_px, fy_px, sigma_px}) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw InputError(
          "reprojection_sqrt_information: focal lengths and sigma must be positive "
          "and finite (fx " +
          std::to_string(fx_px) + ", fy " + std::to_string(fy_px) + ", sigma " +
          std::to_string(sigma_px) + " px)");
    }
  }
  return Eigen::Vector2d(fx_px / sigma_px, fy_px / sigma_px).asDiagonal();
}

std::shared_ptr<ceres::CostFunction> make_reprojection_factor(const ReprojectionObservation& obs,
                                                              const SE3& T_bi_ci,
                                                              const SE3& T_bj_cj,
                                                              const Eigen::Matrix2d& sqrt_info) {
  if (!obs.xy_anchor.allFinite() || !obs.xy_observed.allFinite()) {
    throw InputError("make_reprojection_factor: non-finite observation");
  }
  if (!T_bi_ci.all_finite() || !T_bj_cj.all_finite()) {
    throw InputError("make_reprojection_factor: non-finite camera extrinsic");
  }
  if (!sqrt_info.allFinite()) {
    throw InputError("make_reprojection_factor: non-finite square-root information");
  }
  return std::make_shared<ReprojectionFactor>(obs, T_bi_ci, T_bj_cj, sqrt_info);
}

std::shared_ptr<ceres::CostFunction> make_reprojection_factor(const ReprojectionObservation& obs,
                                                              const SE3& T_b_c,
                                                              const Eigen::Matrix2d& sqrt_info) {
  return make_reprojection_factor(obs, T_b_c, T_b_c, sqrt_info);
}

Eigen::Vector3d landmark_in_observing_camera(const Eigen::Vector2d& xy_anchor, double inverse_depth,
                                             const SE3& T_w_bi, const SE3& T_w_bj,
                                             const SE3& T_b_c) {
  const Extrinsic c(T_b_c);
  return chain(xy_anchor, inverse_depth, T_w_bi.rotation(), T_w_bi.translation(), T_w_bj.rotation(),
               T_w_bj.translation(), c, c)
      .P_cj;
}

}  // namespace lpvimo
