// The 2×2 polarizer layout of a division-of-focal-plane polarization sensor.
#pragma once

#include <array>
#include <string>

namespace lpvimo {

/// Polarizer angles (degrees) over the top-left 2×2 superpixel, row-major:
/// angles_deg = {top-left, top-right, bottom-left, bottom-right}. Each angle is measured in the
/// image's pixel axes from x (right) towards y (down). Default: Sony IMX250MZR [[90,45],[135,0]].
struct MosaicPattern {
  std::array<int, 4> angles_deg{90, 45, 135, 0};

  /// Throws ConfigError unless the four angles are a permutation of {0, 45, 90, 135}.
  void validate() const;
  /// Row-major index (0..3) within the superpixel of the pixel behind the `angle_deg` polarizer.
  int position_of(int angle_deg) const;
  /// Parses "90,45,135,0" (row-major angles); throws ConfigError naming the text when malformed.
  static MosaicPattern parse(const std::string& text);
  /// "90,45,135,0".
  std::string to_string() const;
};

}  // namespace lpvimo
