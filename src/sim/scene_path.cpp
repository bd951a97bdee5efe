#include "lpvimo/sim/scene_path.hpp"

#include <algorithm>
#include <cmath>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

namespace {
constexpr int kDegree = 5;

// Uniform cardinal B-spline of degree k on [0, k+1]:
// B_k(x) = 1/k! · Σ_{i=0}^{k+1} (−1)^i·C(k+1, i)·max(0, x − i)^k.
double cardinal_bspline(int k, double x) {
  if (x <= 0.0 || x >= k + 1) return 0.0;
  static constexpr double kInvFact[] = {1.0, 1.0, 0.5, 1.0 / 6, 1.0 / 24, 1.0 / 120};
  double sum = 0.0, binom = 1.0;
  for (int i = 0; i <= k + 1 && x > i; ++i) {
    double pw = 1.0;
    for (int e = 0; e < k; ++e) pw *= x - i;
    sum += (i % 2 ? -1.0 : 1.0) * binom * pw;
    binom = binom * (k + 1 - i) / (i + 1);
  }
  return sum * kInvFact[k];
}

// A scalar with its first two time derivatives, for the product and chain rules of the gait.
struct Jet {
  double v = 0, d = 0, dd = 0;
};
Jet operator*(const Jet& a, const Jet& b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2 * a.d * b.d + a.v * b.dd};
}
Jet operator+(const Jet& a, const Jet& b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
Jet jsin(const Jet& a) {
  return {std::sin(a.v), std::cos(a.v) * a.d, -std::sin(a.v) * a.d * a.d + std::cos(a.v) * a.dd};
}
Jet jcos(const Jet& a) {
  return {std::cos(a.v), -std::sin(a.v) * a.d, -std::cos(a.v) * a.d * a.d - std::sin(a.v) * a.dd};
}
Jet scaled(double s, const Jet& a) { return {s * a.v, s * a.d, s * a.dd}; }

// Quintic smoothstep 0 → 1 over [t0, t0 + T] (C² at both ends), with derivatives.
Jet smoothstep(double t, double t0, double T) {
  const double x = (t - t0) / T;
  if (x <= 0) return {0, 0, 0};
  if (x >= 1) return {1, 0, 0};
  return {x * x * x * (10 - 15 * x + 6 * x * x), 30 * x * x * (1 - x) * (1 - x) / T,
          60 * x * (1 - x) * (1 - 2 * x) / (T * T)};
}

double wrap_to(double angle, double reference) {
  while (angle - reference > M_PI) angle -= 2 * M_PI;
  while (angle - reference < -M_PI) angle += 2 * M_PI;
  return angle;
}
}  // namespace

