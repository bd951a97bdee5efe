// The five scenes modelled on the paper's §IV (sports courts under a building, a playground):
//   a — small court, many zigzags, ≈166 m, wheeled cart, ramp hump (height change)
//   b — small court, many moving pedestrians, ≈144 m, hand-held, flat
//   c — large court, LiDAR-degraded and feature-sparse, ≈233 m, wheeled cart, flat
//   d — small court + volleyball court, more pedestrians, ≈256 m, hand-held, steps and a kerb
//   e — open playground, LiDAR-degraded and feature-sparse, ≈480 m, hand-held, kerbs and a mound
// and two that are not in the paper:
//   f — covered hall, every large surface a smooth coating (low texture), ≈152 m, hand-held
//   g — the hall of f flown by a multirotor (take-off, waves in height, side and yaw)
// Geometry is fixed per scene (independent of the noise seed). Layouts in docs/scenes.md.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "lpvimo/sim/scene_path.hpp"
#include "lpvimo/sim/world.hpp"

namespace lpvimo {

struct Scene {
  char id = 'a';
  std::string description;
  World world;                             ///< finalized
  std::vector<Eigen::Vector2d> waypoints;  ///< path in the x/y plane [m]
  RigConfig rig;
  double paper_length_m = 0.0;  ///< the paper's path length for this scene [m]
};

/// Builds scene 'a'..'g'; ConfigError for any other id.
Scene make_scene(char id);

}  // namespace lpvimo
