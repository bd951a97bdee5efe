#include "lpvimo/io/config_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "lpvimo/core/error.hpp"

namespace lpvimo {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const char* kYaml = R"(
gravity_mps2: 9.80665
imu:
  rate_hz: 200
  acc_noise: 2.0e-3
  use_mag: true
  lever_arm_m: [0.1, -0.2, 0.3]
  T_b_s: [[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
name: test
)";

TEST(ConfigReader, ReadsTypedValuesAndKeepsDefaults) {
  const auto root = ConfigReader::from_string(kYaml, "test.yaml");
  double g = 0.0, missing = 42.0;
  root.get("gravity_mps2", g);
  root.get("not_there", missing);
  EXPECT_DOUBLE_EQ(g, 9.80665);
  EXPECT_DOUBLE_EQ(missing, 42.0);
  const auto imu = root.section("imu");
  int rate = 0;
  bool use_mag = false;
  Eigen::Vector3d lever = Eigen::Vector3d::Zero();
  Eigen::Matrix4d T = Eigen::Matrix4d::Zero();
  imu.require("rate_hz", rate);
  imu.get("use_mag", use_mag);
  imu.get("lever_arm_m", lever);
  imu.get("T_b_s", T);
  EXPECT_EQ(rate, 200);
  EXPECT_TRUE(use_mag);
  EXPECT_TRUE(lever.isApprox(Eigen::Vector3d(0.1, -0.2, 0.3)));
  EXPECT_DOUBLE_EQ(T(0, 3), 0.5);
  EXPECT_DOUBLE_EQ(T(3, 3), 1.0);
  // acc_noise and name were never read: both are reported with their full path.
  EXPECT_THAT(root.unknown_keys(), ElementsAre("imu.acc_noise", "name"));
  try {
    root.check_no_unknown_keys();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("test.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("'imu.acc_noise'"));
  }
}

TEST(ConfigReader, IllTypedValueNamesFileAndKey) {
  const auto root = ConfigReader::from_string("imu:\n  rate_hz: fast\n", "bad.yaml");
  int rate = 0;
  try {
    root.section("imu").get("rate_hz", rate);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.yaml: key 'imu.rate_hz' must be an integer, got 'fast'"));
  }
  Eigen::Vector3d v;
  const auto vec = ConfigReader::from_string("v: [1, 2]\n", "v.yaml");
  EXPECT_THROW(vec.get("v", v), ConfigError);
}

TEST(ConfigReader, MissingRequiredKeyAndMissingFile) {
  const auto root = ConfigReader::from_string("a: 1\n", "r.yaml");
  double x = 0;
  try {
    root.require("b", x);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("r.yaml: key 'b' is required but missing"));
  }
  EXPECT_THROW(ConfigReader::from_file("/nonexistent/lpvimo.yaml"), ConfigError);
  EXPECT_THROW(ConfigReader::from_string("a: [1, 2\n", "syntax.yaml"), ConfigError);
  EXPECT_THROW(ConfigReader::from_string("- 1\n- 2\n", "list.yaml"), ConfigError);
}

TEST(ConfigReader, ReadsFromFile) {
  const std::string path = ::testing::TempDir() + "/lpvimo_config_reader_test.yaml";
  {
    std::ofstream f(path);
    f << "x: 2.5\n";
  }
  const auto root = ConfigReader::from_file(path);
  double x = 0.0;
  root.require("x", x);
  EXPECT_DOUBLE_EQ(x, 2.5);
  EXPECT_TRUE(root.unknown_keys().empty());
}

TEST(ConfigReader, SetOverridesAndCreatesKeysBeforeTheyAreRead) {
  auto root = ConfigReader::from_string(kYaml, "test.yaml");
  root.set("gravity_mps2=9.81");                 // replaces a top-level value
  root.set("imu.rate_hz=400");                   // replaces a nested value
  root.set("imu.lever_arm_m=[0, 0, 1]");         // a list, in YAML
  root.set("camera.tracker.quality_level=0.9");  // creates both missing sections
  double g = 0.0, q = 0.0;
  int rate = 0;
  Eigen::Vector3d lever = Eigen::Vector3d::Zero();
  root.get("gravity_mps2", g);
  root.section("imu").get("rate_hz", rate);
  root.section("imu").get("lever_arm_m", lever);
  root.section("camera").section("tracker").get("quality_level", q);
  EXPECT_DOUBLE_EQ(g, 9.81);
  EXPECT_EQ(rate, 400);
  EXPECT_TRUE(lever.isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_DOUBLE_EQ(q, 0.9);
  // Keys not overridden are untouched.
  std::string name;
  root.get("name", name);
  EXPECT_EQ(name, "test");
}

TEST(ConfigReader, SetRejectsMalformedAssignmentsAndTyposStayErrors) {
  auto root = ConfigReader::from_string(kYaml, "test.yaml");
  EXPECT_THROW(root.set("gravity_mps2"), ConfigError);       // no '='
  EXPECT_THROW(root.set("=1"), ConfigError);                 // no key
  EXPECT_THROW(root.set("imu.rate_hz="), ConfigError);       // no value
  EXPECT_THROW(root.set("imu..rate_hz=1"), ConfigError);     // empty key part
  EXPECT_THROW(root.set("name.first=x"), ConfigError);       // 'name' is a value, not a section
  EXPECT_THROW(root.set("imu={rate_hz: 1}"), ConfigError);   // a mapping as the value
  EXPECT_THROW(root.set("imu.rate_hz=[1, 2"), ConfigError);  // not YAML
  // A misspelt key is set but never read: the usual unknown-key check reports it.
  root.set("imu.rte_hz=100");
  int rate = 0;
  root.section("imu").get("rate_hz", rate);
  EXPECT_THAT(root.unknown_keys(), ::testing::Contains("imu.rte_hz"));
  // An ill-typed override names itself as the source of the value.
  root.set("imu.rate_hz=fast");
  try {
    root.section("imu").get("rate_hz", rate);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'imu.rate_hz' (given by an override) must be an integer"));
  }
}

TEST(ConfigReader, ARepeatedKeyIsAnErrorNotAnIgnoredOverride) {
  // yaml-cpp returns the first copy of a repeated key: a block appended to a preset to override
  // it would be ignored silently.
  try {
    ConfigReader::from_string("window:\n  size: 12\n  size: 20\n", "dup.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("dup.yaml: duplicate key 'window.size' (line 3)"));
  }
  try {
    ConfigReader::from_string("window:\n  size: 12\nimu:\n  rate_hz: 200\nwindow:\n  size: 20\n",
                              "dup.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("duplicate key 'window' (line 5)"));
  }
  EXPECT_NO_THROW(ConfigReader::from_string("a:\n  size: 1\nb:\n  size: 2\n", "ok.yaml"));
}

TEST(ConfigReader, IntegersAreDecimal) {
  // yaml-cpp reads 010 as octal 8 and 0x14 as 20.
  for (const char* text : {"010", "0x14", "0o7"}) {
    const auto root = ConfigReader::from_string(std::string("n: ") + text + "\n", "int.yaml");
    int n = 0;
    EXPECT_THROW(root.get("n", n), ConfigError) << text;
  }
  for (const auto& [text, value] :
       std::vector<std::pair<std::string, int>>{{"0", 0}, {"10", 10}, {"-3", -3}, {"+7", 7}}) {
    const auto root = ConfigReader::from_string("n: " + text + "\n", "int.yaml");
    int n = 99;
    root.get("n", n);
    EXPECT_EQ(n, value) << text;
  }
}

}  // namespace
}  // namespace lpvimo