ScenePath::ScenePath(const std::vector<Eigen::Vector2d>& wp, const World& world,
                     const RigConfig& rig, TimeNs t_begin_ns)
    : rig_(rig), t_begin_ns_(t_begin_ns) {
  if (wp.size() < 2) throw ConfigError("scene path: at least two waypoints are needed");
  if (rig.speed_mps <= 0 || rig.corner_speed_mps <= 0 || rig.knot_dt_s <= 0) {
    throw ConfigError("scene path: speeds and knot_dt_s must be positive");
  }
  // Sharp corners (turn > 30°) slow the rig down.
  std::vector<double> s_wp(wp.size(), 0.0);
  for (std::size_t i = 1; i < wp.size(); ++i) s_wp[i] = s_wp[i - 1] + (wp[i] - wp[i - 1]).norm();
  std::vector<double> corners;
  for (std::size_t i = 1; i + 1 < wp.size(); ++i) {
    const Eigen::Vector2d a = (wp[i] - wp[i - 1]).normalized(),
                          b = (wp[i + 1] - wp[i]).normalized();
    if (a.dot(b) < std::cos(M_PI / 6)) corners.push_back(s_wp[i]);
  }
  corners.push_back(0.0);
  corners.push_back(s_wp.back());
  // 0 at a sharp corner (and the ends), rising to 1 at corner_zone_m from it.
  auto away_from_corners = [&](double s) {
    double d = 1e9;
    for (double c : corners) d = std::min(d, std::abs(s - c));
    return std::min(1.0, d / rig.corner_zone_m);
  };
  auto speed_at = [&](double s) {
    return rig.corner_speed_mps + (rig.speed_mps - rig.corner_speed_mps) * away_from_corners(s);
  };
  auto point_at = [&](double s, Eigen::Vector2d& dir) {
    std::size_t i = 1;
    while (i + 1 < wp.size() && s_wp[i] < s) ++i;
    dir = (wp[i] - wp[i - 1]).normalized();
    const double f =
        std::clamp((s - s_wp[i - 1]) / std::max(1e-9, s_wp[i] - s_wp[i - 1]), 0.0, 1.0);
    return Eigen::Vector2d(wp[i - 1] + f * (wp[i] - wp[i - 1]));
  };
  // Control points at the arc length reached in one knot interval at the local speed.
  std::vector<double> s_ctrl{0.0};
  while (s_ctrl.back() < s_wp.back()) {
    s_ctrl.push_back(
        std::min(s_wp.back(), s_ctrl.back() + speed_at(s_ctrl.back()) * rig.knot_dt_s));
  }
  const int hold = kDegree + static_cast<int>(std::ceil(rig.static_s / rig.knot_dt_s));
  double yaw_prev = 0.0;
  std::vector<std::array<double, 5>> moving;
  for (std::size_t k = 0; k < s_ctrl.size(); ++k) {
    Eigen::Vector2d dir;
    const Eigen::Vector2d p_line = point_at(s_ctrl[k], dir);
    double yaw = std::atan2(dir.y(), dir.x());
    yaw = k == 0 ? yaw : wrap_to(yaw, yaw_prev);
    yaw_prev = yaw;
    Eigen::Vector2d p = p_line;
    double height = rig.body_height_m;
    if (rig.kind == RigConfig::Kind::kMultirotor) {
      // Take-off and landing over takeoff_m of path; the waves ride on the cruise between.
      const double s = s_ctrl[k], L = s_wp.back();
      const double fade = smoothstep(s, 0.0, rig.takeoff_m).v *
                          (1.0 - smoothstep(s, L - rig.takeoff_m, rig.takeoff_m).v);
      // The weave is along the segment's left axis, which turns at a corner: none there.
      const Eigen::Vector2d left(-dir.y(), dir.x());
      p += fade * away_from_corners(s) * rig.weave_m *
           std::sin(2 * M_PI * s / rig.weave_wavelength_m) * left;
      height = rig.landed_height_m +
               fade * (rig.body_height_m - rig.landed_height_m +
                       rig.altitude_m * std::sin(2 * M_PI * s / rig.altitude_wavelength_m));
      yaw += fade * rig.yaw_rad * std::sin(2 * M_PI * s / rig.yaw_wavelength_m);
    }
    const double z = world.terrain_height(p.x(), p.y());
    double pitch = 0.0;
    if (rig.kind == RigConfig::Kind::kCart) {
      // A cart follows the slope of the terrain along its heading (nose up when climbing).
      const double ds = 0.3;
      const double dz = world.terrain_height(p.x() + ds * dir.x(), p.y() + ds * dir.y()) -
                        world.terrain_height(p.x() - ds * dir.x(), p.y() - ds * dir.y());
      pitch = -std::atan2(dz, 2 * ds);
    }
    moving.push_back({p.x(), p.y(), z + height, yaw, pitch});
  }
  for (int i = 0; i < hold; ++i) ctrl_.push_back(moving.front());
  ctrl_.insert(ctrl_.end(), moving.begin(), moving.end());
  for (int i = 0; i < hold; ++i) ctrl_.push_back(moving.back());
  // Valid parameter range u ∈ [k, N]: every u there has its full set of k + 1 control points.
  const double duration_s = (static_cast<double>(ctrl_.size()) - kDegree) * rig.knot_dt_s;
  t_end_ns_ = t_begin_ns_ + s_to_ns(duration_s);
}

std::array<double, 5> ScenePath::eval(double u, int m) const {
  // S^(m)(u) = Σ_j (∇^m P)_j · B_{k−m}(u − j) / Δt^m,  ∇ the backward difference.
  const int k = kDegree - m;
  const int j_hi = static_cast<int>(std::floor(u));
  std::array<double, 5> sum{};
  for (int j = j_hi - k; j <= j_hi; ++j) {
    const double b = cardinal_bspline(k, u - j);
    if (b == 0.0) continue;
    double binom = 1.0;
    for (int r = 0; r <= m; ++r) {
      const int idx = std::clamp(j - r, 0, static_cast<int>(ctrl_.size()) - 1);
      const double w = (r % 2 ? -1.0 : 1.0) * binom * b;
      for (std::size_t c = 0; c < 5; ++c) sum[c] += w * ctrl_[static_cast<std::size_t>(idx)][c];
      binom = binom * (m - r) / (r + 1);
    }
  }
  const double scale = 1.0 / std::pow(rig_.knot_dt_s, m);
  for (double& v : sum) v *= scale;
  return sum;
}

