#include <gtest/gtest.h>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "lpvimo/polarization/polarization_config.hpp"

namespace lpvimo {
namespace {

TEST(MosaicPattern, DefaultIsImx250mzr) {
  const MosaicPattern p;
  EXPECT_EQ(p.to_string(), "90,45,135,0");
  EXPECT_EQ(p.position_of(90), 0);
  EXPECT_EQ(p.position_of(45), 1);
  EXPECT_EQ(p.position_of(135), 2);
  EXPECT_EQ(p.position_of(0), 3);
}

TEST(MosaicPattern, ParsesAndRejects) {
  EXPECT_EQ(MosaicPattern::parse("0, 45,90,135").position_of(135), 3);
  EXPECT_THROW(MosaicPattern::parse("0,45,90"), ConfigError);
  EXPECT_THROW(MosaicPattern::parse("0,45,90,135,0"), ConfigError);
  EXPECT_THROW(MosaicPattern::parse("0,45,90,90"), ConfigError);
  EXPECT_THROW(MosaicPattern::parse("0,45,x,135"), ConfigError);
  EXPECT_THROW(MosaicPattern::parse("0,45,90,135deg"), ConfigError);
  EXPECT_THROW(MosaicPattern().position_of(30), ConfigError);
}

TEST(PolarizationConfig, LoadsFromYaml) {
  const auto reader = ConfigReader::from_string(
      "pattern: 0,45,135,90\nbit_depth: 12\nmsb_aligned: true\ndark_s0: 0.01\n", "pol.yaml");
  const PolarizationConfig cfg = PolarizationConfig::load(reader);
  reader.check_no_unknown_keys();
  EXPECT_EQ(cfg.pattern.to_string(), "0,45,135,90");
  EXPECT_EQ(cfg.bit_depth, 12);
  EXPECT_TRUE(cfg.msb_aligned);
  EXPECT_DOUBLE_EQ(cfg.dark_s0, 0.01);
  EXPECT_DOUBLE_EQ(cfg.saturation_level, 1.0);
}

TEST(PolarizationConfig, ErrorsNameTheFileAndKey) {
  try {
    PolarizationConfig::load(ConfigReader::from_string("pattern: 0,45,90\n", "pol.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pol.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pattern"), std::string::npos) << e.what();
  }
  EXPECT_THROW(PolarizationConfig::load(ConfigReader::from_string("bit_depth: 20\n", "p.yaml")),
               ConfigError);
  EXPECT_THROW(
      PolarizationConfig::load(ConfigReader::from_string("saturation_level: 0\n", "p.yaml")),
      ConfigError);
}

}  // namespace
}  // namespace lpvimo
