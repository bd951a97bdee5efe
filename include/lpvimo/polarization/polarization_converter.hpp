// Raw polarization mosaic → gray, DoP, AoP and "polarized RGB" (paper §III-B, eq. 1-5).
//
// Each 2×2 superpixel (I0, I45, I90, I135) gives one output pixel (half resolution):
//   S0 = (I0 + I45 + I90 + I135)/2,  S1 = I0 − I90,  S2 = I45 − I135
//   gray = clip(S0)                                   (eq. 1, 255 = full scale)
//   d    = min(1, sqrt(S1² + S2²)/S0)                 (eq. 2)   g_d = 255·(2d − d²)   (eq. 3)
//   θ    = ½·atan2(S2, S1) ∈ (−π/2, π/2]              (eq. 4)   g_θ = (θ + π/2)·255/π (eq. 5)
// 8-bit outputs are rounded half up. Dark (S0 < dark_s0, and always S0 = 0: all four samples 0)
// and saturated (a sample ≥ saturation_level) superpixels get d = 0 and θ = 0 (g_d = 0,
// g_θ = 128) and are counted.
#pragma once

#include <cstdint>

#include "lpvimo/core/image.hpp"
#include "lpvimo/polarization/polarization_config.hpp"

namespace lpvimo {

/// The four 8-bit outputs, each (raw width/2) × (raw height/2).
struct PolarizedImages {
  ImageU8 gray;  ///< eq. 1
  ImageU8 dop;   ///< eq. 2 mapped by eq. 3
  ImageU8 aop;   ///< eq. 4 mapped by eq. 5 (circular: 0 and 255 are both θ = ∓π/2)
  ImageU8 rgb;   ///< 3 channels in R, G, B order = (dop, gray, aop)
};

/// Per-superpixel state stored in StokesImages::flags.
enum SuperpixelFlag : std::uint8_t {
  kSuperpixelValid = 0,
  kSuperpixelDark = 1,
  kSuperpixelSaturated = 2
};

/// Float planes, each (raw width/2) × (raw height/2), normalised units (see PolarizationConfig).
struct StokesImages {
  ImageF s0;       ///< total intensity, [0, 2]
  ImageF s1;       ///< I0 − I90, [−1, 1]
  ImageF s2;       ///< I45 − I135, [−1, 1]
  ImageF dop;      ///< degree of polarization, [0, 1] (0 where flagged)
  ImageF aop_rad;  ///< angle of polarization θ, (−π/2, π/2] (0 where flagged)
  ImageU8 flags;   ///< SuperpixelFlag per output pixel
};

/// Counts of one conversion (nothing is dropped silently).
struct PolarizationStats {
  long superpixels = 0;  ///< output pixels
  long dark = 0;         ///< S0 < dark_s0 or S0 = 0
  long saturated = 0;    ///< some raw sample ≥ saturation_level (takes precedence over dark)
};

/// 8-bit mosaic → four 8-bit images. One pass, SSE2 on x86-64. `out` is reused when sized right.
/// Throws InputError for an empty image, odd width/height or more than one channel.
PolarizationStats convert_mosaic(const ImageU8& raw, const PolarizationConfig& cfg,
                                 PolarizedImages& out);
/// 16-bit container mosaic (scaled per PolarizationConfig) → four 8-bit images (scalar path).
PolarizationStats convert_mosaic(const ImageU16& raw, const PolarizationConfig& cfg,
                                 PolarizedImages& out);

/// 8-bit mosaic → float Stokes / DoP / AoP planes (exact sqrt and atan2).
PolarizationStats compute_stokes(const ImageU8& raw, const PolarizationConfig& cfg,
                                 StokesImages& out);
/// 16-bit container mosaic → float planes.
PolarizationStats compute_stokes(const ImageU16& raw, const PolarizationConfig& cfg,
                                 StokesImages& out);

/// Eq. 3: DoP d ∈ [0, 1] (clamped) → 8-bit, rounded half up.
std::uint8_t dop_to_u8(double dop);
/// Inverse of eq. 3: 8-bit → d = 1 − sqrt(1 − g/255).
double u8_to_dop(std::uint8_t g);
/// Eq. 5: θ ∈ [−π/2, π/2] (clamped) → 8-bit, rounded half up.
std::uint8_t aop_to_u8(double aop_rad);
/// Inverse of eq. 5: 8-bit → θ = g·π/255 − π/2.
double u8_to_aop(std::uint8_t g);

}  // namespace lpvimo
