// Height from a range (ToF) sensor with tilt compensation (docs/factors.md §7). The beam leaves
// the sensor origin p_b_r along the unit direction u_b = R_b_r·dir_s/|dir_s| and ends on the
// ground plane z = g after the measured range ρ, so
//   e(x) = ẑᵀ·(p_w_b + R_w_b·(p_b_r + ρ·u_b)) − g   (= 0 for a perfect reading),  r = e/σ.
// The attitude enters through the beam's end point: no separate cos(tilt) division, and the
// lever arm is exact. Right perturbation:  ∂e/∂δp = ẑᵀ,  ∂e/∂δθ = −ẑᵀR·[p_b_r + ρ·u_b]×.
// e is also the innovation (state height minus measured height) the GroundLevelTracker watches.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "lpvimo/core/se3.hpp"

namespace ceres {
class CostFunction;
}

namespace lpvimo {

/// The range sensor's beam in the body frame.
struct RangeBeam {
  Eigen::Vector3d p_b_r = Eigen::Vector3d::Zero();  ///< beam origin [m]
  Eigen::Vector3d u_b = Eigen::Vector3d(0, 0, -1);  ///< unit beam direction
  /// From the extrinsic T_b_r and the direction in the sensor frame (normalised; InputError
  /// for a zero direction).
  static RangeBeam from(const SE3& T_b_r, const Eigen::Vector3d& direction_s);
};

/// e = z of the beam end point minus the ground height [m] (see above).
double range_height_innovation(const RangeBeam& beam, const Eigen::Vector3d& p_w_b,
                               const Eigen::Matrix3d& R_w_b, double range_m, double ground_z);

/// cos of the angle between the beam and straight down (1 level, ≤ 0 looking up or sideways).
double beam_cos_to_down(const RangeBeam& beam, const Eigen::Matrix3d& R_w_b);

/// 1 residual on a PoseManifold block. Throws InputError for σ ≤ 0 or a non-finite range.
std::shared_ptr<ceres::CostFunction> make_range_height_factor(const RangeBeam& beam, double range_m,
                                                              double ground_z, double sigma_m);

/// The same residual with the ground height g as a second, 1-D parameter block (pose, g):
/// ∂r/∂g = −1/σ. Used where the level itself is estimated (backend/pose_graph.hpp).
std::shared_ptr<ceres::CostFunction> make_range_height_level_factor(const RangeBeam& beam,
                                                                    double range_m, double sigma_m);

}  // namespace lpvimo
