#include "lpvimo/imu/imu_factor.hpp"

#include <ceres/sized_cost_function.h>

#include <Eigen/Eigenvalues>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

using Matrix15x3 = Eigen::Matrix<double, 15, 3>;

// What the residual needs from the preintegration, copied so the factor owns it.
struct ImuFactorData {
  ImuDeltas deltas;
  Matrix96d J;
  Eigen::Vector3d acc_bias_lin, gyro_bias_lin, g_w;
  double T;
};

ImuFactorData factor_data(const ImuPreintegration& pim) {
  ImuFactorData d;
  d.deltas = pim.deltas();
  d.J = pim.bias_jacobian();
  d.acc_bias_lin = pim.acc_bias_lin();
  d.gyro_bias_lin = pim.gyro_bias_lin();
  d.g_w = pim.params().gravity_w();
  d.T = pim.dt_s();
  return d;
}

// Tangent Jacobians of the residual: rows [r_Δp, r_ΔR, r_Δv, r_b_a, r_b_g], one 15×3 per
// tangent block (δp_i, δθ_i, δv_i, δb_a,i, δb_g,i, δp_j, δθ_j, δv_j, δb_a,j, δb_g,j).
// Derivation (perturbations p + δp, R·Exp(δθ), v + δv, b + δb):
//   ∂r_Δp/∂δp_i = −R_iᵀ, ∂/∂δθ_i = [R_iᵀ·Δp_w]×, ∂/∂δv_i = −R_iᵀ·T, ∂/∂δb_i = −J_p,·, ∂/∂δp_j =
//   R_iᵀ ∂r_Δv/∂δθ_i = [R_iᵀ·Δv_w]×, ∂/∂δv_i = −R_iᵀ, ∂/∂δv_j = R_iᵀ, ∂/∂δb_i = −J_v,· E =
//   ΔR̃ᵀR_iᵀR_j = Exp(r_ΔR):  ∂r_ΔR/∂δθ_j = J_r⁻¹(r_ΔR),  ∂/∂δθ_i = −J_r⁻¹(r_ΔR)·R_jᵀR_i, ∂/∂δb_g,i
//   = −J_r⁻¹(r_ΔR)·Eᵀ·J_r(J_R,g·δb_g)·J_R,g ∂r_b/∂δb_i = −I, ∂r_b/∂δb_j = I
// where Δp_w = p_j − p_i − v_i·T − ½g_w·T² and Δv_w = v_j − v_i − g_w·T.
struct TangentJacobians {
  Matrix15x3 p_i, th_i, v_i, ba_i, bg_i, p_j, th_j, v_j, ba_j, bg_j;
};

Vector15d evaluate_residual(const ImuFactorData& d, const Eigen::Vector3d& p_i,
                            const Eigen::Quaterniond& q_i, const Eigen::Vector3d& v_i,
                            const Eigen::Vector3d& ba_i, const Eigen::Vector3d& bg_i,
                            const Eigen::Vector3d& p_j, const Eigen::Quaterniond& q_j,
                            const Eigen::Vector3d& v_j, const Eigen::Vector3d& ba_j,
                            const Eigen::Vector3d& bg_j, TangentJacobians* jac) {
  const Eigen::Vector3d dba = ba_i - d.acc_bias_lin;
  const Eigen::Vector3d dbg = bg_i - d.gyro_bias_lin;
  const Eigen::Vector3d phi_b = d.J.block<3, 3>(3, 3) * dbg;
  const Eigen::Matrix3d dR = d.deltas.R * so3_exp(phi_b);
  const Eigen::Vector3d dv = d.deltas.v + d.J.block<3, 3>(6, 0) * dba + d.J.block<3, 3>(6, 3) * dbg;
  const Eigen::Vector3d dp = d.deltas.p + d.J.block<3, 3>(0, 0) * dba + d.J.block<3, 3>(0, 3) * dbg;
  const Eigen::Matrix3d R_i = q_i.toRotationMatrix();
  const Eigen::Matrix3d R_j = q_j.toRotationMatrix();
  const Eigen::Matrix3d Rt_i = R_i.transpose();
  const double T = d.T;
  const Eigen::Vector3d dp_w = p_j - p_i - v_i * T - 0.5 * d.g_w * T * T;
  const Eigen::Vector3d dv_w = v_j - v_i - d.g_w * T;
  const Eigen::Matrix3d E = dR.transpose() * Rt_i * R_j;

  Vector15d r;
  r.segment<3>(0) = Rt_i * dp_w - dp;
  r.segment<3>(3) = so3_log(E);
  r.segment<3>(6) = Rt_i * dv_w - dv;
  r.segment<3>(9) = ba_j - ba_i;
  r.segment<3>(12) = bg_j - bg_i;
  if (jac == nullptr) return r;

  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Jr_inv = so3_right_jacobian_inv(r.segment<3>(3));
  for (Matrix15x3* m : {&jac->p_i, &jac->th_i, &jac->v_i, &jac->ba_i, &jac->bg_i, &jac->p_j,
                        &jac->th_j, &jac->v_j, &jac->ba_j, &jac->bg_j}) {
    m->setZero();
  }
  jac->p_i.block<3, 3>(0, 0) = -Rt_i;
  jac->th_i.block<3, 3>(0, 0) = skew(Rt_i * dp_w);
  jac->th_i.block<3, 3>(3, 0) = -Jr_inv * R_j.transpose() * R_i;
  jac->th_i.block<3, 3>(6, 0) = skew(Rt_i * dv_w);
  jac->v_i.block<3, 3>(0, 0) = -Rt_i * T;
  jac->v_i.block<3, 3>(6, 0) = -Rt_i;
  jac->ba_i.block<3, 3>(0, 0) = -d.J.block<3, 3>(0, 0);
  jac->ba_i.block<3, 3>(6, 0) = -d.J.block<3, 3>(6, 0);
  jac->ba_i.block<3, 3>(9, 0) = -I;
  jac->bg_i.block<3, 3>(0, 0) = -d.J.block<3, 3>(0, 3);
  jac->bg_i.block<3, 3>(3, 0) =
      -Jr_inv * E.transpose() * so3_right_jacobian(phi_b) * d.J.block<3, 3>(3, 3);
  jac->bg_i.block<3, 3>(6, 0) = -d.J.block<3, 3>(6, 3);
  jac->bg_i.block<3, 3>(12, 0) = -I;
  jac->p_j.block<3, 3>(0, 0) = Rt_i;
  jac->th_j.block<3, 3>(3, 0) = Jr_inv;
  jac->v_j.block<3, 3>(6, 0) = Rt_i;
  jac->ba_j.block<3, 3>(9, 0) = I;
  jac->bg_j.block<3, 3>(12, 0) = I;
  return r;
}

