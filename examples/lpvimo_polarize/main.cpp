// lpvimo_polarize RAW.png --out DIR [--pattern 90,45,135,0] [--bit-depth 12] [--msb-aligned]
// Converts a raw polarization mosaic into gray.png, dop.png, aop.png and rgb.png (paper eq. 1-5).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lpvimo/adapters/opencv_image.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/io/image_io.hpp"
#include "lpvimo/polarization/polarization_converter.hpp"

namespace {

void write_png(const std::filesystem::path& path, const cv::Mat& m) {
  if (!cv::imwrite(path.string(), m)) throw lpvimo::InputError("cannot write " + path.string());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Raw polarization mosaic -> gray / DoP / AoP / polarized RGB (LPVIMO-SAM eq. 1-5)"};
  app.option_defaults()->always_capture_default();  // --help shows each default
  std::string raw_path, out_dir, pattern = "90,45,135,0";
  lpvimo::PolarizationConfig cfg;
  app.add_option("raw", raw_path, "raw mosaic PNG (8-bit or 16-bit, one channel)")->required();
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--pattern", pattern, "row-major polarizer angles of the top-left 2x2");
  const CLI::Option* bit_depth =
      app.add_option("--bit-depth", cfg.bit_depth, "significant bits of a 16-bit mosaic (8..16)");
  const CLI::Option* msb_aligned = app.add_flag("--msb-aligned", cfg.msb_aligned,
                                                "16-bit mosaic: significant bits are the top ones");
  app.add_option("--dark-s0", cfg.dark_s0, "S0 below this (full scale pixel = 1) is dark");
  app.add_option("--saturation", cfg.saturation_level, "raw sample >= this (0..1] is saturated");
  CLI11_PARSE(app, argc, argv);

  try {
    cfg.pattern = lpvimo::MosaicPattern::parse(pattern);
    if (!std::ifstream(raw_path, std::ios::binary)) {
      throw lpvimo::InputError(raw_path + ": cannot open image file");
    }
    lpvimo::refuse_oversized_png(raw_path);
    const cv::Mat raw = cv::imread(raw_path, cv::IMREAD_UNCHANGED);
    if (raw.empty()) throw lpvimo::InputError("cannot read image " + raw_path);
    if (raw.channels() != 1) {
      throw lpvimo::InputError(raw_path + ": a raw mosaic has one channel, this file has " +
                               std::to_string(raw.channels()));
    }
    lpvimo::PolarizedImages out;
    lpvimo::PolarizationStats stats;
    const auto t0 = std::chrono::steady_clock::now();
    if (raw.depth() == CV_8U && (bit_depth->count() > 0 || msb_aligned->count() > 0)) {
      throw lpvimo::InputError(raw_path +
                               ": an 8-bit mosaic; --bit-depth and --msb-aligned "
                               "describe a 16-bit one");
    }
    if (raw.depth() == CV_8U) {
      stats = lpvimo::convert_mosaic(lpvimo::adapters::from_cv_mat<std::uint8_t>(raw), cfg, out);
    } else if (raw.depth() == CV_16U) {
      stats = lpvimo::convert_mosaic(lpvimo::adapters::from_cv_mat<std::uint16_t>(raw), cfg, out);
    } else {
      throw lpvimo::InputError(raw_path + ": expected an 8-bit or 16-bit mosaic");
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    const std::filesystem::path dir(out_dir);
    std::filesystem::create_directories(dir);
    write_png(dir / "gray.png", lpvimo::adapters::as_cv_mat(out.gray));
    write_png(dir / "dop.png", lpvimo::adapters::as_cv_mat(out.dop));
    write_png(dir / "aop.png", lpvimo::adapters::as_cv_mat(out.aop));
    cv::Mat bgr;  // lpvimo's rgb is R,G,B; PNG writing through OpenCV expects B,G,R
    cv::cvtColor(lpvimo::adapters::as_cv_mat(out.rgb), bgr, cv::COLOR_RGB2BGR);
    write_png(dir / "rgb.png", bgr);
    // The first conversion also builds the AoP table once; lpvimo_bench times steady state.
    std::printf("%s: %dx%d mosaic, pattern %s -> %dx%d outputs in %s (%.2f ms, first call)\n",
                raw_path.c_str(), raw.cols, raw.rows, cfg.pattern.to_string().c_str(),
                out.gray.width, out.gray.height, out_dir.c_str(), ms);
    std::printf("superpixels %ld, dark %ld, saturated %ld (DoP 0, AoP 0 there)\n",
                stats.superpixels, stats.dark, stats.saturated);
  } catch (const std::exception& e) {  // lpvimo::Error, and std::filesystem errors etc.
    std::fprintf(stderr, "lpvimo_polarize: %s\n", e.what());
    return 1;
  }
  return 0;
}
