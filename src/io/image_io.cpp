#include "lpvimo/io/image_io.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

void write_png(const std::string& path, const ImageU8& image) {
  if (image.channels != 1 && image.channels != 3) {
    throw InputError(path + ": only 1- or 3-channel images can be written");
  }
  cv::Mat m(image.height, image.width, image.channels == 1 ? CV_8UC1 : CV_8UC3,
            const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat out = m;
  if (image.channels == 3) cv::cvtColor(m, out, cv::COLOR_RGB2BGR);
  // Compression level 1: the simulator writes thousands of frames; size matters less than time.
  if (!cv::imwrite(path, out, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
    throw InputError(path + ": cannot write PNG");
  }
}

std::optional<std::pair<int, int>> png_size(const std::string& path) {
  // Signature (8 bytes), IHDR length and type (8), then width and height, big-endian.
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {};
  if (!in.read(reinterpret_cast<char*>(h), sizeof h)) return std::nullopt;
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(h, kSignature, 8) != 0 || std::memcmp(h + 12, "IHDR", 4) != 0) {
    return std::nullopt;
  }
  const auto be32 = [&h](int at) {
    return (std::uint32_t{h[at]} << 24) | (std::uint32_t{h[at + 1]} << 16) |
           (std::uint32_t{h[at + 2]} << 8) | std::uint32_t{h[at + 3]};
  };
  const std::uint32_t w = be32(16), ht = be32(20);
  if (w > 0x7fffffffu || ht > 0x7fffffffu) return std::pair<int, int>{-1, -1};  // invalid PNG
  return std::pair<int, int>{static_cast<int>(w), static_cast<int>(ht)};
}

void refuse_oversized_png(const std::string& path, long long max_pixels) {
  const auto size = png_size(path);
  if (!size) return;
  const auto [w, h] = *size;
  if (w < 0 || static_cast<long long>(w) * h > max_pixels) {
    throw InputError(path + ": the PNG header states " + std::to_string(w) + "x" +
                     std::to_string(h) + " pixels, more than " + std::to_string(max_pixels) +
                     " (refused before decoding)");
  }
}

ImageU8 read_png(const std::string& path) {
  // Checked here, before OpenCV prints its own warning for a file it cannot open.
  if (!std::ifstream(path, std::ios::binary)) throw InputError(path + ": cannot open image file");
  refuse_oversized_png(path);
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw InputError(path + ": cannot read image");
  if (m.depth() != CV_8U) throw InputError(path + ": not an 8-bit image");
  if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
  if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2RGB);
  ImageU8 img(m.cols, m.rows, m.channels());
  for (int y = 0; y < m.rows; ++y) {
    std::memcpy(img.row(y), m.ptr(y), static_cast<std::size_t>(m.cols) * m.channels());
  }
  return img;
}

}  // namespace lpvimo
