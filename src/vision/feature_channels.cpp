#include "feature_channels.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "lpvimo/adapters/opencv_image.hpp"
#include "lpvimo/polarization/polarization_converter.hpp"

namespace lpvimo::vision_detail {
namespace {

/// 256-entry tables g → 127.5·(1 + cos φ), 127.5·(1 + sin φ) with φ = g·2π/255.
struct AopTrigTables {
  cv::Mat cos_lut, sin_lut;
  AopTrigTables() : cos_lut(1, 256, CV_8U), sin_lut(1, 256, CV_8U) {
    for (int g = 0; g < 256; ++g) {
      const double phi = g * 2.0 * M_PI / 255.0;
      cos_lut.at<std::uint8_t>(g) = cv::saturate_cast<std::uint8_t>(127.5 * (1.0 + std::cos(phi)));
      sin_lut.at<std::uint8_t>(g) = cv::saturate_cast<std::uint8_t>(127.5 * (1.0 + std::sin(phi)));
    }
  }
};

// The AoP images weighted by w = min(1, gain·DoP) about their mid-gray: 127.5·(1 + w·cos φ),
// 127.5·(1 + w·sin φ), i.e. the normalized Stokes components s1/s0, s2/s0 scaled by the gain.
// The AoP's noise grows as 1/DoP (σ_θ ≈ σ_DoP / (2·DoP)), so unweighted the strongest corners
// of these images are noise blobs on weakly polarizing surfaces; weighted, every part of the
// image carries about the same noise.
void weight_by_dop(const cv::Mat& dop_u8, double gain, cv::Mat& cos_image, cv::Mat& sin_image) {
  std::array<float, 256> w{};
  for (int g = 0; g < 256; ++g) {
    w[g] = static_cast<float>(std::min(1.0, gain * u8_to_dop(static_cast<std::uint8_t>(g))));
  }
  for (cv::Mat* image : {&cos_image, &sin_image}) {
    for (int r = 0; r < image->rows; ++r) {
      const std::uint8_t* d = dop_u8.ptr<std::uint8_t>(r);
      std::uint8_t* px = image->ptr<std::uint8_t>(r);
      for (int c = 0; c < image->cols; ++c) {
        px[c] = cv::saturate_cast<std::uint8_t>(127.5f + (px[c] - 127.5f) * w[d[c]]);
      }
    }
  }
}

}  // namespace

ChannelImages make_channels(const FeatureImages& images, const FeatureTrackerConfig& config,
                            cv::CLAHE* clahe) {
  ChannelImages ch;
  const cv::Mat gray = adapters::as_cv_mat(*images.gray);
  const auto gi = static_cast<int>(FeatureChannel::kGray);
  if (clahe) {
    clahe->apply(gray, ch.image[gi]);
  } else {
    ch.image[gi] = gray.clone();  // the caller's buffer may change before the next frame
  }
  ch.enabled[gi] = true;
  if (config.use_dop) {
    const auto di = static_cast<int>(FeatureChannel::kDop);
    ch.image[di] = adapters::as_cv_mat(*images.dop).clone();
    ch.enabled[di] = true;
  }
  if (config.use_aop) {
    static const AopTrigTables tables;
    const cv::Mat aop = adapters::as_cv_mat(*images.aop);
    const auto ci = static_cast<int>(FeatureChannel::kAopCos);
    const auto si = static_cast<int>(FeatureChannel::kAopSin);
    cv::LUT(aop, tables.cos_lut, ch.image[ci]);
    cv::LUT(aop, tables.sin_lut, ch.image[si]);
    if (config.aop_dop_gain > 0.0) {
      weight_by_dop(adapters::as_cv_mat(*images.dop), config.aop_dop_gain, ch.image[ci],
                    ch.image[si]);
    }
    cv::Mat mask;
    cv::compare(adapters::as_cv_mat(*images.dop), cv::Scalar(dop_to_u8(config.aop_min_dop)), mask,
                cv::CMP_GE);
    ch.detect_mask[ci] = mask;
    ch.detect_mask[si] = mask;
    ch.enabled[ci] = ch.enabled[si] = true;
  }
  for (int c = 0; c < kFeatureChannelCount; ++c) {
    if (!ch.enabled[c]) continue;
    ch.klt_image[c] = ch.image[c];
    if (c != gi && config.klt_with_gray) {
      cv::merge(std::vector<cv::Mat>{ch.image[gi], ch.image[c]}, ch.klt_image[c]);
    }
  }
  return ch;
}

}  // namespace lpvimo::vision_detail
