// Shi-Tomasi corners of scalar images and of angle images (AoP), where the gradient of an angle
// is taken modulo its period so that the wrap line of a mapped image is not an edge.
#pragma once

#include <vector>

#include "lpvimo/core/image.hpp"

namespace lpvimo {

struct ShiTomasiOptions {
  int max_corners = 1000;
  double quality_level = 0.01;  ///< [] a corner's response ≥ quality_level × the image's strongest
  double min_distance_px = 5.0;
  int block_size = 3;  ///< [px] side of the window the structure tensor is summed over
};

struct PixelCorner {
  float x = 0.0F, y = 0.0F;  ///< [px] pixel centre of the corner
  float response = 0.0F;     ///< smaller eigenvalue of the structure tensor
};

/// Smaller eigenvalue of the structure tensor M = Σ_window ∇I ∇Iᵀ (3×3 Sobel gradient, window
/// block_size × block_size, reflected borders), per pixel. Both response functions throw
/// InputError for an empty or multi-channel image, a non-finite pixel or an even block_size.
ImageF shi_tomasi_response(const ImageF& image, int block_size);

/// The same for an angle image a (any unit) with period `period` (π for AoP in rad): the
/// structure tensor is that of the locally unwrapped angle. With φ = 2π a / period and
/// r = period / 2π, ∇(r cos φ)∇(r cos φ)ᵀ + ∇(r sin φ)∇(r sin φ)ᵀ = ∇a ∇aᵀ exactly, and both
/// images are continuous across the wrap, so M equals the tensor of a where a is smooth and has
/// no spurious edge where a jumps by one period.
ImageF shi_tomasi_response_circular(const ImageF& angle, double period, int block_size);

/// The selection of cv::goodFeaturesToTrack on a given response: local maxima (3×3) above
/// quality_level × the strongest response inside the mask, strongest first, at least
/// min_distance_px apart, at most max_corners, one-pixel border excluded. mask: same size, non-zero
/// = allowed; null = everywhere. Throws InputError for a mask of another size or options out of
/// range.
std::vector<PixelCorner> select_shi_tomasi_corners(const ImageF& response, const ImageU8* mask,
                                                   const ShiTomasiOptions& options);

}  // namespace lpvimo
