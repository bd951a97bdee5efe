// Panels of a laid surface. Real low-texture surfaces are assembled from slabs, boards, tiles or
// mats (floor slabs, plasterboard, modular court tiles, rubber mats), each laid with a small error
// in its orientation and coated separately (a slightly different refractive index). Their albedo
// is the same, so the intensity hardly changes from panel to panel, but the DoP and AoP follow
// the normal and the index through Fresnel (docs/scenes.md §"Surface panels"): the joints show
// up in polarization, fixed on the surface.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "lpvimo/sim/world.hpp"

namespace lpvimo {

/// The panel a ray hit lies on.
struct SurfacePanel {
  Eigen::Vector3d normal_w = Eigen::Vector3d::UnitZ();  ///< the panel's unit normal (ray side)
  double refractive_index = 1.5;                        ///< of the panel's coating
  std::uint64_t id = 0;  ///< identifies the panel (primitive, face, panel indices)
};

/// The panel under `hit` (a hit returned by World::cast at time t_s). Panels are laid on the
/// ground plane in world x/y from the origin and on each box face in the face's own axes from
/// its corner, so they move with the surface. Materials without panels (panel_size_m = 0) and
/// cylinders give the geometric normal and the material's index.
SurfacePanel surface_panel(const World& world, const RayHit& hit, double t_s);

}  // namespace lpvimo
