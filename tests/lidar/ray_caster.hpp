// Test-local LiDAR simulator: a ray caster over planes, boxes and vertical cylinders with a
// spinning multi-beam pattern and per-point time while the sensor moves. Header-only so that
// bench/bench_lidar.cpp can use the same scenes. (The product simulator lives in sim/.)
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "lpvimo/core/se3.hpp"
#include "lpvimo/lidar/lidar_point.hpp"

namespace lpvimo::test {

/// Infinite plane n·x + d = 0.
struct SimPlane {
  Eigen::Vector3d n;
  double d;
};
/// Axis-aligned box, hit from outside (an object) or from inside (a room).
struct SimBox {
  Eigen::Vector3d lo, hi;
};
/// Vertical cylinder (a pillar) without caps.
struct SimCylinder {
  Eigen::Vector2d c_xy;
  double radius, z_lo, z_hi;
};

struct SimScene {
  std::vector<SimPlane> planes;
  std::vector<SimBox> boxes;
  std::vector<SimCylinder> cylinders;

  /// Distance along the unit ray o + t·u to the first surface, +inf when nothing is hit.
  double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& u) const {
    double best = std::numeric_limits<double>::infinity();
    auto take = [&](double t) {
      if (t > 1e-6 && t < best) best = t;
    };
    for (const SimPlane& p : planes) {
      const double den = p.n.dot(u);
      if (std::abs(den) > 1e-12) take(-(p.n.dot(o) + p.d) / den);
    }
    for (const SimBox& b : boxes) {
      double t_near = -std::numeric_limits<double>::infinity();
      double t_far = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) {
        if (std::abs(u[k]) < 1e-12) {
          if (o[k] < b.lo[k] || o[k] > b.hi[k]) t_far = -1.0;
          continue;
        }
        double t0 = (b.lo[k] - o[k]) / u[k], t1 = (b.hi[k] - o[k]) / u[k];
        if (t0 > t1) std::swap(t0, t1);
        t_near = std::max(t_near, t0);
        t_far = std::min(t_far, t1);
      }
      if (t_near <= t_far) take(t_near > 1e-6 ? t_near : t_far);
    }
    for (const SimCylinder& c : cylinders) {
      const Eigen::Vector2d d = o.head<2>() - c.c_xy, v = u.head<2>();
      const double a = v.squaredNorm(), bb = 2.0 * d.dot(v),
                   cc = d.squaredNorm() - c.radius * c.radius;
      const double disc = bb * bb - 4.0 * a * cc;
      if (a < 1e-12 || disc < 0.0) continue;
      for (double t : {(-bb - std::sqrt(disc)) / (2 * a), (-bb + std::sqrt(disc)) / (2 * a)}) {
        const double z = o.z() + t * u.z();
        if (t > 1e-6 && z >= c.z_lo && z <= c.z_hi) {
          take(t);
          break;
        }
      }
    }
    return best;
  }
};

/// Spinning multi-beam LiDAR: `rings` beams equally spaced in elevation, `columns` firings per
/// revolution, one revolution per `sweep_s`.
struct BeamPattern {
  int rings = 16;
  double min_elevation_deg = -15.0, max_elevation_deg = 15.0;
  int columns = 1800;
  double sweep_s = 0.1;
  double max_range_m = 100.0;
};
inline BeamPattern vlp16() { return {16, -15.0, 15.0, 1800, 0.1, 100.0}; }
inline BeamPattern hdl32() { return {32, -30.67, 10.67, 1084, 0.1, 100.0}; }
inline BeamPattern ring64() { return {64, -24.9, 2.0, 1000, 0.1, 120.0}; }
inline BeamPattern ring128() { return {128, -25.0, 15.0, 1024, 0.1, 200.0}; }
/// Test-name suffix for a parameterized test over patterns ("Rings16"), and how gtest (and so
/// ctest's test names) print one: its default printed the struct's bytes, padding included.
inline std::string beam_pattern_name(const ::testing::TestParamInfo<BeamPattern>& info) {
  return "Rings" + std::to_string(info.param.rings);
}
inline void PrintTo(const BeamPattern& p, std::ostream* os) { *os << p.rings << " rings"; }

