#include "lpvimo/sim/world.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double lattice(std::int64_t x, std::int64_t y, std::int64_t z) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

double smooth(double t) { return t * t * (3.0 - 2.0 * t); }

Eigen::Matrix3d box_rotation(const Primitive& p) {
  return (Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(p.pitch_rad, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

// Half extents of the primitive's x/y footprint in w (conservative for boxes).
Eigen::Vector2d footprint(const Primitive& p) {
  if (p.kind == Primitive::Kind::kCylinder) return Eigen::Vector2d(p.radius_m, p.radius_m);
  const Eigen::Matrix3d R = box_rotation(p);
  const Eigen::Vector3d e = R.cwiseAbs() * p.half_extent;
  return e.head<2>();
}
}  // namespace

double value_noise(const Eigen::Vector3d& p) {
  const Eigen::Vector3d f = p.array().floor();
  const auto ix = static_cast<std::int64_t>(f.x()), iy = static_cast<std::int64_t>(f.y()),
             iz = static_cast<std::int64_t>(f.z());
  const double u = smooth(p.x() - f.x()), v = smooth(p.y() - f.y()), w = smooth(p.z() - f.z());
  double c[2][2];
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      c[a][b] = lattice(ix + a, iy + b, iz) * (1 - w) + lattice(ix + a, iy + b, iz + 1) * w;
    }
  }
  const double x0 = c[0][0] * (1 - v) + c[0][1] * v, x1 = c[1][0] * (1 - v) + c[1][1] * v;
  return x0 * (1 - u) + x1 * u;
}

Eigen::Vector3d Primitive::center_at(double t_s) const {
  if (!moving) return center;
  return center +
         walk_dir * walk_amplitude_m * std::sin(2.0 * M_PI * t_s / walk_period_s + walk_phase_rad);
}

void World::finalize(double cell_m) {
  static std::atomic<std::uint64_t> finalized{0};
  generation_ = ++finalized;
  if (primitives.empty()) {
    bounds_ = Eigen::Vector4d(-1, -1, 1, 1);
  } else {
    bounds_ = Eigen::Vector4d(kInf, kInf, -kInf, -kInf);
  }
  for (const Primitive& p : primitives) {
    if (p.material < 0 || p.material >= static_cast<int>(materials.size())) {
      throw ConfigError("world: primitive with material index " + std::to_string(p.material) +
                        " outside the " + std::to_string(materials.size()) + " materials");
    }
    const Eigen::Vector2d e =
        footprint(p) + Eigen::Vector2d::Constant(p.moving ? p.walk_amplitude_m : 0.0);
    bounds_.head<2>() = bounds_.head<2>().cwiseMin(p.center.head<2>() - e);
    bounds_.tail<2>() = bounds_.tail<2>().cwiseMax(p.center.head<2>() + e);
  }
  cell_m_ = cell_m;
  nx_ = std::max(1, static_cast<int>(std::ceil((bounds_[2] - bounds_[0]) / cell_m_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((bounds_[3] - bounds_[1]) / cell_m_)));
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  for (Primitive& p : primitives) p.R_w_p = box_rotation(p);
  moving_.clear();
  for (int i = 0; i < static_cast<int>(primitives.size()); ++i) {
    const Primitive& p = primitives[static_cast<std::size_t>(i)];
    if (p.moving) {
      moving_.push_back(i);
      continue;
    }
    const Eigen::Vector2d e = footprint(p);
    const int x0 =
        std::clamp(static_cast<int>((p.center.x() - e.x() - bounds_[0]) / cell_m_), 0, nx_ - 1);
    const int x1 =
        std::clamp(static_cast<int>((p.center.x() + e.x() - bounds_[0]) / cell_m_), 0, nx_ - 1);
    const int y0 =
        std::clamp(static_cast<int>((p.center.y() - e.y() - bounds_[1]) / cell_m_), 0, ny_ - 1);
    const int y1 =
        std::clamp(static_cast<int>((p.center.y() + e.y() - bounds_[1]) / cell_m_), 0, ny_ - 1);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) cells_[static_cast<std::size_t>(y) * nx_ + x].push_back(i);
    }
  }
}