// Ceres wants d r / d(ambient 7-vector). With P = PoseManifold::PlusJacobian (7×6, block
// diagonal [I, Q] with QᵀQ = ¼I), J_amb = [J_p, 4·J_θ·Qᵀ] gives J_amb·P = [J_p, J_θ] exactly.
void write_pose_jacobian(const double* pose, const Eigen::Matrix<double, 15, 15>& L,
                         const Matrix15x3& J_p, const Matrix15x3& J_th, double* out) {
  double plus_jac[42];
  PoseManifold().PlusJacobian(pose, plus_jac);
  const Eigen::Map<const Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> P(plus_jac);
  Eigen::Map<Eigen::Matrix<double, 15, 7, Eigen::RowMajor>> J(out);
  J.leftCols<3>() = L * J_p;
  J.rightCols<4>() = 4.0 * (L * J_th) * P.bottomRightCorner<4, 3>().transpose();
}

class ImuFactor final : public ceres::SizedCostFunction<15, 7, 3, 3, 3, 7, 3, 3, 3> {
 public:
  ImuFactor(const ImuFactorData& data, const Matrix15d& sqrt_info) : data_(data), L_(sqrt_info) {}

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    using V3 = Eigen::Map<const Eigen::Vector3d>;
    using Q = Eigen::Map<const Eigen::Quaterniond>;
    TangentJacobians jac;
    const Vector15d r =
        evaluate_residual(data_, V3(x[0]), Q(x[0] + 3), V3(x[1]), V3(x[2]), V3(x[3]), V3(x[4]),
                          Q(x[4] + 3), V3(x[5]), V3(x[6]), V3(x[7]), jacobians ? &jac : nullptr);
    Eigen::Map<Vector15d> res(residuals);
    res = L_ * r;
    if (jacobians == nullptr) return true;
    if (jacobians[0]) write_pose_jacobian(x[0], L_, jac.p_i, jac.th_i, jacobians[0]);
    if (jacobians[4]) write_pose_jacobian(x[4], L_, jac.p_j, jac.th_j, jacobians[4]);
    const Matrix15x3* vec_blocks[8] = {nullptr, &jac.v_i, &jac.ba_i, &jac.bg_i,
                                       nullptr, &jac.v_j, &jac.ba_j, &jac.bg_j};
    for (int b : {1, 2, 3, 5, 6, 7}) {
      if (jacobians[b]) {
        Eigen::Map<Eigen::Matrix<double, 15, 3, Eigen::RowMajor>> J(jacobians[b]);
        J = L_ * *vec_blocks[b];
      }
    }
    return true;
  }

 private:
  ImuFactorData data_;
  Matrix15d L_;
};

void check_interval(const ImuPreintegration& pim) {
  const double T = pim.dt_s();
  if (pim.samples().size() < 2 || !(T > 0.0)) {
    throw InputError("IMU factor: empty preintegration (t_i = " + std::to_string(pim.t_i_ns()) +
                     " ns, " + std::to_string(pim.samples().size()) + " samples)");
  }
  if (T > pim.params().max_interval_s) {
    throw InputError("IMU factor: interval " + message_number(T) + " s from " +
                     std::to_string(pim.t_i_ns()) + " to " + std::to_string(pim.t_j_ns()) +
                     " ns exceeds max_interval_s = " + message_number(pim.params().max_interval_s));
  }
}

}  // namespace

Vector15d imu_residual(const ImuPreintegration& pim, const NavState& i, const NavState& j) {
  return evaluate_residual(factor_data(pim), i.p_w_b, i.q_w_b, i.v_w, i.b_a, i.b_g, j.p_w_b,
                           j.q_w_b, j.v_w, j.b_a, j.b_g, nullptr);
}

Matrix15d imu_sqrt_information(const ImuPreintegration& pim) {
  const Matrix15d& S = pim.covariance();
  if (!S.allFinite()) {
    throw InputError("IMU factor: non-finite preintegrated covariance between " +
                     std::to_string(pim.t_i_ns()) + " and " + std::to_string(pim.t_j_ns()) + " ns");
  }
  // Eigen-decomposition with a floor: Σ = V·Λ·Vᵀ → L = Λ^(−½)·Vᵀ, λ ≥ min_variance.
  const Eigen::SelfAdjointEigenSolver<Matrix15d> eig(0.5 * (S + S.transpose()));
  const Vector15d lambda = eig.eigenvalues().cwiseMax(pim.params().min_variance);
  return lambda.cwiseSqrt().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
}

ceres::CostFunction* create_imu_factor(const ImuPreintegration& pim) {
  check_interval(pim);
  return new ImuFactor(factor_data(pim), imu_sqrt_information(pim));
}

}  // namespace lpvimo