/// A simulated scan and, for each point, its true surface point in the world.
struct SimScan {
  LidarScan scan;
  std::vector<Eigen::Vector3d> hits_w;
};

/// Casts every beam from the pose T_w_l(t) at its firing time t (seconds after `t_ns`); the
/// point is expressed in the LiDAR frame at that time, with Gaussian range noise `noise_m`.
inline SimScan simulate_scan(const SimScene& scene, const BeamPattern& beams,
                             const std::function<SE3(double)>& T_w_l_at, TimeNs t_ns = 0,
                             double noise_m = 0.0, unsigned seed = 1) {
  SimScan out;
  out.scan.t_ns = t_ns;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m > 0.0 ? noise_m : 1.0);
  const double step_deg =
      beams.rings > 1 ? (beams.max_elevation_deg - beams.min_elevation_deg) / (beams.rings - 1)
                      : 0.0;
  for (int col = 0; col < beams.columns; ++col) {
    const double t = beams.sweep_s * col / beams.columns;
    const SE3 T_w_l = T_w_l_at(t);
    const double az = 2.0 * M_PI * col / beams.columns;
    for (int ring = 0; ring < beams.rings; ++ring) {
      const double el = (beams.min_elevation_deg + step_deg * ring) * M_PI / 180.0;
      const Eigen::Vector3d u_l(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                std::sin(el));
      const double range = scene.cast(T_w_l.translation(), T_w_l.rotation() * u_l);
      if (!(range < beams.max_range_m)) continue;
      const double measured = range + (noise_m > 0.0 ? noise_m * noise(rng) : 0.0);
      const Eigen::Vector3d p_l = u_l * measured;
      out.scan.points.push_back({static_cast<float>(p_l.x()), static_cast<float>(p_l.y()),
                                 static_cast<float>(p_l.z()), 1.0f,
                                 static_cast<std::uint16_t>(ring), static_cast<float>(t)});
      out.hits_w.push_back(T_w_l * (u_l * range));
    }
  }
  return out;
}

/// A 40 m × 24 m × 6 m hall (seen from inside) with boxes and pillars that constrain all six
/// degrees of freedom; the sensor sits about 1.5 m above the floor near the middle.
inline SimScene room_scene() {
  SimScene s;
  s.boxes.push_back({{-22, -11, -1.5}, {18, 13, 4.5}});
  s.boxes.push_back({{4, 2, -1.5}, {6, 5, 0.5}});
  s.boxes.push_back({{-8, -6, -1.5}, {-5, -4, 1.5}});
  s.boxes.push_back({{10, -8, -1.5}, {12.5, -6.5, 2.5}});
  s.boxes.push_back({{-14, 5, -1.5}, {-12, 9, 0.0}});
  s.cylinders.push_back({{2.0, -4.0}, 0.4, -1.5, 4.5});
  s.cylinders.push_back({{-3.0, 6.0}, 0.3, -1.5, 4.5});
  s.cylinders.push_back({{9.0, 7.0}, 0.5, -1.5, 4.5});
  return s;
}

/// A long, featureless corridor along x (3 m wide, 3 m tall, 600 m long): degenerate along x.
inline SimScene corridor_scene() {
  SimScene s;
  s.boxes.push_back({{-300, -1.5, -1.5}, {300, 1.5, 1.5}});
  return s;
}

/// Flat ground only: degenerate in x, y and yaw.
inline SimScene open_field_scene() {
  SimScene s;
  s.planes.push_back({Eigen::Vector3d::UnitZ(), 1.5});
  return s;
}

/// The constant-twist pose T_w_l(t) = T_w_l0 · (Exp(ω·t), v·t), with ω, v in the start frame.
inline std::function<SE3(double)> constant_twist(const SE3& T_w_l0, const Eigen::Vector3d& omega,
                                                 const Eigen::Vector3d& v) {
  return [=](double t) {
    const double angle = omega.norm() * t;
    const Eigen::Quaterniond q =
        angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega.normalized()))
                  : Eigen::Quaterniond::Identity();
    return T_w_l0 * SE3(q, v * t);
  };
}

}  // namespace lpvimo::test
