// Optional cv::Mat ↔ lpvimo::Image conversion (include only where OpenCV is wanted).
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <cstring>
#include <type_traits>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/image.hpp"

namespace lpvimo::adapters {

/// OpenCV depth code of an element type (CV_8U, CV_16U, CV_32F).
template <typename T>
constexpr int cv_depth_of() {
  static_assert(std::is_same_v<T, std::uint8_t> || std::is_same_v<T, std::uint16_t> ||
                    std::is_same_v<T, float>,
                "lpvimo::Image adapters support uint8, uint16 and float");
  if constexpr (std::is_same_v<T, std::uint8_t>) return CV_8U;
  if constexpr (std::is_same_v<T, std::uint16_t>) return CV_16U;
  return CV_32F;
}

/// A cv::Mat header over the Image's buffer (no copy; valid while `img` lives and is not
/// resized). cv::Mat has no const view: do not write through the header of a const Image.
template <typename T>
cv::Mat as_cv_mat(const Image<T>& img) {
  return cv::Mat(img.height, img.width, CV_MAKETYPE(cv_depth_of<T>(), img.channels),
                 const_cast<T*>(img.data.data()));
}

/// Deep copy of a cv::Mat into an Image; throws InputError when the depth does not match T.
template <typename T>
Image<T> from_cv_mat(const cv::Mat& m) {
  if (m.depth() != cv_depth_of<T>()) {
    throw InputError("from_cv_mat: cv::Mat depth " + std::to_string(m.depth()) +
                     " does not match the requested lpvimo::Image element type");
  }
  Image<T> img(m.cols, m.rows, m.channels());
  const std::size_t row_bytes = static_cast<std::size_t>(m.cols) * m.elemSize();
  for (int y = 0; y < m.rows; ++y) std::memcpy(img.row(y), m.ptr(y), row_bytes);
  return img;
}

}  // namespace lpvimo::adapters
