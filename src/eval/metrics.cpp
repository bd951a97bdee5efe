// Error statistics and the absolute pose error (see metrics.hpp).
#include "lpvimo/eval/metrics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

ErrorStats compute_stats(const std::vector<double>& errors) {
  if (errors.empty()) throw InputError("error statistics of an empty error series");
  ErrorStats s;
  s.count = errors.size();
  const double n = static_cast<double>(errors.size());
  double sum = 0.0;
  for (const double e : errors) {
    sum += e;
    s.sse += e * e;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(s.sse / n);
  double var = 0.0;  // two-pass variance: stable for errors far from zero
  for (const double e : errors) var += (e - s.mean) * (e - s.mean);
  s.stddev = std::sqrt(var / n);
  std::vector<double> sorted(errors);
  std::sort(sorted.begin(), sorted.end());
  s.min = sorted.front();
  s.max = sorted.back();
  const std::size_t mid = sorted.size() / 2;
  s.median = sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  return s;
}

double rotation_angle_rad(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(R).normalized();
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

ApeResult compute_ape(const PoseTrajectory& ref, const PoseTrajectory& est_aligned) {
  if (ref.size() != est_aligned.size() || ref.empty()) {
    throw InputError("APE: '" + est_aligned.name + "' (" + std::to_string(est_aligned.size()) +
                     " poses) and '" + ref.name + "' (" + std::to_string(ref.size()) +
                     " poses) must be matched pose by pose");
  }
  ApeResult r;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    // evo: translation part = p_est − p_ref; rotation = angle of R_est⁻¹·R_ref (ape_base).
    const Eigen::Vector3d d = est_aligned.position(i) - ref.position(i);
    r.translation_xyz_m.push_back(d);
    r.translation_m.push_back(d.norm());
    r.rotation_rad.push_back(
        rotation_angle_rad(est_aligned.rotation(i).transpose() * ref.rotation(i)));
  }
  r.translation = compute_stats(r.translation_m);
  r.rotation = compute_stats(r.rotation_rad);
  for (const Eigen::Vector3d& d : r.translation_xyz_m) {
    r.translation_axis_rmse_m += d.cwiseAbs2();
  }
  r.translation_axis_rmse_m =
      (r.translation_axis_rmse_m / static_cast<double>(ref.size())).cwiseSqrt();
  return r;
}

}  // namespace lpvimo
