#include "lpvimo/aiding/aiding_config.hpp"

#include <ceres/loss_function.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {
namespace {

TEST(AidingConfig, LoadsNestedSectionsAndKeepsDefaults) {
  const auto root = ConfigReader::from_string(R"(
magnetometer:
  heading_noise_deg: 2.0
  gate: {max_heading_deviation_deg: 15.0}
  loss: {kind: cauchy, scale_sigma: 2.0}
optical_flow:
  estimate_scale: true
  frame_period_s: 0.0099
  gate: {min_quality: 40}
range:
  offset_m: -0.037
  ground: {persist_count: 6}
)",
                                              "test.yaml");
  const auto mag = MagnetometerAidingConfig::load(root.section("magnetometer"));
  const auto flow = FlowAidingConfig::load(root.section("optical_flow"));
  const auto range = RangeAidingConfig::load(root.section("range"));
  root.check_no_unknown_keys();
  EXPECT_DOUBLE_EQ(mag.heading_noise_deg, 2.0);
  EXPECT_DOUBLE_EQ(mag.gate.max_heading_deviation_deg, 15.0);
  EXPECT_DOUBLE_EQ(mag.gate.max_norm_deviation_uT, 2.0);
  EXPECT_EQ(mag.loss.kind, "cauchy");
  EXPECT_TRUE(flow.estimate_scale);
  EXPECT_DOUBLE_EQ(flow.frame_period_s, 0.0099);
  EXPECT_EQ(flow.max_dropped_frames, 5);
  EXPECT_EQ(flow.gate.min_quality, 40);
  EXPECT_DOUBLE_EQ(range.offset_m, -0.037);
  EXPECT_EQ(range.ground.persist_count, 6);
  const auto loss = make_robust_loss(mag.loss);
  ASSERT_NE(loss, nullptr);
  double rho[3];
  loss->Evaluate(100.0, rho);  // Cauchy at s = 2: ρ(100) = 4·log(1 + 25)
  EXPECT_NEAR(rho[0], 4.0 * std::log(26.0), 1e-12);
  RobustLossConfig none;
  none.kind = "none";
  EXPECT_EQ(make_robust_loss(none), nullptr);
}

TEST(AidingConfig, BadValuesNameTheKey) {
  const auto bad_loss = ConfigReader::from_string("loss: {kind: tukey}", "a.yaml");
  EXPECT_THROW(MagnetometerAidingConfig::load(bad_loss), ConfigError);
  const auto negative = ConfigReader::from_string("noise_m: -1", "b.yaml");
  try {
    RangeAidingConfig::load(negative);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("noise_m"), std::string::npos) << e.what();
  }
  const auto range_order =
      ConfigReader::from_string("gate: {min_distance_m: 3, max_distance_m: 2}", "c.yaml");
  EXPECT_THROW(FlowAidingConfig::load(range_order), ConfigError);
  EXPECT_THROW(FlowAidingConfig::load(ConfigReader::from_string("frame_period_s: -0.01", "d.yaml")),
               ConfigError);
  // A tilt beyond 90° would accept a beam pointing up (both were accepted).
  EXPECT_THROW(RangeAidingConfig::load(ConfigReader::from_string("max_tilt_deg: 200", "e.yaml")),
               ConfigError);
  EXPECT_THROW(
      FlowAidingConfig::load(ConfigReader::from_string("gate: {max_tilt_deg: 120}", "f.yaml")),
      ConfigError);
  EXPECT_NO_THROW(RangeAidingConfig::load(ConfigReader::from_string("max_tilt_deg: 90", "g.yaml")));
}

}  // namespace
}  // namespace lpvimo
