// ceres::Manifold for a pose parameter block [p_x, p_y, p_z, q_x, q_y, q_z, q_w]
// (position, then an Eigen-order unit quaternion) with tangent [δp, δθ]:
//   (p, q) ⊞ (δp, δθ) = (p + δp, q ⊗ Exp(δθ)).
// The position is perturbed in the parent (world) frame, the rotation on the right (body frame),
// as fixed in docs/conventions.md. Position and rotation are decoupled, so the Jacobians are
// block diagonal.
#pragma once

#include <ceres/manifold.h>

namespace lpvimo {

class PoseManifold final : public ceres::Manifold {
 public:
  static constexpr int kAmbientSize = 7;
  static constexpr int kTangentSize = 6;

  int AmbientSize() const override { return kAmbientSize; }
  int TangentSize() const override { return kTangentSize; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  /// 7×6 row-major d(x ⊞ δ)/dδ at δ = 0.
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  /// 6×7 row-major d(y ⊟ x)/dy at y = x.
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

}  // namespace lpvimo
