// Settings of the mosaic → gray / DoP / AoP conversion.
#pragma once

#include "lpvimo/polarization/mosaic_pattern.hpp"

namespace lpvimo {

class ConfigReader;

/// Raw sample scaling and the thresholds that mark unusable superpixels.
///
/// Raw samples are normalised to [0, 1] (1 = full scale): 8-bit input v → v/255; 16-bit input
/// with `bit_depth` significant bits → (msb_aligned ? v >> (16 − bit_depth) : v) / (2^bit_depth −
/// 1). The Stokes values use that unit: S0 ∈ [0, 2], S1, S2 ∈ [−1, 1].
struct PolarizationConfig {
  MosaicPattern pattern;         ///< polarizer layout (key `pattern`, "90,45,135,0")
  int bit_depth = 8;             ///< significant bits of 16-bit input: 8..16 (8-bit input: unused)
  bool msb_aligned = false;      ///< 16-bit input: significant bits are the top ones (Mono12 ≪ 4)
  double dark_s0 = 4.0 / 255.0;  ///< S0 below this (normalised), or S0 = 0 → "dark": DoP 0, AoP 0
  double saturation_level = 1.0;  ///< a raw sample ≥ this (normalised) → "saturated": DoP 0, AoP 0

  /// Throws ConfigError when a value is out of range.
  void validate() const;
  /// Keys: pattern, bit_depth, msb_aligned, dark_s0, saturation_level (all optional).
  static PolarizationConfig load(const ConfigReader& reader);
};

}  // namespace lpvimo
