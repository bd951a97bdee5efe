#include "lpvimo/io/image_io.hpp"

#include <cstring>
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

ImageU8 read_png(const std::string& path) {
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
