// The paper's effects measured on the simulator's own ground truth:
// - LiDAR degeneracy: per scan, the smallest eigenvalue (per point) of the translational
//   point-to-plane information Σ n·nᵀ built from the true normals of the scan's hits;
// - polarization features: Shi-Tomasi corners (quality 0.9) in the low-texture regions of each
//   frame's noise-free render, on gray, DoP and AoP (the paper's 8-bit mappings, kept as floats;
//   AoP also as a circular quantity, see shi_tomasi.hpp), selected inside those regions and,
//   as the front end detects, on the whole frame and then counted inside them.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "lpvimo/sim/lidar_simulator.hpp"
#include "lpvimo/sim/polarization_camera.hpp"

namespace lpvimo {

class SceneStatistics {
 public:
  void add_scan(TimeNs t_ns, const Eigen::Vector3d& p_w, const LidarScanStats& s);
  void add_render(const PolarizationRender& r);

  /// Writes per-scan rows (t, position, λ_min, weakest direction, returns) as CSV.
  void write_lidar_csv(const std::string& path) const;
  /// A YAML block with the summaries (appended to scene_stats.yaml by the caller).
  std::string summary_yaml(double degenerate_threshold) const;

  std::size_t corners_gray = 0, corners_dop = 0, frames = 0;
  std::size_t corners_aop = 0;            ///< circular structure tensor (AoP has period π)
  std::size_t corners_aop_eq5_image = 0;  ///< plain Shi-Tomasi on the wrapped eq. 5 image
  /// Detected on the whole frame (quality relative to its strongest corner, as the front end
  /// detects) and counted in the low-texture regions; AoP circular.
  std::size_t frame_corners_gray = 0, frame_corners_dop = 0, frame_corners_aop = 0;
  double low_texture_pixel_share = 0.0;  ///< mean share of render pixels in low-texture regions

 private:
  struct ScanRow {
    TimeNs t_ns;
    Eigen::Vector3d p_w;
    double lambda;
    Eigen::Vector3d dir;
    int returns;
  };
  std::vector<ScanRow> scans_;
};

}  // namespace lpvimo
