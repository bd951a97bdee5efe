#include "feature_channels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "lpvimo/polarization/polarization_converter.hpp"

namespace lpvimo::vision_detail {
namespace {

// With aop_dop_gain the AoP images are pulled towards mid-gray by min(1, gain·DoP): a weakly
// polarized pixel keeps a fraction of its swing, a strongly polarized one all of it; without the
// gain both swing fully (what made noise blobs the strongest AoP corners).
TEST(FeatureChannels, AopImagesAreWeightedByTheDegreeOfPolarization) {
  const int w = 8, h = 2;
  ImageU8 gray(w, h, 1, 100), dop(w, h, 1, 0), aop(w, h, 1, 0);
  for (int x = 0; x < w; ++x) {
    aop.at(x, 0) = aop.at(x, 1) = static_cast<std::uint8_t>(32 * x);  // every AoP
    dop.at(x, 0) = dop_to_u8(0.02);                                   // weakly polarized row
    dop.at(x, 1) = dop_to_u8(0.4);                                    // strongly polarized row
  }
  FeatureTrackerConfig config;
  config.klt_with_gray = false;
  config.aop_dop_gain = 0.0;
  const FeatureImages images{&gray, &dop, &aop};
  const ChannelImages plain = make_channels(images, config, nullptr);
  config.aop_dop_gain = 5.0;
  const ChannelImages weighted = make_channels(images, config, nullptr);
  for (const auto c : {FeatureChannel::kAopCos, FeatureChannel::kAopSin}) {
    const cv::Mat& p = plain.image[static_cast<int>(c)];
    const cv::Mat& q = weighted.image[static_cast<int>(c)];
    const double w_low = 5.0 * u8_to_dop(dop_to_u8(0.02));  // ≈ 0.1
    for (int x = 0; x < w; ++x) {
      const double swing = p.at<std::uint8_t>(0, x) - 127.5;
      EXPECT_NEAR(q.at<std::uint8_t>(0, x) - 127.5, w_low * swing, 0.6) << x;
      EXPECT_EQ(q.at<std::uint8_t>(1, x), p.at<std::uint8_t>(1, x)) << x;  // 5 × 0.4 ≥ 1
    }
  }
}

}  // namespace
}  // namespace lpvimo::vision_detail