bool World::hit_primitive(const Primitive& p, const Eigen::Vector3d& c, const Eigen::Vector3d& o,
                          const Eigen::Vector3d& d, double t_min, double t_best,
                          RayHit& hit) const {
  if (p.kind == Primitive::Kind::kBox) {
    // Slab test in the box's own axes; the entering slab gives the face normal.
    const Eigen::Matrix3d& R = p.R_w_p;
    const Eigen::Vector3d ol = R.transpose() * (o - c), dl = R.transpose() * d;
    double t_near = -kInf, t_far = kInf;
    int axis = 0;
    double sign = 1.0;
    for (int i = 0; i < 3; ++i) {
      const double h = p.half_extent[i];
      if (std::abs(dl[i]) < 1e-12) {
        if (std::abs(ol[i]) > h) return false;
        continue;
      }
      double t1 = (-h - ol[i]) / dl[i], t2 = (h - ol[i]) / dl[i];
      double s = -1.0;  // entering through the −h face
      if (t1 > t2) {
        std::swap(t1, t2);
        s = 1.0;
      }
      if (t1 > t_near) {
        t_near = t1;
        axis = i;
        sign = s;
      }
      t_far = std::min(t_far, t2);
      if (t_near > t_far) return false;
    }
    if (t_near <= t_min || t_near >= t_best) return false;
    hit.t = t_near;
    hit.normal = R.col(axis) * sign;
  } else {
    const double hz = p.half_extent.z();
    double t_hit = kInf;
    Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
    const Eigen::Vector2d oc = o.head<2>() - c.head<2>(), dxy = d.head<2>();
    const double a = dxy.squaredNorm();
    if (a > 1e-14) {
      const double b = oc.dot(dxy), cc = oc.squaredNorm() - p.radius_m * p.radius_m;
      const double disc = b * b - a * cc;
      if (disc >= 0) {
        const double t = (-b - std::sqrt(disc)) / a;
        const double z = o.z() + t * d.z() - c.z();
        if (t > t_min && std::abs(z) <= hz) {
          t_hit = t;
          n << (oc + t * dxy) / p.radius_m, 0.0;
        }
      }
    }
    if (std::abs(d.z()) > 1e-12) {
      const double cap = d.z() < 0 ? c.z() + hz : c.z() - hz;
      const double t = (cap - o.z()) / d.z();
      if (t > t_min && t < t_hit && (oc + t * dxy).squaredNorm() <= p.radius_m * p.radius_m) {
        t_hit = t;
        n = Eigen::Vector3d(0, 0, d.z() < 0 ? 1.0 : -1.0);
      }
    }
    if (t_hit >= t_best) return false;
    hit.t = t_hit;
    hit.normal = n;
  }
  hit.point = o + hit.t * d;
  hit.material = p.material;
  return true;
}

