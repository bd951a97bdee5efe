#include "lpvimo/vision/pinhole_radtan_camera.hpp"

#include <Eigen/LU>
#include <array>
#include <string>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "lpvimo/io/dataset_calib.hpp"
#include "positive_on_unit_interval.hpp"

namespace lpvimo {
namespace {

/// Whether distort() has no fold on the segment from the optical axis to xy: det J(t·xy) > 0 for
/// all t ∈ [0, 1], J = ∂x_d/∂x. Only such a point is a physical preimage: the map is the identity
/// at the axis (J(0) = I) and stays orientation-preserving out to xy. A root of distort() = x_d
/// past a fold is a ray that the polynomial bends back onto the pixel: mirrored through the axis
/// (radial factor < 0) or on a far branch where the distorted radius rises again (k2 > 0).
///
/// Along the ray x(t) = t·x, with u = |x|², s = t²:
///   J(t) = R·I + m·x·xᵀ + t·L,   R = 1 + a1·s + a2·s²  (a1 = k1·u, a2 = k2·u²),
///   m = 2s·(k1 + 2k2·u·s),   L = [2p1y + 6p2x, 2p1x + 2p2y; 2p1x + 2p2y, 6p1y + 2p2x]
/// (distort()'s Jacobian; the tangential part is linear in x, hence t·L). For 2×2 matrices
/// det(R·I + A) = R² + R·tr A + det A. Here tr A = m·u + t·ℓ (ℓ = tr L) and, x·xᵀ having rank 1,
/// det A = t·m·tr(adj(x·xᵀ)·L) + t²·det L = t·m·q + t²·det L, q = x⊥ᵀ·L·x⊥, x⊥ = (−y, x). With
/// R + m·u = 1 + 3a1·s + 5a2·s² = ρ', the radial derivative d(r·radial)/dr:
///   det J(t) = R·ρ' + t·(R·ℓ + m·q) + t²·det L
///            = 1 + ℓ·t + (4a1 + det L)·t² + (a1·ℓ + 2k1·q)·t³ + (6a2 + 3a1²)·t⁴
///              + (a2·ℓ + 4k2·u·q)·t⁵ + 8a1·a2·t⁶ + 5a2²·t⁸.
/// Without tangential terms det J = R·ρ': positive up to the first zero of
/// ρ' = 1 + 3k1·r² + 5k2·r⁴ (the radial fold; R = ρ/r is the mean of ρ' over [0, r], so it is
/// positive there too); a test of R, ρ' or det J at the root alone would pass a far-branch root
/// where ρ' has turned positive again.
bool fold_free_ray(const PinholeRadtanCamera& c, const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  const double u = x * x + y * y;
  const double a1 = c.k1 * u, a2 = c.k2 * u * u;
  const double l11 = 2.0 * c.p1 * y + 6.0 * c.p2 * x, l22 = 6.0 * c.p1 * y + 2.0 * c.p2 * x;
  const double l12 = 2.0 * c.p1 * x + 2.0 * c.p2 * y;
  const double trace = l11 + l22, det_l = l11 * l22 - l12 * l12;
  const double q = l11 * y * y - 2.0 * l12 * x * y + l22 * x * x;
  const std::array<double, 9> det_j{1.0,
                                    trace,
                                    4.0 * a1 + det_l,
                                    a1 * trace + 2.0 * c.k1 * q,
                                    6.0 * a2 + 3.0 * a1 * a1,
                                    a2 * trace + 4.0 * c.k2 * u * q,
                                    8.0 * a1 * a2,
                                    0.0,
                                    5.0 * a2 * a2};
  return vision_detail::positive_on_unit_interval(det_j);
}

}  // namespace

Eigen::Vector2d PinholeRadtanCamera::distort(const Eigen::Vector2d& xy,
                                             Eigen::Matrix2d* d_xd_d_xy) const {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
  const Eigen::Vector2d xd(x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
                           y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y);
  if (d_xd_d_xy) {
    // d(radial)/dx = 2x·(k1 + 2·k2·r²), likewise for y.
    const double dr = 2.0 * (k1 + 2.0 * k2 * r2);
    const double cross = x * y * dr + 2.0 * p1 * x + 2.0 * p2 * y;
    (*d_xd_d_xy) << radial + x * x * dr + 2.0 * p1 * y + 6.0 * p2 * x, cross,  //
        cross, radial + y * y * dr + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return xd;
}

Eigen::Vector2d PinholeRadtanCamera::project_normalized(const Eigen::Vector2d& xy) const {
  const Eigen::Vector2d xd = distort(xy);
  return {fx * xd.x() + cx, fy * xd.y() + cy};
}

Eigen::Vector2d PinholeRadtanCamera::project(const Eigen::Vector3d& p_c) const {
  return project_normalized(p_c.head<2>() / p_c.z());
}

bool PinholeRadtanCamera::undistort(const Eigen::Vector2d& uv_px, Eigen::Vector2d& xy) const {
  const Eigen::Vector2d xd((uv_px.x() - cx) / fx, (uv_px.y() - cy) / fy);
  xy = xd;
  bool converged = false;
  for (int it = 0; it < 20 && !converged; ++it) {
    Eigen::Matrix2d J;
    const Eigen::Vector2d r = distort(xy, &J) - xd;
    const Eigen::Vector2d step = J.lu().solve(r);
    xy -= step;
    if (!xy.allFinite()) return false;
    converged = step.squaredNorm() < 1e-20;
  }
  if (!converged && !((distort(xy) - xd).norm() < 1e-10)) return false;
  // A root is not yet the pixel's ray: past the distortion's fold (barrel k1 < 0 bends the
  // distorted radius back, and a pixel beyond its maximum has no physical preimage) the
  // iteration converges as readily to a mirrored or far-branch root that reprojects exactly.
  return fold_free_ray(*this, xy);
}

PinholeRadtanCamera PinholeRadtanCamera::ideal(int width, int height, double f_px) {
  PinholeRadtanCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = f_px;
  c.cx = 0.5 * width;
  c.cy = 0.5 * height;
  return c;
}

void PinholeRadtanCamera::validate() const {
  if (width <= 0 || height <= 0) {
    throw ConfigError("camera resolution " + std::to_string(width) + "x" + std::to_string(height) +
                      " must be positive");
  }
  if (!(fx > 0.0 && fy > 0.0)) throw ConfigError("camera focal lengths must be positive");
}

PinholeRadtanCamera PinholeRadtanCamera::load(const ConfigReader& reader) {
  std::string model;
  if (reader.has("camera_model")) {
    reader.get("camera_model", model);
    if (model != "pinhole") {
      throw ConfigError(reader.where("camera_model") + " must be 'pinhole', got '" + model + "'");
    }
  }
  if (reader.has("distortion_model")) {
    reader.get("distortion_model", model);
    if (model != "radial-tangential" && model != "radtan" && model != "plumb_bob") {
      throw ConfigError(reader.where("distortion_model") + " must be 'radial-tangential', got '" +
                        model + "'");
    }
  }
  auto numbers = [&](const char* key, std::size_t n) {
    std::vector<double> v;
    reader.require(key, v);
    if (v.size() != n) {
      throw ConfigError(reader.where(key) + " must have " + std::to_string(n) + " numbers");
    }
    return v;
  };
  PinholeRadtanCamera cam;
  const auto res = numbers("resolution", 2);
  const auto k = numbers("intrinsics", 4);
  cam.width = static_cast<int>(res[0]);
  cam.height = static_cast<int>(res[1]);
  cam.fx = k[0];
  cam.fy = k[1];
  cam.cx = k[2];
  cam.cy = k[3];
  if (reader.has("distortion_coefficients")) {
    const auto d = numbers("distortion_coefficients", 4);
    cam.k1 = d[0];
    cam.k2 = d[1];
    cam.p1 = d[2];
    cam.p2 = d[3];
  }
  try {
    cam.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(reader.where("intrinsics") + ": " + e.what());
  }
  return cam;
}

PinholeRadtanCamera PinholeRadtanCamera::of_front_end_images(const CameraCalib& calib) {
  PinholeRadtanCamera cam;
  const double scale = calib.polarization_mosaic ? 0.5 : 1.0;
  cam.width = calib.polarization_mosaic ? calib.width / 2 : calib.width;
  cam.height = calib.polarization_mosaic ? calib.height / 2 : calib.height;
  cam.fx = calib.intrinsics[0] * scale;
  cam.fy = calib.intrinsics[1] * scale;
  cam.cx = (calib.intrinsics[2] + 0.5) * scale - 0.5;
  cam.cy = (calib.intrinsics[3] + 0.5) * scale - 0.5;
  if (calib.distortion_model != "none") {
    if (calib.distortion.size() != 4) {
      throw ConfigError("camera calibration: distortion model '" + calib.distortion_model +
                        "' needs 4 coefficients (k1 k2 p1 p2), got " +
                        std::to_string(calib.distortion.size()));
    }
    cam.k1 = calib.distortion[0];
    cam.k2 = calib.distortion[1];
    cam.p1 = calib.distortion[2];
    cam.p2 = calib.distortion[3];
  }
  cam.validate();
  return cam;
}

}  // namespace lpvimo
