// Trajectory readers and writers: exact stamps, format detection, raw KITTI rotations, errors
// that name the file and line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/io/csv_table.hpp"
#include "lpvimo/io/trajectory_io.hpp"
#include "test_data.hpp"

namespace lpvimo {

// How gtest prints a format (found by ADL in the enum's namespace): it printed the enum's
// bytes, which ctest's test names then carried.
static void PrintTo(TrajectoryFormat f, std::ostream* os) { *os << to_string(f); }

namespace {

using ::testing::HasSubstr;

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "lpvimo_traj_io_" + name;
  std::ofstream(path) << text;
  return path;
}

/// The InputError message of reading `text` (empty when it reads fine).
std::string read_error(const std::string& name, const std::string& text,
                       TrajectoryFormat format = TrajectoryFormat::kAuto) {
  try {
    read_trajectory(write_temp(name, text), format);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseScaledDecimal, ConvertsSecondsToExactNanoseconds) {
  EXPECT_EQ(parse_scaled_decimal("1403715273.262142976", 9), 1403715273262142976);
  EXPECT_EQ(parse_scaled_decimal("1.036990e-01", 9), 103699000);
  EXPECT_EQ(parse_scaled_decimal("0.000000e+00", 9), 0);
  EXPECT_EQ(parse_scaled_decimal("-0.5", 9), -500000000);
  EXPECT_EQ(parse_scaled_decimal("+12", 9), 12000000000);
  EXPECT_EQ(parse_scaled_decimal(".25", 9), 250000000);
  EXPECT_EQ(parse_scaled_decimal("1403715273262142976", 0), 1403715273262142976);
  // Rounded half away from zero past the ninth decimal.
  EXPECT_EQ(parse_scaled_decimal("0.0000000015", 9), 2);
  EXPECT_EQ(parse_scaled_decimal("-0.0000000015", 9), -2);
  EXPECT_EQ(parse_scaled_decimal("0.0000000014999", 9), 1);
  EXPECT_EQ(parse_scaled_decimal("1e-20", 9), 0);
}

TEST(ParseScaledDecimal, RejectsNonNumbersAndOverflow) {
  for (const char* bad : {"", "-", ".", "abc", "1.2.3", "1e", "1e+", "12a", "nan", "inf", "1 2"}) {
    EXPECT_FALSE(parse_scaled_decimal(bad, 9).has_value()) << bad;
  }
  EXPECT_FALSE(parse_scaled_decimal("1e10", 9).has_value());  // 1e19 ns > 2^63
  EXPECT_EQ(parse_scaled_decimal("9e9", 9), 9'000'000'000'000'000'000);
  EXPECT_EQ(parse_scaled_decimal("9223372036854775807", 0), INT64_MAX);
  EXPECT_FALSE(parse_scaled_decimal("9223372036854775808", 0).has_value());
  EXPECT_FALSE(parse_scaled_decimal("9223372036854775807.5", 0).has_value());
  EXPECT_EQ(parse_scaled_decimal("-9223372036854775807", 0), -INT64_MAX);
}

TEST(FormatNsAsSeconds, PrintsNineDecimalsExactly) {
  EXPECT_EQ(format_ns_as_seconds(1403715273262142976), "1403715273.262142976");
  EXPECT_EQ(format_ns_as_seconds(-1), "-0.000000001");
  EXPECT_EQ(format_ns_as_seconds(12500000000), "12.500000000");
  EXPECT_EQ(format_ns_as_seconds(0), "0.000000000");
}

TEST(TrajectoryFormat, DetectedFromTheFirstDataLine) {
  EXPECT_EQ(detect_trajectory_format(write_temp("d1.txt", "# comment\n\n1 0 0 0 0 0 0 1\n")),
            TrajectoryFormat::kTum);
  EXPECT_EQ(detect_trajectory_format(write_temp("d2.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n")),
            TrajectoryFormat::kKitti);
  EXPECT_EQ(detect_trajectory_format(write_temp("d3.csv", "#t,x\n1,0,0,0,1,0,0,0\n")),
            TrajectoryFormat::kAsl);
  EXPECT_THAT(read_error("d4.txt", "# c\n1 2 3\n"), HasSubstr("d4.txt:2: cannot detect"));
  EXPECT_EQ(parse_trajectory_format("euroc"), TrajectoryFormat::kAsl);
  EXPECT_THROW(parse_trajectory_format("csv"), ConfigError);
}

TEST(ReadTrajectory, TumStampsExactAndQuaternionXyzw) {
  // 90° about z: q = (x, y, z, w) = (0, 0, sin 45°, cos 45°), given unnormalized (×2).
  const std::string path = write_temp(
      "tum.txt",
      "# t x y z qx qy qz qw\n1403715273.262142976 1 2 3 0 0 1.41421356237 1.41421356237\n"
      "1403715273.312142976 4 5 6 0 0 0 1\n");
  const PoseTrajectory t = read_trajectory(path);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.t_ns[0], 1403715273262142976);
  EXPECT_EQ(t.t_ns[1] - t.t_ns[0], 50000000);
  EXPECT_TRUE(t.position(0).isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(t.rotation(0).isApprox(rotation_from_rpy(0, 0, M_PI / 2), 1e-10));
  EXPECT_EQ(t.name, path);
}

// A ground truth whose header gives the quaternion as x, y, z, w used to be read as w, x, y, z
// without a word (90° about z became a different rotation); the dataset reader checks the same.
TEST(ReadTrajectory, AnAslHeaderWithTheQuaternionInAnotherOrderIsRefused) {
  const std::string xyzw =
      write_temp("asl_xyzw.csv",
                 "#timestamp [ns],p_x [m],p_y [m],p_z [m],q_x [],q_y [],q_z [],q_w []\n"
                 "1,0,0,0,0,0,0.7071,0.7071\n");
  EXPECT_THROW(read_trajectory(xyzw), InputError);
  EXPECT_THROW(require_wxyz_quaternion_columns({"t", "p_x", "p_y", "p_z", "qx", "qy", "qz", "qw"},
                                               4, "names"),
               InputError);
  // Names that say w, x, y, z, or nothing, are read as before.
  EXPECT_NO_THROW(require_wxyz_quaternion_columns(
      {"timestamp [ns]", "p [m]", "p", "p", "q_RS_w []", "q_RS_x []", "q_RS_y []", "q_RS_z []"}, 4,
      "euroc"));
  EXPECT_NO_THROW(
      require_wxyz_quaternion_columns({"t", "a", "b", "c", "d", "e", "f", "g"}, 4, "plain"));
}

TEST(ReadTrajectory, AslNanosecondsQuaternionWFirstExtraColumnsIgnored) {
  const std::string path = write_temp("asl.csv",
                                      "#timestamp, p_x, p_y, p_z, q_w, q_x, q_y, q_z, v_x\n"
                                      "1403715273262142976, 1.5, -2, 0.25, 0, 1, 0, 0, 9\n"
                                      "1403715273267142976,1.5,-2,0.25,1,0,0,0,9\n");
  const PoseTrajectory t = read_trajectory(path);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.t_ns[0], 1403715273262142976);
  EXPECT_EQ(t.t_ns[1], 1403715273267142976);
  EXPECT_TRUE(t.rotation(0).isApprox(rotation_from_rpy(M_PI, 0, 0), 1e-12));  // q = x axis
  EXPECT_TRUE(t.position(1).isApprox(Eigen::Vector3d(1.5, -2, 0.25)));
}

TEST(ReadTrajectory, AslStampsWithAFractionAreRejected) {
  // A comma-separated file with stamps in seconds is detected as ASL; its stamps must not be
  // rounded to whole nanoseconds (0.5 → 1 ns, 1.5 → 2 ns).
  const std::string seconds = "0.5,0,0,0,1,0,0,0\n1.5,1,0,0,1,0,0,0\n";
  EXPECT_THAT(read_error("frac1.csv", seconds), HasSubstr("frac1.csv:1: ASL stamp '0.5'"));
  EXPECT_THAT(read_error("frac1.csv", seconds), HasSubstr("integer nanoseconds"));
  EXPECT_THAT(read_error("frac2.csv", "1403715273262142976.25,0,0,0,1,0,0,0\n"),
              HasSubstr("frac2.csv:1: ASL stamp"));
  EXPECT_THAT(read_error("frac3.csv", "1,0,0,0,1,0,0,0\n15e-1,0,0,0,1,0,0,0\n"),
              HasSubstr("frac3.csv:2: ASL stamp '15e-1'"));
  // Whole numbers of nanoseconds written with a point or an exponent are fine.
  const PoseTrajectory t =
      read_trajectory(write_temp("frac4.csv",
                                 "1e3,0,0,0,1,0,0,0\n1.5e3,0,0,0,1,0,0,0\n2000.000,0,0,0,1,0,0,0\n"
                                 "25000e-1,0,0,0,1,0,0,0\n1403715273262142976.0,0,0,0,1,0,0,0\n"));
  EXPECT_EQ(t.t_ns, (std::vector<TimeNs>{1000, 1500, 2000, 2500, 1403715273262142976}));
}

TEST(ReadTrajectory, Utf8ByteOrderMarkAtTheStartIsSkipped) {
  const std::string bom = "\xEF\xBB\xBF";
  const std::string asl =
      write_temp("bom.csv", bom +
                                "#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z\n0,0,0,0,1,0,0,0\n"
                                "1000000000,1,0,0,1,0,0,0\n");
  EXPECT_EQ(detect_trajectory_format(asl), TrajectoryFormat::kAsl);
  EXPECT_EQ(read_trajectory(asl).t_ns, (std::vector<TimeNs>{0, 1000000000}));
  const std::string tum = write_temp("bom.txt", bom + "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n");
  EXPECT_EQ(detect_trajectory_format(tum), TrajectoryFormat::kTum);
  EXPECT_EQ(read_trajectory(tum).t_ns, (std::vector<TimeNs>{0, 1000000000}));
  // Only at the start of the file: elsewhere it is text that is not a number.
  EXPECT_THAT(read_error("bom2.txt", "0 0 0 0 0 0 0 1\n" + bom + "1 1 0 0 0 0 0 1\n"),
              HasSubstr("bom2.txt:2: '" + bom + "1' is not a valid time stamp"));
}

TEST(ReadTrajectory, KittiRotationKeptExactlyAsPrinted) {
  LPVIMO_REQUIRE_DATA(path, "evo/KITTI_00_ORB.txt");
  const PoseTrajectory t = read_trajectory(path);
  ASSERT_EQ(t.size(), 4541u);
  EXPECT_FALSE(t.has_stamps());
  // First line: "1.000000000 -0.000000000 0.000000000 -0.000000004 -0.000000000 0.999999940 …".
  EXPECT_EQ(t.T_w_b[0](1, 1), 0.999999940);
  EXPECT_EQ(t.T_w_b[0](0, 3), -0.000000004);
  EXPECT_EQ(t.T_w_b[0](3, 3), 1.0);
  EXPECT_NE(t.rotation(0).determinant(), 1.0);  // not re-orthonormalized
}

TEST(ReadTrajectory, KittiWithTimesFile) {
  const std::string poses =
      write_temp("k.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n");
  const std::string times = write_temp("k_times.txt", "0.000000e+00\n1.036990e-01\n");
  const PoseTrajectory t = read_trajectory(poses, TrajectoryFormat::kAuto, times);
  ASSERT_EQ(t.t_ns.size(), 2u);
  EXPECT_EQ(t.t_ns[1], 103699000);
  const std::string short_times = write_temp("k_times_short.txt", "0\n");
  try {
    read_trajectory(poses, TrajectoryFormat::kAuto, short_times);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("k_times_short.txt: 1 stamps for the 2 poses"));
  }
  EXPECT_THROW(
      read_trajectory(write_temp("t2.txt", "1 0 0 0 0 0 0 1\n"), TrajectoryFormat::kAuto, times),
      InputError);
}

