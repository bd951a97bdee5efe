// The real IMX250MZR mosaics in ../shared/data/polarization (elerac/polanalyser, MIT).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <opencv2/imgcodecs.hpp>

#include "lpvimo/adapters/opencv_image.hpp"
#include "lpvimo/polarization/polarization_converter.hpp"
#include "test_data.hpp"

namespace lpvimo {
namespace {

ImageU8 load_mosaic(const std::string& path) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  EXPECT_EQ(m.type(), CV_8UC1) << path;
  return adapters::from_cv_mat<std::uint8_t>(m);
}

TEST(RealMosaic, CameraImageMatchesIndependentComputation) {
  LPVIMO_REQUIRE_DATA(path, "polarization/camera_IMX250MZR.png");
  const ImageU8 raw = load_mosaic(path);
  ASSERT_EQ(raw.width, 2448);
  ASSERT_EQ(raw.height, 2048);
  PolarizationConfig cfg;
  PolarizedImages out;
  StokesImages st;
  convert_mosaic(raw, cfg, out);
  compute_stokes(raw, cfg, st);
  // The float planes are an independent path (exact sqrt/atan2, no table): the 8-bit outputs
  // must be their eq. 3 / eq. 5 images to within one level (rounding ties of float vs table).
  long off = 0;
  for (int y = 0; y < out.gray.height; ++y) {
    for (int x = 0; x < out.gray.width; ++x) {
      const int gd = dop_to_u8(st.dop.at(x, y));
      const int ga = aop_to_u8(st.aop_rad.at(x, y));
      const int da = std::abs(out.aop.at(x, y) - ga);
      ASSERT_LE(std::abs(out.dop.at(x, y) - gd), 1) << x << "," << y;
      ASSERT_LE(std::min(da, 255 - da), 1) << x << "," << y;
      ASSERT_EQ(out.gray.at(x, y),
                static_cast<int>(std::min(255.f, std::floor(st.s0.at(x, y) * 255.f + 0.5f))));
      off += (out.dop.at(x, y) != gd) + (da != 0);
    }
  }
  EXPECT_LT(off, 0.001 * out.gray.width * out.gray.height);
}

/// Circular mean and spread of θ (period π) over a disc, skipping flagged superpixels.
struct AopStats {
  double mean_deg = 0.0;
  double std_deg = 0.0;
  long n = 0;
};
AopStats disc_aop(const StokesImages& st, int cx, int cy, int r) {
  std::complex<double> sum = 0.0;
  AopStats s;
  for (int y = cy - r; y <= cy + r; ++y) {
    for (int x = cx - r; x <= cx + r; ++x) {
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r * r) continue;
      if (st.flags.at(x, y) != kSuperpixelValid) continue;
      sum += std::polar(1.0, 2.0 * st.aop_rad.at(x, y));
      ++s.n;
    }
  }
  const double resultant = std::abs(sum) / std::max<long>(1, s.n);
  s.mean_deg = 0.5 * std::arg(sum) * 180.0 / M_PI;
  s.std_deg = 0.5 * std::sqrt(-2.0 * std::log(resultant)) * 180.0 / M_PI;
  return s;
}

TEST(RealMosaic, PolarizerFiltersStepBy45Degrees) {
  LPVIMO_REQUIRE_DATA(path, "polarization/polarizer_IMX250MZR.png");
  const ImageU8 raw = load_mosaic(path);
  StokesImages st;
  compute_stokes(raw, PolarizationConfig{}, st);
  // Centres of the four filters labelled 0°, 45°, 90°, 135° (left to right) in superpixels,
  // read off the gray image (docs/img/polarization); a 45-superpixel disc stays inside each.
  const int centres[4][2] = {{187, 542}, {500, 542}, {775, 542}, {1050, 542}};
  AopStats s[4];
  for (int k = 0; k < 4; ++k) {
    s[k] = disc_aop(st, centres[k][0], centres[k][1], 45);
    std::printf("filter %3d deg: mean AoP %6.1f deg, circular std %4.1f deg (%ld superpixels)\n",
                45 * k, s[k].mean_deg, s[k].std_deg, s[k].n);
    EXPECT_GT(s[k].n, 5000);
    EXPECT_LT(s[k].std_deg, 10.0) << "filter region " << k << " is not uniform in AoP";
  }
  for (int k = 0; k < 3; ++k) {
    const double step = std::remainder(s[k + 1].mean_deg - s[k].mean_deg, 180.0);
    EXPECT_NEAR(std::abs(step), 45.0, 10.0) << "filters " << k << " → " << k + 1;
  }
}

}  // namespace
}  // namespace lpvimo
