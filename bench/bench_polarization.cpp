// BM_Polarization*: full 2448×2048 8-bit mosaic → gray, DoP, AoP, polarized RGB on one core,
// lpvimo's single-pass kernel next to a straightforward OpenCV implementation of eq. 1-5.
// Input: ../shared/data/polarization/camera_IMX250MZR.png when run from the project root,
// otherwise a deterministic synthetic mosaic of the same size.
#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <vector>

#include "lpvimo/adapters/opencv_image.hpp"
#include "lpvimo/polarization/polarization_converter.hpp"

namespace {

const cv::Mat& bench_mosaic() {
  static const cv::Mat mosaic = [] {
    cv::Mat m =
        cv::imread("../shared/data/polarization/camera_IMX250MZR.png", cv::IMREAD_GRAYSCALE);
    if (m.empty() || m.cols != 2448 || m.rows != 2048) {
      m.create(2048, 2448, CV_8U);
      std::mt19937 rng(7);
      std::uniform_int_distribution<int> u(0, 255);
      for (int y = 0; y < m.rows; ++y) {
        for (int x = 0; x < m.cols; ++x)
          m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(u(rng));
      }
    }
    return m;
  }();
  return mosaic;
}

/// The same equations written plainly with OpenCV array operations (the comparison baseline).
struct OpenCvConverter {
  cv::Mat gray, dop, aop, rgb;
  void operator()(const cv::Mat& raw, const lpvimo::PolarizationConfig& cfg) {
    const int w = raw.cols / 2, h = raw.rows / 2;
    const cv::Mat pairs = raw.reshape(1, h);  // one row = two raw rows
    std::vector<cv::Mat> pos(4), cols;
    cv::split(pairs.colRange(0, raw.cols).clone().reshape(2), cols);
    pos[0] = cols[0];
    pos[1] = cols[1];
    cv::split(pairs.colRange(raw.cols, 2 * raw.cols).clone().reshape(2), cols);
    pos[2] = cols[0];
    pos[3] = cols[1];
    cv::Mat i[4], vmax, vmax23;
    const int angles[4] = {0, 45, 90, 135};
    for (int k = 0; k < 4; ++k) pos[cfg.pattern.position_of(angles[k])].convertTo(i[k], CV_32F);
    cv::max(pos[0], pos[1], vmax);
    cv::max(pos[2], pos[3], vmax23);
    cv::max(vmax, vmax23, vmax);
    const cv::Mat s0 = (i[0] + i[1] + i[2] + i[3]) * 0.5f;
    const cv::Mat s1 = i[0] - i[2], s2 = i[1] - i[3];
    cv::Mat mag, d, phi;
    cv::magnitude(s1, s2, mag);
    cv::Mat s0_safe = cv::max(s0, 1e-3);
    cv::divide(mag, s0_safe, d);
    d = cv::min(d, 1.0);
    cv::Mat gd = d.mul(2.0 - d) * 255.0;
    cv::phase(s1, s2, phi);  // [0, 2π)
    cv::subtract(phi, 2.0 * CV_PI, phi, phi > CV_PI);
    cv::Mat ga = phi * (255.0 / (2.0 * CV_PI)) + 127.5;
    const cv::Mat bad = (vmax >= 255) | (s0 < cfg.dark_s0 * 255.0);
    gd.setTo(0, bad);
    ga.setTo(127.5, bad);
    s0.convertTo(gray, CV_8U);
    gd.convertTo(dop, CV_8U);
    ga.convertTo(aop, CV_8U);
    cv::merge(std::vector<cv::Mat>{dop, gray, aop}, rgb);
    (void)w;
  }
};

void convert_u8(benchmark::State& state, const lpvimo::PolarizationConfig& cfg) {
  const lpvimo::ImageU8 raw = lpvimo::adapters::from_cv_mat<std::uint8_t>(bench_mosaic());
  lpvimo::PolarizedImages out;
  lpvimo::convert_mosaic(raw, cfg, out);  // allocate once, as a frame loop would
  for (auto _ : state) {
    benchmark::DoNotOptimize(lpvimo::convert_mosaic(raw, cfg, out));
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * static_cast<long>(raw.data.size()));
}

void BM_PolarizationConvertU8(benchmark::State& state) {
  convert_u8(state, lpvimo::PolarizationConfig{});
}
BENCHMARK(BM_PolarizationConvertU8)->Unit(benchmark::kMillisecond);

/// Any pattern other than the IMX250MZR default runs the run-time-layout instance.
void BM_PolarizationConvertU8OtherPattern(benchmark::State& state) {
  lpvimo::PolarizationConfig cfg;
  cfg.pattern = lpvimo::MosaicPattern::parse("0,45,135,90");
  convert_u8(state, cfg);
}
BENCHMARK(BM_PolarizationConvertU8OtherPattern)->Unit(benchmark::kMillisecond);

void BM_PolarizationOpenCvReference(benchmark::State& state) {
  const cv::Mat& raw = bench_mosaic();
  const lpvimo::PolarizationConfig cfg;
  OpenCvConverter conv;
  cv::setNumThreads(1);  // one core, like lpvimo's kernel
  for (auto _ : state) {
    conv(raw, cfg);
    benchmark::DoNotOptimize(conv.rgb.data);
  }
  state.SetBytesProcessed(state.iterations() * static_cast<long>(raw.total()));
}
BENCHMARK(BM_PolarizationOpenCvReference)->Unit(benchmark::kMillisecond);

void BM_PolarizationStokesFloat(benchmark::State& state) {
  const lpvimo::ImageU8 raw = lpvimo::adapters::from_cv_mat<std::uint8_t>(bench_mosaic());
  const lpvimo::PolarizationConfig cfg;
  lpvimo::StokesImages out;
  lpvimo::compute_stokes(raw, cfg, out);
  for (auto _ : state) {
    benchmark::DoNotOptimize(lpvimo::compute_stokes(raw, cfg, out));
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * static_cast<long>(raw.data.size()));
}
BENCHMARK(BM_PolarizationStokesFloat)->Unit(benchmark::kMillisecond);

}  // namespace