TEST(ReadTrajectory, MalformedInputNamesFileAndLine) {
  EXPECT_THAT(read_error("m1.txt", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n"),
              HasSubstr("m1.txt:2: TUM line needs 8 fields, found 7"));
  EXPECT_THAT(read_error("m2.txt", "1 0 0 0 0 0 0 1\n2 0 x 0 0 0 0 1\n"),
              HasSubstr("m2.txt:2: 'x' is not a finite number"));
  EXPECT_THAT(read_error("m3.txt", "1 0 0 0 0 0 0 1\n2 0 nan 0 0 0 0 1\n"),
              HasSubstr("m3.txt:2: 'nan' is not a finite number"));
  EXPECT_THAT(read_error("m4.txt", "1 0 0 0 0 0 0 0\n"), HasSubstr("m4.txt:1: zero-norm"));
  // Finite but absurd: lpvimo_eval printed inf / nan statistics (rc 0).
  EXPECT_THAT(read_error("m4b.txt", "1 0 0 0 0 0 0 1\n2 1e308 0 0 0 0 0 1\n"),
              HasSubstr("m4b.txt:2: position beyond 1e9 m"));
  EXPECT_THAT(read_error("m5.txt", "2 0 0 0 0 0 0 1\n# c\n1 0 0 0 0 0 0 1\n"),
              HasSubstr("m5.txt:3: stamp 1.000000000 s is not after the previous one"));
  EXPECT_THAT(read_error("m6.txt", "1s 0 0 0 0 0 0 1\n"),
              HasSubstr("m6.txt:1: '1s' is not a valid time stamp"));
  EXPECT_THAT(read_error("m7.txt", "# only a comment\n"), HasSubstr("m7.txt: no data lines"));
  EXPECT_THAT(read_error("m8.txt", "1 0 0 0 0 0 0 1\n", TrajectoryFormat::kKitti),
              HasSubstr("m8.txt:1: KITTI line needs 12 fields, found 8"));
  EXPECT_THAT(read_error("m9.csv", "1,2,3\n"), HasSubstr("m9.csv:1: ASL line needs at least 8"));
  EXPECT_THROW(read_trajectory(::testing::TempDir() + "does_not_exist.txt"), InputError);
}

PoseTrajectory sample_trajectory() {
  PoseTrajectory t;
  t.name = "sample";
  t.push_back(1403715273262142976,
              SE3(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())),
                  Eigen::Vector3d(0.1, -2.5, 1e-7)));
  t.push_back(1403715273262142977,
              SE3(Eigen::Quaterniond(Eigen::AngleAxisd(-2.9, Eigen::Vector3d::UnitZ())),
                  Eigen::Vector3d(1.0 / 3.0, 2.0, 3.0)));
  return t;
}

