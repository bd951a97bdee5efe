// Polarization of light leaving a dielectric surface (Fresnel) and of a linear polarizer (Malus).
// Formulas and their sources are written out in docs/scenes.md §"Polarization rendering".
#pragma once

#include <Eigen/Core>

namespace lpvimo {

/// Linear Stokes vector (S0, S1, S2) of partially linearly polarized light.
struct Stokes {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  /// Degree of linear polarization sqrt(S1² + S2²)/S0 (0 for S0 = 0).
  double dop() const;
  /// Angle of polarization ½·atan2(S2, S1) ∈ (−π/2, π/2] [rad].
  double aop() const;
  /// Light of intensity s0, degree dop and angle aop_rad.
  static Stokes from(double s0, double dop, double aop_rad);
  Stokes operator+(const Stokes& o) const { return {s0 + o.s0, s1 + o.s1, s2 + o.s2}; }
};

/// Diffuse (light refracted out of the surface after subsurface scattering) DoP at emission
/// angle θ (between normal and view direction) and refractive index n [Atkinson & Hancock 2006]:
///   ρ_d = (n − 1/n)² sin²θ / (2 + 2n² − (n + 1/n)² sin²θ + 4 cosθ √(n² − sin²θ)).
double diffuse_dop(double theta_rad, double n);

/// Specular (reflected) DoP at incidence angle θ:
///   ρ_s = 2 sin²θ cosθ √(n² − sin²θ) / (n² − sin²θ − n² sin²θ + 2 sin⁴θ)   (1 at Brewster).
double specular_dop(double theta_rad, double n);

/// Unpolarized Fresnel reflectance (R_s + R_p)/2 at incidence angle θ, index n.
double fresnel_reflectance(double theta_rad, double n);

/// Malus's law through a linear polarizer at angle θ: I = ½·S0·(1 + DoP·cos(2(θ − AoP)))
/// = ½·(S0 + S1·cos2θ + S2·sin2θ).
double polarizer_intensity(const Stokes& s, double polarizer_rad);

/// The Stokes vector recovered from four polarizer intensities at 0°, 45°, 90°, 135°
/// (docs/conventions.md): S0 = (I0 + I45 + I90 + I135)/2, S1 = I0 − I90, S2 = I45 − I135.
Stokes stokes_from_intensities(double i0, double i45, double i90, double i135);

/// Angle in the image (x right, y down, from x towards y) of the E-field direction e given in
/// the camera frame, for light travelling along the unit ray v (e is first made ⟂ v) [rad].
double image_angle(const Eigen::Vector3d& e_c, const Eigen::Vector3d& v_c);

}  // namespace lpvimo
