// Test helper: renders raw mosaics of a scene with known polarization by Malus's law.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>

#include "lpvimo/core/image.hpp"
#include "lpvimo/polarization/mosaic_pattern.hpp"

namespace lpvimo::test {

/// Linear polarization state of the light reaching one superpixel.
struct LightState {
  double s0 = 0.0;       ///< total intensity, normalised (a full-scale pixel = 1, so ≤ 2)
  double dop = 0.0;      ///< degree of linear polarization [0, 1]
  double aop_rad = 0.0;  ///< angle of polarization θ, pixel axes (x right, y down)
};

/// Malus's law behind a linear polarizer at angle α: I(α) = S0/2·(1 + d·cos(2(θ − α))).
inline double malus_intensity(const LightState& l, double alpha_rad) {
  return 0.5 * l.s0 * (1.0 + l.dop * std::cos(2.0 * (l.aop_rad - alpha_rad)));
}

/// A (2w)×(2h) mosaic whose superpixel (x, y) sees `scene(x, y)`; samples scaled to `max_raw`
/// (rounded, clipped) plus the deterministic extra `noise(x_raw, y_raw)` in raw counts.
template <typename T>
Image<T> render_mosaic(int w, int h, const MosaicPattern& pattern, int max_raw,
                       const std::function<LightState(int, int)>& scene,
                       const std::function<double(int, int)>& noise = nullptr) {
  Image<T> raw(2 * w, 2 * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const LightState l = scene(x, y);
      for (int k = 0; k < 4; ++k) {
        const int xr = 2 * x + k % 2, yr = 2 * y + k / 2;
        double v = malus_intensity(l, pattern.angles_deg[k] * M_PI / 180.0) * max_raw;
        if (noise) v += noise(xr, yr);
        raw.at(xr, yr) = static_cast<T>(std::clamp(std::round(v), 0.0, double(max_raw)));
      }
    }
  }
  return raw;
}

}  // namespace lpvimo::test
