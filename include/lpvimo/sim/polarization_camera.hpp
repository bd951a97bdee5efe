// Simulated Sony IMX250MZR-class polarization camera: a pinhole camera whose 2×2 superpixels
// carry polarizers at the configured angles. Each superpixel's ray (or, with pixel_rays, each
// pixel's) is cast into the world; the surface's albedo, normal, view direction and material
// give the Stokes vector (diffuse and specular Fresnel models, polarization_model.hpp); each
// polarizer pixel obeys Malus's law; then shot noise, read noise, 8-bit quantization and
// saturation.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>

#include "lpvimo/core/image.hpp"
#include "lpvimo/core/se3.hpp"
#include "lpvimo/sim/world.hpp"

namespace lpvimo {

struct PolarizationCameraConfig {
  int width = 612, height = 512;  ///< mosaic size [px] (even)
  double hfov_deg = 70.0;         ///< horizontal field of view [deg] (sets fx = fy)
  double rate_hz = 10.0;          ///< frame rate [Hz]
  std::array<double, 4> pattern_deg{90, 45, 135, 0};  ///< row-major top-left superpixel
  double exposure = 450.0;       ///< S0 [DN] per unit radiance (a pixel gets ≈ S0/2)
  double full_well_e = 10500.0;  ///< electrons at 255 DN
  double read_noise_e = 2.5;     ///< read noise std [e⁻]
  bool noise = true;             ///< shot + read noise (off: ideal quantized intensities)
  /// One ray per polarizer pixel, through its own centre (each pixel sees its own point of the
  /// scene, as on the real sensor), instead of one per superpixel through the superpixel centre.
  bool pixel_rays = false;
  Eigen::Vector3d sun_dir_w{0.3, -0.5, 0.81};  ///< towards the sun (sky polarization) (normalized)
  double fx() const;                           ///< focal length [px]
};

/// The noise-free render behind one frame, at superpixel resolution (width/2 × height/2).
struct PolarizationRender {
  ImageF s0;            ///< total radiance (S0) [DN]
  ImageF dop;           ///< degree of linear polarization (0..1)
  ImageF aop;           ///< angle of polarization in image axes (−π/2, π/2] [rad]
  ImageU8 low_texture;  ///< 255 where the ray hit a low-texture material
};

class PolarizationCamera {
 public:
  explicit PolarizationCamera(const PolarizationCameraConfig& config);

  /// Renders the view of camera pose T_w_c (optical frame: x right, y down, z forward) at
  /// scene time t_s. `render` (optional) receives the noise-free Stokes maps. The mosaic is
  /// 1-channel 8-bit, width × height. Uses two threads for the ray casting.
  ImageU8 capture(const World& world, const SE3& T_w_c, double t_s, std::mt19937_64& rng,
                  PolarizationRender* render = nullptr) const;

  /// The Stokes vector of the light reaching the camera along unit ray dir_w from origin_w.
  static void shade(const World& world, const Eigen::Vector3d& origin_w,
                    const Eigen::Vector3d& dir_w, const Eigen::Matrix3d& R_c_w, double t_s,
                    const Eigen::Vector3d& sun_w, double& s0, double& dop, double& aop,
                    bool& low_texture);

  const PolarizationCameraConfig& config() const { return config_; }

 private:
  PolarizationCameraConfig config_;
};

}  // namespace lpvimo
