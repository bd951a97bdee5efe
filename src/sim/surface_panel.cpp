#include "lpvimo/sim/surface_panel.hpp"

#include <cmath>

namespace lpvimo {

namespace {
// SplitMix64 finalizer: a well-mixed 64-bit hash of the panel's key.
std::uint64_t mix(std::uint64_t h) {
  h += 0x9E3779B97F4A7C15ull;
  h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
  h = (h ^ (h >> 27)) * 0x94D049BB133111EBull;
  return h ^ (h >> 31);
}

// Uniform in [−1, 1] from the hash and a salt (one independent number per salt).
double uniform_pm1(std::uint64_t id, std::uint64_t salt) {
  return static_cast<double>(mix(id ^ (salt * 0xD1B54A32D192ED03ull)) >> 11) *
             (2.0 / 9007199254740992.0) -
         1.0;
}
}  // namespace

SurfacePanel surface_panel(const World& world, const RayHit& hit, double t_s) {
  SurfacePanel out;
  out.normal_w = hit.normal;
  const Material& m = world.materials[static_cast<std::size_t>(hit.material)];
  out.refractive_index = m.refractive_index;
  if (m.panel_size_m <= 0.0) return out;
  // Tangent axes and surface coordinates [m] of the face that was hit.
  Eigen::Vector3d t1, t2;
  double u = 0.0, v = 0.0;
  std::uint64_t face = 0;
  if (hit.primitive < 0) {
    t1 = Eigen::Vector3d::UnitX();
    t2 = Eigen::Vector3d::UnitY();
    u = hit.point.x();
    v = hit.point.y();
  } else {
    const Primitive& p = world.primitives[static_cast<std::size_t>(hit.primitive)];
    if (p.kind != Primitive::Kind::kBox) return out;
    const Eigen::Vector3d q = p.R_w_p.transpose() * (hit.point - p.center_at(t_s));
    const Eigen::Vector3d n_p = p.R_w_p.transpose() * hit.normal;
    int k = 0;
    n_p.cwiseAbs().maxCoeff(&k);
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    t1 = p.R_w_p.col(a);
    t2 = p.R_w_p.col(b);
    u = q[a] + p.half_extent[a];
    v = q[b] + p.half_extent[b];
    face = static_cast<std::uint64_t>(hit.primitive + 1) * 8 + 2 * k + (n_p[k] > 0 ? 1 : 0);
  }
  const auto iu = static_cast<std::int64_t>(std::floor(u / m.panel_size_m));
  const auto iv = static_cast<std::int64_t>(std::floor(v / m.panel_size_m));
  out.id = mix(mix(mix(face) ^ static_cast<std::uint64_t>(iu)) ^ static_cast<std::uint64_t>(iv));
  // Each panel tilts about the face's two axes by up to panel_tilt_rad (uniform).
  const double a1 = m.panel_tilt_rad * uniform_pm1(out.id, 1);
  const double a2 = m.panel_tilt_rad * uniform_pm1(out.id, 2);
  out.normal_w = (hit.normal + std::tan(a1) * t1 + std::tan(a2) * t2).normalized();
  out.refractive_index = m.refractive_index + m.panel_index_spread * uniform_pm1(out.id, 3);
  return out;
}

}  // namespace lpvimo