bool World::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, double t_s,
                 RayHit& hit, bool dynamic, double t_min) const {
  double t_best = t_max;
  bool found = false;
  // The ground plane z = 0 first: it bounds every later search.
  if (d.z() < -1e-12 && o.z() > 0.0) {
    const double t = -o.z() / d.z();
    if (t > t_min && t < t_best) {
      t_best = t;
      found = true;
      hit.t = t;
      hit.point = o + t * d;
      hit.normal = Eigen::Vector3d::UnitZ();
      hit.material = ground_material;
      hit.primitive = -1;
    }
  }
  RayHit h;
  // Moving objects are put into their own grid once per time (the rays of one LiDAR column or
  // of one camera frame share it), so a ray tests only those in the cells it crosses.
  struct MovingCache {
    std::uint64_t generation = 0;  // of the World the cells were built for (0: none)
    double t = std::numeric_limits<double>::quiet_NaN();
    std::vector<Eigen::Vector3d> centers;  // per primitive index (moving only)
    std::vector<std::vector<int>> cells;   // moving primitive indices per cell
    std::vector<std::size_t> touched;      // cells to clear on the next rebuild
  };
  thread_local MovingCache mc;
  const bool use_moving = dynamic && !moving_.empty();
  if (use_moving && (mc.generation != generation_ || mc.t != t_s)) {
    if (mc.generation != generation_) {
      mc.cells.assign(cells_.size(), {});
      mc.touched.clear();
      mc.centers.assign(primitives.size(), Eigen::Vector3d::Zero());
    }
    for (std::size_t c : mc.touched) mc.cells[c].clear();
    mc.touched.clear();
    for (int i : moving_) {
      const Primitive& p = primitives[static_cast<std::size_t>(i)];
      const Eigen::Vector3d c = p.center_at(t_s);
      mc.centers[static_cast<std::size_t>(i)] = c;
      const Eigen::Vector2d e = footprint(p);
      const int x0 =
          std::clamp(static_cast<int>((c.x() - e.x() - bounds_[0]) / cell_m_), 0, nx_ - 1);
      const int x1 =
          std::clamp(static_cast<int>((c.x() + e.x() - bounds_[0]) / cell_m_), 0, nx_ - 1);
      const int y0 =
          std::clamp(static_cast<int>((c.y() - e.y() - bounds_[1]) / cell_m_), 0, ny_ - 1);
      const int y1 =
          std::clamp(static_cast<int>((c.y() + e.y() - bounds_[1]) / cell_m_), 0, ny_ - 1);
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const std::size_t cell = static_cast<std::size_t>(y) * nx_ + x;
          if (mc.cells[cell].empty()) mc.touched.push_back(cell);
          mc.cells[cell].push_back(i);
        }
      }
    }
    mc.generation = generation_;
    mc.t = t_s;
  }
  // 2-D DDA through the grid (Amanatides & Woo), clipped to the grid's x/y box.
  double t0 = 0.0, t1 = t_best;
  for (int a = 0; a < 2; ++a) {
    const double lo = bounds_[a], hi = bounds_[a + 2];
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < lo || o[a] > hi) return found;
      continue;
    }
    double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return found;
  const Eigen::Vector3d start = o + t0 * d;
  int cx = std::clamp(static_cast<int>((start.x() - bounds_[0]) / cell_m_), 0, nx_ - 1);
  int cy = std::clamp(static_cast<int>((start.y() - bounds_[1]) / cell_m_), 0, ny_ - 1);
  const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
  auto next_boundary = [&](int c, int axis, int s) {
    if (std::abs(d[axis]) < 1e-12) return kInf;
    const double edge = bounds_[axis] + (c + (s > 0 ? 1 : 0)) * cell_m_;
    return (edge - o[axis]) / d[axis];
  };
  double tx = next_boundary(cx, 0, sx), ty = next_boundary(cy, 1, sy);
  const double dtx = std::abs(d.x()) < 1e-12 ? kInf : cell_m_ / std::abs(d.x());
  const double dty = std::abs(d.y()) < 1e-12 ? kInf : cell_m_ / std::abs(d.y());
  // Mailbox: a primitive spanning several cells is tested once per ray (each test covers the
  // whole ray, not only the cell's segment). One mailbox per thread, so casts may run in parallel.
  thread_local std::vector<std::uint64_t> mailbox;
  thread_local std::uint64_t ray_id = 0;
  if (mailbox.size() < primitives.size()) mailbox.assign(primitives.size(), 0);
  ++ray_id;
  while (true) {
    const double t_exit = std::min(tx, ty);
    const std::size_t cell = static_cast<std::size_t>(cy) * nx_ + cx;
    for (int i : cells_[cell]) {
      std::uint64_t& seen = mailbox[static_cast<std::size_t>(i)];
      if (seen == ray_id) continue;
      seen = ray_id;
      const Primitive& p = primitives[static_cast<std::size_t>(i)];
      if (hit_primitive(p, p.center, o, d, t_min, t_best, h)) {
        t_best = h.t;
        hit = h;
        hit.primitive = i;
        found = true;
      }
    }
    if (use_moving) {
      for (int i : mc.cells[cell]) {
        std::uint64_t& seen = mailbox[static_cast<std::size_t>(i)];
        if (seen == ray_id) continue;
        seen = ray_id;
        if (hit_primitive(primitives[static_cast<std::size_t>(i)],
                          mc.centers[static_cast<std::size_t>(i)], o, d, t_min, t_best, h)) {
          t_best = h.t;
          hit = h;
          hit.primitive = i;
          found = true;
        }
      }
    }
    if (t_best <= t_exit || t_exit > t1) break;
    if (tx < ty) {
      cx += sx;
      tx += dtx;
      if (cx < 0 || cx >= nx_) break;
    } else {
      cy += sy;
      ty += dty;
      if (cy < 0 || cy >= ny_) break;
    }
  }
  return found;
}

double World::terrain_height(double x, double y) const {
  RayHit h;
  const Eigen::Vector3d o(x, y, 1.0);
  if (!cast(o, Eigen::Vector3d(0, 0, -1), 2.0, 0.0, h, false)) return 0.0;
  return o.z() - h.t;
}

double World::albedo_at(int material, const Eigen::Vector3d& p) const {
  const Material& m = materials[static_cast<std::size_t>(material)];
  if (m.texture_contrast <= 0.0) return m.albedo;
  // Two octaves of value noise: blotches of texture_scale_m plus finer grain.
  const Eigen::Vector3d q = p / m.texture_scale_m;
  const double n = 0.7 * value_noise(q) + 0.3 * value_noise(3.1 * q + Eigen::Vector3d(17, 5, 3));
  return std::clamp(m.albedo * (1.0 + m.texture_contrast * (2.0 * n - 1.0)), 0.0, 1.0);
}

Eigen::Vector3d World::disturbance_uT(const Eigen::Vector3d& p) const {
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const MagneticDisturbance& z : disturbances) {
    b += z.field_uT * std::exp(-(p - z.center).squaredNorm() / (z.radius_m * z.radius_m));
  }
  return b;
}

}  // namespace lpvimo
