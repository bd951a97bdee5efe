#include "lpvimo/lidar/scan_preprocess.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "ray_caster.hpp"

namespace lpvimo {
namespace {

TEST(ScanPreprocess, DropsAndCountsUnusablePoints) {
  LidarScan scan;
  scan.t_ns = 42;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  scan.points = {{1, 2, 0, 1, 3, 0.01f},   {0, 0, 0, 1, 3, 0.02f},  {nan, 1, 1, 1, 3, 0.0f},
                 {0.1f, 0, 0, 1, 3, 0.0f}, {200, 0, 0, 1, 3, 0.0f}, {5, 0, 0, 1, 16, 0.0f},
                 {3, 1, 0, 1, 2, nan}};
  ScanHealth h;
  const LidarScan out = preprocess_scan(scan, ScanPreprocessConfig(), &h);
  EXPECT_EQ(out.t_ns, 42);
  ASSERT_EQ(out.points.size(), 1u);
  EXPECT_EQ(h.input_points, 7u);
  EXPECT_EQ(h.kept_points, 1u);
  EXPECT_EQ(h.dropped_origin, 1u);
  EXPECT_EQ(h.dropped_nonfinite, 2u);
  EXPECT_EQ(h.dropped_range, 2u);
  EXPECT_EQ(h.dropped_bad_ring, 1u);
  EXPECT_FALSE(h.ring_from_elevation);
  EXPECT_FALSE(h.time_missing);
}

TEST(ScanPreprocess, WarnsWhenTimeIsMissing) {
  LidarScan scan;
  scan.has_time = false;
  scan.points = {{1, 2, 0, 1, 3, 0.5f}};
  ScanHealth h;
  const LidarScan out = preprocess_scan(scan, ScanPreprocessConfig(), &h);
  EXPECT_TRUE(h.time_missing);
  EXPECT_FALSE(out.has_time);
  EXPECT_EQ(out.points[0].time, 0.0f);
  ASSERT_EQ(h.warnings.size(), 1u);
  EXPECT_NE(h.warnings[0].find("deskew"), std::string::npos);
}

// Rings derived from elevation reproduce the simulated beam index for 16, 32, 64, 128 rings.
class RingFromElevation : public ::testing::TestWithParam<test::BeamPattern> {};

TEST_P(RingFromElevation, RecoversTheBeamIndex) {
  const test::BeamPattern beams = GetParam();
  const test::SimScan sim =
      test::simulate_scan(test::room_scene(), beams, [](double) { return SE3::identity(); });
  LidarScan scan = sim.scan;
  scan.has_ring = false;
  ScanPreprocessConfig cfg;
  cfg.num_rings = beams.rings;
  cfg.min_elevation_deg = beams.min_elevation_deg;
  cfg.max_elevation_deg = beams.max_elevation_deg;
  ScanHealth h;
  const LidarScan out = preprocess_scan(scan, cfg, &h);
  ASSERT_GT(sim.scan.points.size(), 1000u);
  ASSERT_EQ(out.points.size(), sim.scan.points.size());
  EXPECT_TRUE(h.ring_from_elevation);
  std::size_t same = 0;
  for (std::size_t i = 0; i < out.points.size(); ++i)
    same += out.points[i].ring == sim.scan.points[i].ring;
  EXPECT_EQ(same, out.points.size()) << beams.rings << " rings";
}

INSTANTIATE_TEST_SUITE_P(Sensors, RingFromElevation,
                         ::testing::Values(test::vlp16(), test::hdl32(), test::ring64(),
                                           test::ring128()),
                         test::beam_pattern_name);

TEST(ScanPreprocess, ConfigIsValidatedWithItsLocation) {
  const auto reader = ConfigReader::from_string("num_rings: 0\n", "lidar.yaml");
  try {
    ScanPreprocessConfig::load(reader);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lidar.yaml"), std::string::npos) << e.what();
  }
  const auto ok = ConfigReader::from_string("num_rings: 32\nmax_range_m: 80\n", "lidar.yaml");
  EXPECT_EQ(ScanPreprocessConfig::load(ok).num_rings, 32);
}

}  // namespace
}  // namespace lpvimo