Kinematics ScenePath::at(TimeNs t_ns) const {
  if (t_ns < t_begin_ns_ || t_ns > t_end_ns_) {
    throw InputError("scene path: time " + std::to_string(t_ns) + " ns outside [" +
                     std::to_string(t_begin_ns_) + ", " + std::to_string(t_end_ns_) + "]");
  }
  const double t = ns_to_s(t_ns - t_begin_ns_);
  const double u = std::min(kDegree + t / rig_.knot_dt_s, static_cast<double>(ctrl_.size()) - 1e-9);
  const std::array<double, 5> e0 = eval(u, 0), e1 = eval(u, 1), e2 = eval(u, 2);
  auto jet = [&](std::size_t c) { return Jet{e0[c], e1[c], e2[c]}; };
  Jet x = jet(0), y = jet(1), z = jet(2), yaw = jet(3), pitch = jet(4), roll{};
  if (rig_.kind == RigConfig::Kind::kHandHeld) {
    const double T = ns_to_s(t_end_ns_ - t_begin_ns_);
    const Jet env = smoothstep(t, rig_.static_s, rig_.gait_ramp_s) *
                    (Jet{1, 0, 0} + scaled(-1, smoothstep(t, T - rig_.static_s - rig_.gait_ramp_s,
                                                          rig_.gait_ramp_s)));
    const double w = 2 * M_PI * rig_.step_hz;
    const Jet step{w * t, w, 0}, stride{0.5 * w * t, 0.5 * w, 0};
    const Jet bob = env * scaled(rig_.bob_m, jsin(step));
    const Jet sway = env * scaled(rig_.sway_m, jsin(stride));
    // Sway along the body's left axis n(ψ) = (−sin ψ, cos ψ).
    x = x + scaled(-1, sway * jsin(yaw));
    y = y + sway * jcos(yaw);
    z = z + bob;
    roll = env * scaled(rig_.roll_rad, jsin(stride + Jet{0.5, 0, 0}));
    pitch = pitch + env * scaled(rig_.pitch_rad, jsin(step + Jet{1.0, 0, 0}));
  }
  if (rig_.kind == RigConfig::Kind::kMultirotor) {
    // A multirotor's thrust is along its body z, so b_z ∥ f = a + g·e_z (no drag). With
    // R = Rz(ψ)·Ry(θ)·Rx(φ), b_z = Rz(ψ)·(sinθ cosφ, −sinφ, cosθ cosφ); in the heading frame
    // h = Rz(ψ)ᵀ·f = (u, v, w):  θ = atan2(u, w),  φ = atan2(−v, r),  r = √(u² + w²).
    // Rates from the jerk j = ḟ:  u̇ = c·j_x + s·j_y + ψ̇·v,  v̇ = −s·j_x + c·j_y − ψ̇·u,  ẇ = j_z;
    // θ̇ = (u̇w − uẇ)/r²,  ṙ = (uu̇ + wẇ)/r,  φ̇ = (vṙ − v̇r)/(v² + r²).
    const std::array<double, 5> e3 = eval(u, 3);
    const double c = std::cos(yaw.v), s = std::sin(yaw.v);
    const double fx = x.dd, fy = y.dd, fz = z.dd + rig_.gravity_mps2;
    const double hu = c * fx + s * fy, hv = -s * fx + c * fy, hw = fz;
    const double du = c * e3[0] + s * e3[1] + yaw.d * hv, dv = -s * e3[0] + c * e3[1] - yaw.d * hu,
                 dw = e3[2];
    const double r = std::hypot(hu, hw), dr = (hu * du + hw * dw) / r;
    pitch = Jet{std::atan2(hu, hw), (du * hw - hu * dw) / (r * r), 0.0};
    roll = Jet{std::atan2(-hv, r), (hv * dr - dv * r) / (hv * hv + r * r), 0.0};
  }
  Kinematics k;
  const double cr = std::cos(roll.v), sr = std::sin(roll.v), cp = std::cos(pitch.v),
               sp = std::sin(pitch.v);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw.v, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch.v, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll.v, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  k.T_w_b = SE3(R, Eigen::Vector3d(x.v, y.v, z.v));
  k.v_w = Eigen::Vector3d(x.d, y.d, z.d);
  k.a_w = Eigen::Vector3d(x.dd, y.dd, z.dd);
  // Body rates of R = Rz(ψ)·Ry(θ)·Rx(φ).
  k.omega_b = Eigen::Vector3d(roll.d - yaw.d * sp, pitch.d * cr + yaw.d * sr * cp,
                              -pitch.d * sr + yaw.d * cr * cp);
  return k;
}

double ScenePath::length_m() const {
  double len = 0.0;
  const TimeNs step = 10'000'000;
  Eigen::Vector3d prev = at(t_begin_ns_).T_w_b.translation();
  for (TimeNs t = t_begin_ns_ + step; t <= t_end_ns_; t += step) {
    const Eigen::Vector3d p = at(t).T_w_b.translation();
    len += (p - prev).norm();
    prev = p;
  }
  return len;
}

}  // namespace lpvimo
