#include "lpvimo/sim/polarization_camera.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "lpvimo/core/error.hpp"
#include "lpvimo/sim/polarization_model.hpp"
#include "lpvimo/sim/surface_panel.hpp"

namespace lpvimo {

namespace {
constexpr double kSkyRadiance = 1.3;  // brighter than a white wall: the sky saturates a little
constexpr double kMaxRange = 300.0;

// A deterministic micro-normal tilt (rough surfaces): two value-noise fields tilt n about two
// tangent axes by up to `rough` rad; spatially coherent, so the AoP/DoP get a texture.
Eigen::Vector3d perturbed_normal(const Eigen::Vector3d& n, const Eigen::Vector3d& p, double rough,
                                 double scale) {
  if (rough <= 0) return n;
  const Eigen::Vector3d a =
      std::abs(n.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d t1 = n.cross(a).normalized(), t2 = n.cross(t1);
  const Eigen::Vector3d q = p / scale;
  const double u = 2 * value_noise(q + Eigen::Vector3d(3.7, 1.3, 9.1)) - 1;
  const double v = 2 * value_noise(q + Eigen::Vector3d(-5.1, 7.7, 2.3)) - 1;
  return (n + rough * (u * t1 + v * t2)).normalized();
}
}  // namespace

double PolarizationCameraConfig::fx() const {
  return 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0);
}

PolarizationCamera::PolarizationCamera(const PolarizationCameraConfig& c) : config_(c) {
  if (c.width <= 0 || c.height <= 0 || c.width % 2 || c.height % 2) {
    throw ConfigError("polarization camera: width and height must be positive and even");
  }
  if (c.rate_hz <= 0 || c.hfov_deg <= 0 || c.hfov_deg >= 170 || c.full_well_e <= 0) {
    throw ConfigError("polarization camera: rate_hz, hfov_deg, full_well_e out of range");
  }
  config_.sun_dir_w.normalize();
}

void PolarizationCamera::shade(const World& world, const Eigen::Vector3d& o,
                               const Eigen::Vector3d& d, const Eigen::Matrix3d& R_c_w, double t_s,
                               const Eigen::Vector3d& sun, double& s0, double& dop, double& aop,
                               bool& low_texture) {
  const Eigen::Vector3d v_c = R_c_w * d;  // ray direction in the camera frame
  RayHit hit;
  Stokes s;
  low_texture = false;
  if (!world.cast(o, d, kMaxRange, t_s, hit)) {
    // Sky: single Rayleigh scattering, DoP = 0.7·sin²γ/(1 + cos²γ), E ⟂ the scattering plane.
    const double cg = std::clamp(d.dot(sun), -1.0, 1.0);
    const double rho = 0.7 * (1 - cg * cg) / (1 + cg * cg);
    const Eigen::Vector3d e_w = d.cross(sun);
    const double ang = e_w.norm() > 1e-9 ? image_angle(R_c_w * e_w.normalized(), v_c) : 0.0;
    s = Stokes::from(kSkyRadiance, rho, ang);
  } else {
    const Material& m = world.materials[static_cast<std::size_t>(hit.material)];
    low_texture = m.low_texture;
    // The panel the hit lies on sets the normal and the index; micro-roughness tilts it further.
    const SurfacePanel panel = surface_panel(world, hit, t_s);
    const Eigen::Vector3d n =
        perturbed_normal(panel.normal_w, hit.point, m.normal_roughness, m.texture_scale_m);
    const Eigen::Vector3d to_cam = -d;
    const double cos_t = std::clamp(n.dot(to_cam), 1e-4, 1.0);
    const double theta = std::acos(cos_t);
    const double albedo = world.albedo_at(hit.material, hit.point);
    // Mostly diffuse sky light (a building overhead, overcast): little shading by orientation.
    const double irradiance = 0.8 + 0.2 * std::max(0.0, n.z());
    const double eta = panel.refractive_index;
    const double F = fresnel_reflectance(theta, eta);
    const double l_spec = m.specular * F * kSkyRadiance;
    const double l_diff = albedo * irradiance * (1 - m.specular * F);
    // Diffuse light is polarized in the plane of incidence (E ∥ projected normal), specular
    // light perpendicular to it (E ∥ n × v).
    const Eigen::Vector3d n_c = R_c_w * n;
    const double phi_d = image_angle(n_c, v_c);
    const Eigen::Vector3d perp = n_c.cross(v_c);
    const double phi_s =
        perp.norm() > 1e-9 ? image_angle(perp.normalized(), v_c) : phi_d + M_PI / 2;
    s = Stokes::from(l_diff, diffuse_dop(theta, eta), phi_d) +
        Stokes::from(l_spec, specular_dop(theta, eta), phi_s);
  }
  s0 = s.s0;
  dop = s.dop();
  aop = s.aop();
}

ImageU8 PolarizationCamera::capture(const World& world, const SE3& T_w_c, double t_s,
                                    std::mt19937_64& rng, PolarizationRender* render) const {
  const int W = config_.width / 2, H = config_.height / 2;
  const double f = config_.fx(), cx = 0.5 * config_.width - 0.5, cy = 0.5 * config_.height - 0.5;
  const Eigen::Matrix3d R_w_c = T_w_c.rotation(), R_c_w = R_w_c.transpose();
  const Eigen::Vector3d o = T_w_c.translation();
  PolarizationRender local;
  PolarizationRender& r = render ? *render : local;
  r.s0 = ImageF(W, H);
  r.dop = ImageF(W, H);
  r.aop = ImageF(W, H);
  r.low_texture = ImageU8(W, H);
  // With pixel_rays each polarizer pixel gets its own ray and the render holds the superpixel's
  // mean Stokes vector; otherwise one ray through the superpixel's centre serves all four.
  std::vector<Stokes> pixel_stokes;  // 4 per superpixel, row-major within it
  if (config_.pixel_rays) pixel_stokes.resize(static_cast<std::size_t>(W) * H * 4);
  // The ray through the mosaic point (x, y) [px].
  auto shade_at = [&](double x, double y, double& s0, double& dop, double& aop, bool& low) {
    const Eigen::Vector3d d_c((x - cx) / f, (y - cy) / f, 1.0);
    shade(world, o, (R_w_c * d_c).normalized(), R_c_w, t_s, config_.sun_dir_w, s0, dop, aop, low);
  };
  auto rows = [&](int y0, int y1) {
    for (int j = y0; j < y1; ++j) {
      for (int i = 0; i < W; ++i) {
        double s0, dop, aop;
        bool low;
        if (!config_.pixel_rays) {
          shade_at(2 * i + 0.5, 2 * j + 0.5, s0, dop, aop, low);
          r.s0.at(i, j) = static_cast<float>(s0 * config_.exposure);
          r.dop.at(i, j) = static_cast<float>(dop);
          r.aop.at(i, j) = static_cast<float>(aop);
          r.low_texture.at(i, j) = low ? 255 : 0;
          continue;
        }
        Stokes* px = pixel_stokes.data() + (static_cast<std::size_t>(j) * W + i) * 4;
        Stokes mean;
        bool low_all = true;
        for (int k = 0; k < 4; ++k) {
          shade_at(2 * i + k % 2, 2 * j + k / 2, s0, dop, aop, low);
          px[k] = Stokes::from(s0 * config_.exposure, dop, aop);
          mean = mean + px[k];
          low_all = low_all && low;
        }
        mean = {mean.s0 / 4, mean.s1 / 4, mean.s2 / 4};
        r.s0.at(i, j) = static_cast<float>(mean.s0);
        r.dop.at(i, j) = static_cast<float>(mean.dop());
        r.aop.at(i, j) = static_cast<float>(mean.aop());
        r.low_texture.at(i, j) = low_all ? 255 : 0;
      }
    }
  };
  std::thread worker(rows, 0, H / 2);
  rows(H / 2, H);
  worker.join();

  // Malus per polarizer pixel, then noise in electrons, quantization and saturation (serial:
  // the random stream is the same whatever the threading).
  const double e_per_dn = config_.full_well_e / 255.0;
  std::normal_distribution<double> gauss(0.0, 1.0);
  ImageU8 mosaic(config_.width, config_.height);
  std::array<double, 4> c2{}, s2{};  // cos 2θ, sin 2θ of each polarizer of the superpixel
  for (std::size_t k = 0; k < 4; ++k) {
    c2[k] = std::cos(2 * config_.pattern_deg[k] * M_PI / 180.0);
    s2[k] = std::sin(2 * config_.pattern_deg[k] * M_PI / 180.0);
  }
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      // One Stokes vector per pixel (pixel_rays) or the superpixel's for all four.
      std::array<Stokes, 4> shared{};
      const Stokes* px = shared.data();
      if (config_.pixel_rays) {
        px = pixel_stokes.data() + (static_cast<std::size_t>(j) * W + i) * 4;
      } else {
        shared.fill(Stokes::from(r.s0.at(i, j), r.dop.at(i, j), r.aop.at(i, j)));
      }
      for (int k = 0; k < 4; ++k) {
        const Stokes& s = px[k];
        const int x = 2 * i + k % 2, y = 2 * j + k / 2;
        // Malus: I = ½·(S0 + S1·cos2θ + S2·sin2θ)  (polarizer_intensity(), unrolled).
        double dn = 0.5 * (s.s0 + s.s1 * c2[static_cast<std::size_t>(k)] +
                           s.s2 * s2[static_cast<std::size_t>(k)]);
        if (config_.noise) {
          const double e = std::max(0.0, dn * e_per_dn);
          dn = (e + std::sqrt(e + config_.read_noise_e * config_.read_noise_e) * gauss(rng)) /
               e_per_dn;
        }
        mosaic.at(x, y) = static_cast<std::uint8_t>(std::clamp(std::lround(dn), 0L, 255L));
      }
    }
  }
  return mosaic;
}

}  // namespace lpvimo
