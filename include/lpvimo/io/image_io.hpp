// PNG read/write for lpvimo's Image type (OpenCV stays inside the .cpp).
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "lpvimo/core/image.hpp"

namespace lpvimo {

/// Writes a 1-channel (gray) or 3-channel (RGB order) 8-bit image as PNG; InputError on failure.
void write_png(const std::string& path, const ImageU8& image);

/// Reads a PNG as stored: 1 channel for gray, 3 channels in RGB order for colour (alpha dropped).
/// A file whose header states more than kMaxPngPixels is refused before decoding.
ImageU8 read_png(const std::string& path);

/// 2²⁶ pixels (e.g. 8192×8192): far above any camera's frame, far below what a 1 MB PNG can
/// claim (32767×32767 decoded to 1 GB).
constexpr long long kMaxPngPixels = 1LL << 26;

/// Width and height from a PNG's header (its IHDR chunk), without decoding; nullopt for a file
/// that does not start like a PNG.
std::optional<std::pair<int, int>> png_size(const std::string& path);

/// Throws InputError naming `path` when png_size states more than `max_pixels`.
void refuse_oversized_png(const std::string& path, long long max_pixels = kMaxPngPixels);

}  // namespace lpvimo