class WriteRead : public ::testing::TestWithParam<TrajectoryFormat> {};

TEST_P(WriteRead, RoundTripsPosesAndStamps) {
  const PoseTrajectory t = sample_trajectory();
  const std::string path = ::testing::TempDir() + "lpvimo_roundtrip_" + to_string(GetParam());
  write_trajectory(path, t, GetParam());
  const PoseTrajectory back = read_trajectory(path);  // format detected again
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_TRUE(back.position(i) == t.position(i)) << "positions round-trip exactly";
    EXPECT_LT((back.rotation(i) - t.rotation(i)).norm(), 1e-15);
  }
  if (GetParam() == TrajectoryFormat::kKitti) {
    EXPECT_FALSE(back.has_stamps());
    EXPECT_TRUE(back.T_w_b == t.T_w_b) << "KITTI writes the matrix itself";
  } else {
    EXPECT_EQ(back.t_ns, t.t_ns) << "stamps round-trip to the nanosecond";
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, WriteRead,
                         ::testing::Values(TrajectoryFormat::kTum, TrajectoryFormat::kKitti,
                                           TrajectoryFormat::kAsl),
                         [](const ::testing::TestParamInfo<TrajectoryFormat>& info) {
                           return to_string(info.param);
                         });

TEST(WriteTrajectory, RejectsMissingStampsAndAutoFormat) {
  PoseTrajectory t = sample_trajectory();
  t.t_ns.clear();
  EXPECT_THROW(write_trajectory(::testing::TempDir() + "x.txt", t, TrajectoryFormat::kTum),
               InputError);
  EXPECT_THROW(write_trajectory(::testing::TempDir() + "x.txt", t, TrajectoryFormat::kAuto),
               ConfigError);
}

}  // namespace
}  // namespace lpvimo
