// PNG read/write for lpvimo's Image type (OpenCV stays inside the .cpp).
#pragma once

#include <string>

#include "lpvimo/core/image.hpp"

namespace lpvimo {

/// Writes a 1-channel (gray) or 3-channel (RGB order) 8-bit image as PNG; InputError on failure.
void write_png(const std::string& path, const ImageU8& image);

/// Reads a PNG as stored: 1 channel for gray, 3 channels in RGB order for colour (alpha dropped).
ImageU8 read_png(const std::string& path);

}  // namespace lpvimo
