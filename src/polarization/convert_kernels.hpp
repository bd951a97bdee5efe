// Internal: per-row kernels of the mosaic conversion (scalar reference and SSE2).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "lpvimo/polarization/polarization_converter.hpp"

namespace lpvimo::polarization_detail {

/// Everything a row kernel needs, precomputed once per frame.
struct KernelParams {
  std::array<int, 4> pos{};  ///< row-major superpixel position of the 0°, 45°, 90°, 135° pixel
  float dark_s0_u8 = 0.f;    ///< S0 threshold in 8-bit units (255 = full scale)
  int dark_sum_u8 = 1;       ///< 8-bit input: sum of the four samples below this (≥ 1) → dark
  int sat_raw = 0;           ///< a raw sample ≥ this → saturated
  float to_u8 = 1.f;         ///< raw sample → 8-bit units (1 for 8-bit input)
};

/// Destination pointers of one output row.
struct RowOut {
  std::uint8_t* gray;
  std::uint8_t* dop;
  std::uint8_t* aop;
  std::uint8_t* rgb;
};

constexpr float kPi = 3.14159265358979323846f;
/// Eq. 5 in terms of φ = 2θ = atan2(S2, S1): g = (φ/2 + π/2)·255/π = φ·255/(2π) + 127.5.
constexpr float kAopScale = 255.f / (2.f * kPi);
/// Guards S0 in the DoP quotient (8-bit units); a dark superpixel never reaches it by default.
constexpr float kMinS0 = 1e-3f;

/// Dark: S0 < dark_s0 (any units), and always where S0 = 0 (all four samples 0: d = 0/0 and θ
/// = atan2(0, 0) carry nothing), so that dark_s0 = 0 flags exactly the all-black superpixels.
/// For dark_s0 > 0 the second condition is implied (S0 ≥ 0): the flags do not change there.
inline bool is_dark(float s0, float dark_s0) { return s0 < dark_s0 || s0 <= 0.f; }

/// 8-bit input: S1, S2 ∈ [−255, 255]; aop_table()[(S1 + 255)·kAopTableStride + (S2 + 255)] is
/// g_θ (eq. 4-5, computed once in double precision, rounded half up).
constexpr int kAopTableStride = 512;
/// The 511 × 512 table (built on first use, thread-safe, 256 KiB).
const std::uint8_t* aop_table();

/// One superpixel in 8-bit units (i0..i135 scaled so that 255 = full scale). The reference
/// the SIMD kernel must agree with; also used for tails and 16-bit input.
inline void superpixel_to_u8(float i0, float i45, float i90, float i135, bool saturated,
                             const KernelParams& p, std::uint8_t& gray, std::uint8_t& dop,
                             std::uint8_t& aop, PolarizationStats& stats) {
  const float s0 = 0.5f * (i0 + i45 + i90 + i135);
  const float s1 = i0 - i90;
  const float s2 = i45 - i135;
  gray = static_cast<std::uint8_t>(std::fmin(255.f, s0 + 0.5f));
  const bool dark = !saturated && is_dark(s0, p.dark_s0_u8);
  if (saturated || dark) {
    stats.saturated += saturated;
    stats.dark += dark;
    dop = 0;
    aop = 128;
    return;
  }
  const float d = std::fmin(1.f, std::sqrt(s1 * s1 + s2 * s2) / std::fmax(s0, kMinS0));
  dop = static_cast<std::uint8_t>(255.f * d * (2.f - d) + 0.5f);
  aop = static_cast<std::uint8_t>(std::fmin(255.f, std::atan2(s2, s1) * kAopScale + 128.f));
}

/// Scalar 8-bit row: superpixels [x_begin, x_end) of the raw row pair (r0, r1).
void convert_row_u8_scalar(const std::uint8_t* r0, const std::uint8_t* r1, int x_begin, int x_end,
                           const KernelParams& p, const RowOut& out, PolarizationStats& stats);

/// SSE2 8-bit row: converts the first multiple of 16 superpixels of [0, width_sp) and returns
/// how many it did (0 where SSE2 is unavailable). The rest goes to the scalar kernel.
int convert_row_u8_simd(const std::uint8_t* r0, const std::uint8_t* r1, int width_sp,
                        const KernelParams& p, const RowOut& out, PolarizationStats& stats);

}  // namespace lpvimo::polarization_detail
