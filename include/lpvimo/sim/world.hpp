// The simulated world: a ground plane z = 0 plus boxes (oriented by yaw and pitch, for walls,
// pillars, ramps, steps, benches, ceilings) and vertical cylinders (poles, pedestrians that walk
// back and forth), each with a material. Rays are cast through a uniform 2-D grid over x/y that
// lists the static primitives overlapping each cell; moving primitives are tested one by one.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "lpvimo/core/time.hpp"

namespace lpvimo {

/// Optical and magnetic properties of a surface.
struct Material {
  std::string name;
  double albedo = 0.5;            ///< mean diffuse reflectance (0..1)
  double texture_contrast = 0.0;  ///< relative albedo variation of the texture (0 = uniform)
  double texture_scale_m = 0.5;   ///< feature size of the texture [m]
  double refractive_index = 1.5;  ///< for the Fresnel polarization models
  double specular = 0.0;          ///< share of specular reflection in the radiance (0..1)
  double normal_roughness = 0.0;  ///< std of the micro-normal tilt [rad] (polarization texture)
  /// Slabs, boards, tiles or mats the surface is laid from (surface_panel.hpp): edge length [m]
  /// (0 = one seamless piece), the largest tilt of a panel's normal towards each of the face's two
  /// axes [rad] and the largest deviation of a panel's refractive index from refractive_index.
  double panel_size_m = 0.0;
  double panel_tilt_rad = 0.0;
  double panel_index_spread = 0.0;
  double lidar_reflectivity = 0.5;  ///< LiDAR intensity scale (0..1)
  bool low_texture = false;         ///< counted as a "low-texture region" in the statistics
};

/// A box, a vertical cylinder, or (kind kNone) the ground plane.
struct Primitive {
  enum class Kind { kBox, kCylinder };
  Kind kind = Kind::kBox;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();       ///< [m] (at t = 0 if moving)
  Eigen::Vector3d half_extent = Eigen::Vector3d::Ones();  ///< box half sizes in its own axes [m]
  double yaw_rad = 0.0;                                   ///< box rotation about z [rad]
  double pitch_rad = 0.0;  ///< box rotation about its own y after yaw (ramps) [rad]
  double radius_m = 0.5;   ///< cylinder radius [m]; half height is half_extent.z()
  int material = 0;        ///< index into World::materials
  /// Moving primitives: center(t) = center + walk_dir·amplitude·sin(2π t/period + phase).
  bool moving = false;
  Eigen::Vector3d walk_dir = Eigen::Vector3d::UnitX();
  double walk_amplitude_m = 0.0, walk_period_s = 10.0, walk_phase_rad = 0.0;

  /// Center at time t_s (seconds since the sequence start).
  Eigen::Vector3d center_at(double t_s) const;
  /// Box rotation Rz(yaw)·Ry(pitch) (w ← box), cached by World::finalize().
  Eigen::Matrix3d R_w_p = Eigen::Matrix3d::Identity();
};

/// A zone where the local magnetic field is disturbed (steel): B += field_uT·exp(−d²/radius²).
struct MagneticDisturbance {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    ///< [m]
  double radius_m = 2.0;                               ///< e-folding radius [m]
  Eigen::Vector3d field_uT = Eigen::Vector3d::Zero();  ///< added field at the center [µT]
};

/// The first surface a ray meets.
struct RayHit {
  double t = 0.0;                                     ///< distance along the unit ray [m]
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< hit point in w [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit surface normal facing the ray
  int material = 0;                                   ///< index into World::materials
  int primitive = -1;                                 ///< index into World::primitives; −1 ground
};

class World {
 public:
  std::vector<Material> materials;
  std::vector<Primitive> primitives;
  std::vector<MagneticDisturbance> disturbances;
  int ground_material = 0;  ///< material of the plane z = 0

  /// Builds the grid; call after the last primitive was added (cell size in metres).
  void finalize(double cell_m = 2.0);

  /// First hit of the ray origin + t·dir (dir unit) with t in (t_min, t_max] at time t_s.
  /// `dynamic` = false ignores the moving primitives (used to find the terrain height).
  bool cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max, double t_s,
            RayHit& hit, bool dynamic = true, double t_min = 1e-4) const;

  /// Height of the walkable surface under (x, y): the highest static hit of a ray cast down
  /// from 3 m (ramps, steps, kerbs), ignoring surfaces above 1 m (benches, ceilings…) [m].
  double terrain_height(double x, double y) const;

  /// Albedo at a surface point of `material` (texture included).
  double albedo_at(int material, const Eigen::Vector3d& point_w) const;

  /// Extra magnetic field of the disturbance zones at p_w [µT].
  Eigen::Vector3d disturbance_uT(const Eigen::Vector3d& p_w) const;

  /// x/y bounds of all primitives [m]: min x, min y, max x, max y.
  Eigen::Vector4d bounds() const { return bounds_; }

 private:
  bool hit_primitive(const Primitive& p, const Eigen::Vector3d& c, const Eigen::Vector3d& o,
                     const Eigen::Vector3d& d, double t_min, double t_best, RayHit& hit) const;
  // Names this finalized content for the per-thread cache of the moving objects' cells in
  // cast(): an address alone could be a later World's (or this one rebuilt).
  std::uint64_t generation_ = 0;
  double cell_m_ = 2.0;
  int nx_ = 0, ny_ = 0;
  Eigen::Vector4d bounds_ = Eigen::Vector4d::Zero();
  std::vector<std::vector<int>> cells_;  ///< static primitive indices per cell (row-major)
  std::vector<int> moving_;              ///< indices of moving primitives
  std::vector<int> unbounded_;           ///< static primitives not in the grid (none normally)
};

/// Smooth 3-D value noise in [0, 1] (deterministic hash of the integer lattice).
double value_noise(const Eigen::Vector3d& p);

}  // namespace lpvimo
