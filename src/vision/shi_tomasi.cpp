#include "lpvimo/vision/shi_tomasi.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "lpvimo/adapters/opencv_image.hpp"
#include "lpvimo/core/error.hpp"

namespace lpvimo {
namespace {

/// Adds ∇I ∇Iᵀ of `image` (Sobel 3×3) to the per-pixel products xx, xy, yy.
void accumulate_gradient_products(const cv::Mat& image, cv::Mat& xx, cv::Mat& xy, cv::Mat& yy) {
  cv::Mat gx, gy;
  // 1/8: the Sobel weights sum to 8 per unit slope.
  cv::Sobel(image, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(image, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  xx += gx.mul(gx);
  xy += gx.mul(gy);
  yy += gy.mul(gy);
}

/// Window sums of the products, then the smaller eigenvalue of [[xx, xy], [xy, yy]]:
/// λ = (xx + yy)/2 − √(((xx − yy)/2)² + xy²).
ImageF min_eigenvalue(cv::Mat& xx, cv::Mat& xy, cv::Mat& yy, int block_size) {
  const cv::Size window(block_size, block_size);
  cv::boxFilter(xx, xx, CV_32F, window, cv::Point(-1, -1), false);
  cv::boxFilter(xy, xy, CV_32F, window, cv::Point(-1, -1), false);
  cv::boxFilter(yy, yy, CV_32F, window, cv::Point(-1, -1), false);
  ImageF out(xx.cols, xx.rows);
  for (int y = 0; y < xx.rows; ++y) {
    const float* a = xx.ptr<float>(y);
    const float* b = xy.ptr<float>(y);
    const float* c = yy.ptr<float>(y);
    float* o = out.row(y);
    for (int x = 0; x < xx.cols; ++x) {
      const float half_diff = 0.5F * (a[x] - c[x]);
      o[x] = 0.5F * (a[x] + c[x]) - std::sqrt(half_diff * half_diff + b[x] * b[x]);
    }
  }
  return out;
}

void check_image(const ImageF& image, int block_size, const char* what) {
  if (image.empty() || image.channels != 1) {
    throw InputError(std::string(what) + ": expected a non-empty single-channel image");
  }
  if (block_size < 1 || block_size % 2 == 0) {
    throw InputError(std::string(what) + ": block_size must be odd and positive, got " +
                     std::to_string(block_size));
  }
  // A NaN would spread through the filters and silently remove every corner near it.
  for (int y = 0; y < image.height; ++y) {
    const float* row = image.row(y);
    for (int x = 0; x < image.width; ++x) {
      if (!std::isfinite(row[x])) {
        throw InputError(std::string(what) + ": pixel (" + std::to_string(x) + ", " +
                         std::to_string(y) + ") is not finite");
      }
    }
  }
}

}  // namespace

ImageF shi_tomasi_response(const ImageF& image, int block_size) {
  check_image(image, block_size, "shi_tomasi_response");
  const cv::Mat img = adapters::as_cv_mat(image);
  cv::Mat xx = cv::Mat::zeros(img.size(), CV_32F), xy = xx.clone(), yy = xx.clone();
  accumulate_gradient_products(img, xx, xy, yy);
  return min_eigenvalue(xx, xy, yy, block_size);
}

ImageF shi_tomasi_response_circular(const ImageF& angle, double period, int block_size) {
  check_image(angle, block_size, "shi_tomasi_response_circular");
  if (!(period > 0.0) || !std::isfinite(period)) {
    throw InputError("shi_tomasi_response_circular: period must be finite and positive");
  }
  const double to_phase = 2.0 * M_PI / period, radius = period / (2.0 * M_PI);
  cv::Mat c(angle.height, angle.width, CV_32F), s(angle.height, angle.width, CV_32F);
  for (int y = 0; y < angle.height; ++y) {
    const float* a = angle.row(y);
    for (int x = 0; x < angle.width; ++x) {
      const double phi = to_phase * a[x];
      c.at<float>(y, x) = static_cast<float>(radius * std::cos(phi));
      s.at<float>(y, x) = static_cast<float>(radius * std::sin(phi));
    }
  }
  cv::Mat xx = cv::Mat::zeros(c.size(), CV_32F), xy = xx.clone(), yy = xx.clone();
  accumulate_gradient_products(c, xx, xy, yy);
  accumulate_gradient_products(s, xx, xy, yy);
  return min_eigenvalue(xx, xy, yy, block_size);
}

std::vector<PixelCorner> select_shi_tomasi_corners(const ImageF& response, const ImageU8* mask,
                                                   const ShiTomasiOptions& options) {
  if (response.empty() || response.channels != 1) {
    throw InputError("select_shi_tomasi_corners: expected a non-empty single-channel response");
  }
  if (mask &&
      (mask->width != response.width || mask->height != response.height || mask->channels != 1)) {
    throw InputError("select_shi_tomasi_corners: the mask must be single-channel and " +
                     std::to_string(response.width) + "x" + std::to_string(response.height));
  }
  if (!(options.quality_level > 0.0) || !(options.min_distance_px >= 0.0) ||
      options.max_corners < 1) {
    throw InputError(
        "select_shi_tomasi_corners: need quality_level > 0, min_distance_px >= 0, "
        "max_corners >= 1");
  }
  const cv::Mat r = adapters::as_cv_mat(response);
  cv::Mat m;
  if (mask) m = adapters::as_cv_mat(*mask);
  double max_response = 0.0;
  cv::minMaxLoc(r, nullptr, &max_response, nullptr, nullptr, m);
  const float threshold = static_cast<float>(max_response * options.quality_level);
  cv::Mat local_max;
  cv::dilate(r, local_max, cv::Mat());
  std::vector<PixelCorner> candidates;
  for (int y = 1; y + 1 < r.rows; ++y) {
    const float* v = r.ptr<float>(y);
    const float* d = local_max.ptr<float>(y);
    const std::uint8_t* allowed = mask ? mask->row(y) : nullptr;
    for (int x = 1; x + 1 < r.cols; ++x) {
      if (v[x] > threshold && v[x] == d[x] && (!allowed || allowed[x])) {
        candidates.push_back({static_cast<float>(x), static_cast<float>(y), v[x]});
      }
    }
  }
  // Strongest first; ties in raster order so the result does not depend on the sort.
  std::stable_sort(
      candidates.begin(), candidates.end(),
      [](const PixelCorner& a, const PixelCorner& b) { return a.response > b.response; });
  // Greedy minimum distance on a grid of min_distance cells: a candidate only needs the accepted
  // corners of the 3×3 cells around it.
  const double min_d = options.min_distance_px;
  const int cell = std::max(1, static_cast<int>(std::ceil(min_d)));
  const int gw = (r.cols + cell - 1) / cell, gh = (r.rows + cell - 1) / cell;
  std::vector<std::vector<PixelCorner>> grid(static_cast<std::size_t>(gw) * gh);
  const auto too_close = [&](const PixelCorner& p, int gx, int gy) {
    for (int yy = std::max(0, gy - 1); yy <= std::min(gh - 1, gy + 1); ++yy) {
      for (int xx = std::max(0, gx - 1); xx <= std::min(gw - 1, gx + 1); ++xx) {
        for (const PixelCorner& q : grid[static_cast<std::size_t>(yy) * gw + xx]) {
          const double dx = p.x - q.x, dy = p.y - q.y;
          if (dx * dx + dy * dy < min_d * min_d) return true;
        }
      }
    }
    return false;
  };
  std::vector<PixelCorner> corners;
  for (const PixelCorner& p : candidates) {
    const int gx = static_cast<int>(p.x) / cell, gy = static_cast<int>(p.y) / cell;
    if (too_close(p, gx, gy)) continue;
    grid[static_cast<std::size_t>(gy) * gw + gx].push_back(p);
    corners.push_back(p);
    if (static_cast<int>(corners.size()) >= options.max_corners) break;
  }
  return corners;
}

}  // namespace lpvimo
