// PNG plots of an evaluation: top view of the reference and the estimates (equal axis scales)
// and the APE per axis and in 3-D against time. Drawn with OpenCV (no display needed).
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "lpvimo/eval/pose_trajectory.hpp"

namespace lpvimo {

/// Plane of the top view; kAuto takes the two axes along which the reference extends most
/// (x–z for KITTI's camera frame, x–y for a z-up world).
enum class PlotPlane { kAuto, kXY, kXZ, kYZ };

/// "auto", "xy", "xz", "yz" → plane; ConfigError otherwise.
PlotPlane parse_plot_plane(std::string_view name);

/// Image size of a plot [px].
struct PlotSize {
  int width_px = 1200;
  int height_px = 900;
};

/// Top view of `ref` and the (aligned) `estimates`, each labelled with its `name` in the legend.
/// InputError when the PNG cannot be written.
void write_top_view_png(const std::string& png_path, const PoseTrajectory& ref,
                        const std::vector<PoseTrajectory>& estimates,
                        PlotPlane plane = PlotPlane::kAuto, const std::string& title = "",
                        const PlotSize& size = {});

/// One estimate's APE translation error over time, for write_ape_png.
struct ApeCurve {
  std::string name;                          ///< legend label
  std::vector<double> time;                  ///< abscissa (seconds from start, or frame index)
  std::vector<Eigen::Vector3d> error_xyz_m;  ///< p_est − p_ref [m]
};

/// Four stacked panels: x, y, z error and 3-D error ‖p_est − p_ref‖ [m] against `time_label`.
void write_ape_png(const std::string& png_path, const std::vector<ApeCurve>& curves,
                   const std::string& time_label, const std::string& title = "",
                   const PlotSize& size = {});

}  // namespace lpvimo
