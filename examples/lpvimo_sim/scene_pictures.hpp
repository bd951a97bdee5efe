// Pictures of a simulated scene: a top view of the world with the path, and the polarized RGB
// image of one frame (the paper's §III-A: R = DoP mapped −255d² + 510d, G = gray, B = AoP mapped
// (θ + π/2)·255/π).
#pragma once

#include <string>

#include "lpvimo/sim/polarization_camera.hpp"
#include "lpvimo/sim/scene_path.hpp"
#include "lpvimo/sim/scenes.hpp"

namespace lpvimo {

/// Writes a PNG top view (about `max_px` on the long side) of the world and the path.
void write_top_view(const std::string& path, const Scene& scene, const ScenePath& traj,
                    int max_px = 800);

/// Writes the polarized RGB image of a render (superpixel resolution) as PNG.
void write_polarized_rgb(const std::string& path, const PolarizationRender& render);

/// The paper's 8-bit mappings, as floats (no rounding).
double dop_to_gray(double dop);
double aop_to_gray(double aop_rad);

}  // namespace lpvimo
