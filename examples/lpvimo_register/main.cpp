// lpvimo_register SOURCE TARGET [--init x y z roll pitch yaw]
// Aligns two point clouds (PCD or PLY) with lpvimo's LiDAR front end and prints the transform
// T_target_source (four lines of four numbers), the fitness (RMS point-to-plane residual of the
// inliers, metres) and the degeneracy. The guess: metres and radians, R =
// Rz(yaw)·Ry(pitch)·Rx(roll).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/lidar/cloud_alignment.hpp"
#include "lpvimo/lidar/cloud_io.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Align SOURCE to TARGET (PCD or PLY); prints T_target_source"};
  app.option_defaults()->always_capture_default();  // --help shows each default
  std::string source_path, target_path;
  std::vector<double> init{0, 0, 0, 0, 0, 0};
  int num_rings = 32;
  double min_elevation_deg = -30.67, max_elevation_deg = 10.67;
  app.add_option("SOURCE", source_path, "cloud to move")->required();
  app.add_option("TARGET", target_path, "reference cloud")->required();
  app.add_option("--init", init, "guess: x y z [m] roll pitch yaw [rad]")->expected(6);
  app.add_option("--rings", num_rings, "beams when the clouds have no ring field (HDL-32E: 32)");
  app.add_option("--min-elevation-deg", min_elevation_deg, "elevation of the lowest beam");
  app.add_option("--max-elevation-deg", max_elevation_deg, "elevation of the highest beam");
  CLI11_PARSE(app, argc, argv);
  try {
    lpvimo::CloudAlignmentConfig config = lpvimo::pairwise_alignment_defaults();
    config.preprocess.num_rings = num_rings;
    config.preprocess.min_elevation_deg = min_elevation_deg;
    config.preprocess.max_elevation_deg = max_elevation_deg;
    config.preprocess.validate();
    const lpvimo::AlignmentTarget target(lpvimo::load_point_cloud(target_path), config);
    lpvimo::ScanHealth health;
    const lpvimo::ScanFeatures source =
        lpvimo::prepare_alignment_source(lpvimo::load_point_cloud(source_path), config, &health);
    for (const std::string& w : health.warnings) std::cerr << "source: " << w << "\n";
    for (const std::string& w : target.health().warnings) std::cerr << "target: " << w << "\n";
    std::cerr << "source: " << health.kept_points << " of " << health.input_points
              << " points kept (" << health.dropped_origin << " at the origin, "
              << health.dropped_nonfinite << " non-finite, " << health.dropped_range
              << " out of range, " << health.dropped_bad_ring << " outside the beams)\n";
    for (const double v : init) {
      if (!std::isfinite(v)) throw lpvimo::InputError("--init: every value must be finite");
    }
    const lpvimo::SE3 guess(lpvimo::rotation_from_rpy(init[3], init[4], init[5]),
                            Eigen::Vector3d(init[0], init[1], init[2]));
    const lpvimo::RegistrationResult r = lpvimo::align_clouds(source, target, guess, config);
    if (!r.ok()) {
      std::cerr << "lpvimo_register: registration failed: " << lpvimo::to_string(r.status) << ": "
                << r.message << "\n";
      return 2;
    }
    const Eigen::Matrix4d T = r.T_m_l.matrix();
    for (int i = 0; i < 4; ++i) {
      std::printf("%.9f %.9f %.9f %.9f\n", T(i, 0), T(i, 1), T(i, 2), T(i, 3));
    }
    std::printf("fitness_rms_m %.6f\n", r.fitness_rms_m);
    std::printf("degenerate_directions %d\n", r.degeneracy.num_degenerate);
    std::printf("normalized_eigenvalues");
    for (int i = 0; i < 6; ++i) std::printf(" %.5f", r.degeneracy.normalized_eigenvalues[i]);
    std::printf("\ncorrespondences %zu planes %zu edges, %zu inliers, %d iterations%s\n",
                r.plane_correspondences, r.edge_correspondences, r.inliers, r.iterations,
                r.converged ? "" : " (not converged)");
    return 0;
  } catch (const std::exception& e) {  // lpvimo::Error, and std::filesystem errors etc.
    std::cerr << "lpvimo_register: " << e.what() << "\n";
    return 1;
  }
}
