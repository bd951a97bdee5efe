#include "lpvimo/sim/polarization_model.hpp"

#include <algorithm>
#include <cmath>

namespace lpvimo {

double Stokes::dop() const { return s0 > 0 ? std::sqrt(s1 * s1 + s2 * s2) / s0 : 0.0; }

double Stokes::aop() const {
  double a = 0.5 * std::atan2(s2, s1);
  if (a <= -M_PI / 2) a += M_PI;
  return a;
}

Stokes Stokes::from(double s0, double dop, double aop_rad) {
  return {s0, s0 * dop * std::cos(2 * aop_rad), s0 * dop * std::sin(2 * aop_rad)};
}

double diffuse_dop(double theta, double n) {
  const double s2 = std::sin(theta) * std::sin(theta), c = std::cos(theta);
  const double a = (n - 1 / n) * (n - 1 / n) * s2;
  const double b = 2 + 2 * n * n - (n + 1 / n) * (n + 1 / n) * s2 + 4 * c * std::sqrt(n * n - s2);
  return std::clamp(a / b, 0.0, 1.0);
}

double specular_dop(double theta, double n) {
  const double s2 = std::sin(theta) * std::sin(theta), c = std::cos(theta);
  const double num = 2 * s2 * c * std::sqrt(n * n - s2);
  const double den = n * n - s2 - n * n * s2 + 2 * s2 * s2;
  return den > 0 ? std::clamp(num / den, 0.0, 1.0) : 0.0;
}

double fresnel_reflectance(double theta, double n) {
  const double ci = std::cos(theta), si = std::sin(theta);
  const double st = si / n, ct = std::sqrt(std::max(0.0, 1 - st * st));
  const double rs = (ci - n * ct) / (ci + n * ct), rp = (n * ci - ct) / (n * ci + ct);
  return 0.5 * (rs * rs + rp * rp);
}

double polarizer_intensity(const Stokes& s, double th) {
  return 0.5 * (s.s0 + s.s1 * std::cos(2 * th) + s.s2 * std::sin(2 * th));
}

Stokes stokes_from_intensities(double i0, double i45, double i90, double i135) {
  return {(i0 + i45 + i90 + i135) / 2, i0 - i90, i45 - i135};
}

double image_angle(const Eigen::Vector3d& e_c, const Eigen::Vector3d& v_c) {
  const Eigen::Vector3d e = e_c - e_c.dot(v_c) * v_c;
  return std::atan2(e.y(), e.x());
}

}  // namespace lpvimo
