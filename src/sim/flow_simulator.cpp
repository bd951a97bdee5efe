#include "lpvimo/sim/flow_simulator.hpp"

#include <algorithm>
#include <cmath>

namespace lpvimo {

Eigen::Vector3d flow_sensor_velocity(const Kinematics& k, const SE3& T_b_f) {
  const Eigen::Vector3d v_b =
      k.T_w_b.rotation().transpose() * k.v_w + k.omega_b.cross(T_b_f.translation());
  return T_b_f.rotation().transpose() * v_b;
}

std::optional<FlowSample> simulate_flow(const FlowSimConfig& c, const World& world,
                                        const Kinematics& k, const SE3& T_b_f, TimeNs t_ns,
                                        double t_s, std::mt19937_64& rng, double* height_out,
                                        double* range_out) {
  std::normal_distribution<double> g(0.0, 1.0);
  const double n1 = g(rng), n2 = g(rng), n3 = g(rng), nq = g(rng);  // fixed draws per sample
  const SE3 T_w_f = k.T_w_b * T_b_f;
  const Eigen::Vector3d axis_w = T_w_f.rotation().col(2);
  RayHit hit;
  if (!world.cast(T_w_f.translation(), axis_w, c.max_height_m, t_s, hit)) return std::nullopt;
  const double d = hit.t;
  if (height_out) *height_out = d;
  // Quality: the texture contrast the module sees (√ of the albedo contrast, 0.04 → 255),
  // falling off above 2 m, plus jitter.
  const Material& m = world.materials[static_cast<std::size_t>(hit.material)];
  const double q = 255.0 * std::sqrt(std::max(0.0, m.texture_contrast) / 0.04) *
                       std::exp(-std::max(0.0, d - 2.0) / 3.0) +
                   10.0 * nq;
  const int quality = static_cast<int>(std::clamp(std::lround(q), 0L, 255L));
  if (quality < c.min_quality) return std::nullopt;
  const Eigen::Vector3d v_f = flow_sensor_velocity(k, T_b_f);
  FlowSample s;
  s.t_ns = t_ns;
  s.quality = quality;
  s.angular = c.angular;
  if (c.angular) {
    // The Crazyflie form holds in axes u = (x_f, −y_f, −z_f): z up, looking along −z.
    const Eigen::Vector3d w_f = T_b_f.rotation().transpose() * k.omega_b;
    const double vx = v_f.x(), vy = -v_f.y(), wx = w_f.x(), wy = -w_f.y();
    s.flow_x_radps = vx / d - wy + c.angular_noise_radps * n1;
    s.flow_y_radps = vy / d + wx + c.angular_noise_radps * n2;
    if (range_out) *range_out = d + c.range_noise_m * n3;
  } else {
    s.v_x_mps = v_f.x() + c.velocity_noise_mps * d * n1;
    s.v_y_mps = v_f.y() + c.velocity_noise_mps * d * n2;
    s.height_m = d + c.height_noise_m * d * n3;
  }
  return s;
}

}  // namespace lpvimo
