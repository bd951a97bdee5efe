#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <utility>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "lpvimo/io/csv_table.hpp"
#include "lpvimo/io/dataset_reader.hpp"
#include "lpvimo/io/dataset_writer.hpp"
#include "lpvimo/io/image_io.hpp"
#include "lpvimo/io/pcd_io.hpp"
#include "test_data.hpp"

namespace lpvimo {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("lpvimo_dataset_test_" + name);
  fs::remove_all(p);
  return p;
}

TEST(CsvTable, ErrorsNameFileAndLine) {
  EXPECT_THROW(CsvTable::parse("1,2\n", "a.csv"), InputError);  // no header
  try {
    CsvTable::parse("#t,x\n1,2\n2,3,4\n", "b.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.csv:3"), std::string::npos) << e.what();
  }
  const CsvTable t = CsvTable::parse("#timestamp [ns],x [m]\n10,1.5\n20,nan\n", "c.csv");
  EXPECT_EQ(t.stamp(0), 10);
  EXPECT_DOUBLE_EQ(t.number(0, 1), 1.5);
  try {
    t.number(1, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.csv:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CsvTable::parse("#t\n5\n5\n", "d.csv").require_increasing_stamps(), InputError);
  EXPECT_THROW(CsvTable::parse("#t\n1.5\n", "e.csv").stamp(0), InputError);
  // A commented-out row used to be skipped without a word.
  try {
    CsvTable::parse("#t,x\n1,2\n#2,3\n3,4\n", "f.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("f.csv:3"), std::string::npos) << e.what();
  }
}

// An extrinsic that is not a rigid transform (a column-major matrix, garbage) used to be
// orthonormalized into a plausible rotation; a resolution out of int range and a rate of 1e-300
// Hz (whose sweep length overflows the stamps) were cast without a check.
TEST(Dataset, CalibRejectsNonRigidExtrinsicsAndOutOfRangeValues) {
  const auto mag0 = [](const std::string& lines) {
    return DatasetCalib::load(ConfigReader::from_string(
        "format: lpvimo-dataset-1\nsensors:\n  mag0:\n" + lines, "calib.yaml"));
  };
  try {
    mag0("    T_B_S: [1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0.1, 0.2, 0.3, 1]\n");
    FAIL() << "a column-major matrix was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.mag0.T_B_S"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mag0("    T_B_S: [2, 0, 0, 0,  0, -3, 0, 0,  0, 0, 0.001, 0,  0, 0, 0, 1]\n"),
               ConfigError);
  EXPECT_THROW(mag0("    T_B_S: [1, 0, 0, 0,  0, 1, 0, 0,  0, 0, -1, 0,  0, 0, 0, 1]\n"),
               ConfigError);  // a reflection
  EXPECT_NO_THROW(mag0("    T_B_S: [0, -1, 0, 0.1,  1, 0, 0, 0.2,  0, 0, 1, 0.3,  0, 0, 0, 1]\n"));
  EXPECT_THROW(mag0("    rate_hz: 1e-300\n"), ConfigError);
  EXPECT_THROW(mag0("    time_offset_s: 1e12\n"), ConfigError);
  EXPECT_THROW(DatasetCalib::load(ConfigReader::from_string(
                   "format: lpvimo-dataset-1\nsensors:\n  cam0:\n    resolution: [752.9, 1e12]\n",
                   "calib.yaml")),
               ConfigError);
}

TEST(Pcd, RoundTripKeepsEveryField) {
  const fs::path dir = temp_dir("pcd");
  fs::create_directories(dir);
  LidarScan scan;
  scan.t_ns = 42;
  for (int i = 0; i < 100; ++i) {
    scan.points.push_back({0.1f * i, -0.2f * i, 0.3f, static_cast<float>(i),
                           static_cast<std::uint16_t>(i % 16), 0.001f * i});
  }
  write_pcd((dir / "s.pcd").string(), scan);
  const LidarScan back = read_pcd((dir / "s.pcd").string(), 42);
  ASSERT_EQ(back.points.size(), scan.points.size());
  EXPECT_TRUE(back.has_ring && back.has_time);
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    EXPECT_EQ(back.points[i].x, scan.points[i].x);
    EXPECT_EQ(back.points[i].ring, scan.points[i].ring);
    EXPECT_EQ(back.points[i].time, scan.points[i].time);
  }
  // Truncated data is an error, not a short scan.
  fs::resize_file(dir / "s.pcd", fs::file_size(dir / "s.pcd") - 10);
  EXPECT_THROW(read_pcd((dir / "s.pcd").string(), 42), InputError);
}

// Records the order of callbacks.
struct Recorder : DatasetConsumer {
  std::string order;
  std::vector<TimeNs> stamps;
  void on_imu(const ImuSample& s) override {
    order += 'i';
    stamps.push_back(s.t_ns);
  }
  void on_mag(const MagSample& s) override {
    order += 'm';
    stamps.push_back(s.t_ns);
  }
  void on_flow(const FlowSample& s) override {
    order += 'f';
    stamps.push_back(s.t_ns);
  }
  void on_lidar(const LidarScan& s) override {
    order += 'l';
    stamps.push_back(s.t_ns);
  }
  void on_camera(const CameraFrame& s) override {
    order += 'c';
    stamps.push_back(s.t_ns);
  }
  void on_ground_truth(const GroundTruthSample& s) override {
    order += 'g';
    stamps.push_back(s.state.t_ns);
  }
};

TEST(Dataset, WriterAndReaderRoundTrip) {
  const fs::path dir = temp_dir("roundtrip");
  DatasetCalib calib;
  calib.imu = ImuCalib{};
  calib.imu->base.rate_hz = 200;
  calib.imu->gyroscope_noise_density = 1e-4;
  calib.lidar = LidarCalib{};
  calib.lidar->base.rate_hz = 10;
  calib.lidar->base.time_offset_s = 0.002;
  calib.lidar->base.T_b_s =
      SE3(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())),
          Eigen::Vector3d(0.1, 0.0, 0.2));
  calib.cam = CameraCalib{};
  calib.cam->width = 8;
  calib.cam->height = 4;
  calib.cam->polarization_mosaic = true;
  calib.mag = MagCalib{};
  calib.mag->soft_iron(0, 1) = 0.05;
  calib.flow = FlowCalib{};
  {
    DatasetWriter w(dir.string(), calib);
    for (int k = 0; k < 40; ++k) {
      ImuSample s;
      s.t_ns = k * 5'000'000;
      s.acc_mps2 = Eigen::Vector3d(0.1 * k, 0, 9.81);
      w.on_imu(s);
      if (k % 4 == 0) {
        GroundTruthSample g;
        g.state.t_ns = s.t_ns;
        g.state.p_w_b = Eigen::Vector3d(k, 2, 3);
        g.state.b_a = Eigen::Vector3d(0.01, 0.02, 0.03);
        w.on_ground_truth(g);
        w.on_mag({s.t_ns + 1, Eigen::Vector3d(20, 1, -40)});
        FlowSample f;
        f.t_ns = s.t_ns + 2;
        f.v_x_mps = 0.5;
        f.height_m = 0.3;
        f.quality = 200;
        w.on_flow(f);
      }
    }
    LidarScan scan;
    scan.t_ns = 50'000'000;
    scan.points.push_back({1, 2, 3, 4, 5, 0.05f});
    w.on_lidar(scan);
    CameraFrame frame;
    frame.t_ns = 60'000'000;
    frame.image = ImageU8(8, 4, 1, 77);
    w.on_camera(frame);
    w.finish();
  }
  const DatasetReader r(dir.string());
  ASSERT_EQ(r.imu().size(), 40u);
  EXPECT_DOUBLE_EQ(r.imu()[3].acc_mps2.x(), 0.3);
  ASSERT_EQ(r.ground_truth().size(), 10u);
  EXPECT_TRUE(r.ground_truth()[1].has_velocity_biases);
  EXPECT_DOUBLE_EQ(r.ground_truth()[1].state.p_w_b.x(), 4.0);
  EXPECT_DOUBLE_EQ(r.ground_truth()[1].state.b_a.z(), 0.03);
  ASSERT_EQ(r.flow().size(), 10u);
  EXPECT_FALSE(r.flow()[0].angular);
  EXPECT_EQ(r.flow()[0].quality, 200);
  EXPECT_EQ(r.mag().size(), 10u);
  ASSERT_TRUE(r.calib().lidar && r.calib().cam && r.calib().mag && r.calib().imu);
  EXPECT_DOUBLE_EQ(r.calib().lidar->base.time_offset_s, 0.002);
  EXPECT_TRUE(
      r.calib().lidar->base.T_b_s.matrix().isApprox(calib.lidar->base.T_b_s.matrix(), 1e-9));
  EXPECT_DOUBLE_EQ(r.calib().mag->soft_iron(0, 1), 0.05);
  EXPECT_DOUBLE_EQ(r.calib().imu->gyroscope_noise_density, 1e-4);
  EXPECT_TRUE(r.calib().cam->polarization_mosaic);
  EXPECT_EQ(r.camera(0).image.at(3, 2), 77);
  EXPECT_EQ(r.lidar(0).points.at(0).ring, 5);

  Recorder rec;
  r.replay(rec);
  EXPECT_EQ(rec.order.size(), 40u + 10 + 10 + 10 + 1 + 1);
  // The scan (stamp 50 ms, offset 2 ms) arrives at its sweep end, 152 ms, after the IMU at 150 ms.
  const auto l = rec.order.find('l');
  ASSERT_NE(l, std::string::npos);
  EXPECT_EQ(rec.order[l - 1], 'i');
  EXPECT_EQ(rec.stamps[l - 1], 150'000'000);
}

// Each flow mode writes the noise that applies to it, and reads it back.
TEST(Dataset, FlowCalibKeepsTheNoiseOfItsMode) {
  for (const bool angular : {true, false}) {
    DatasetCalib calib;
    calib.flow = FlowCalib{};
    calib.flow->angular = angular;
    calib.flow->angular_noise_radps = 0.07;
    calib.flow->velocity_noise_mps = 0.03;
    calib.flow->height_noise_m = 0.01;
    const std::string yaml = calib.to_yaml();
    const DatasetCalib back = DatasetCalib::load(ConfigReader::from_string(yaml, "calib"));
    ASSERT_TRUE(back.flow);
    EXPECT_EQ(back.flow->angular, angular);
    EXPECT_DOUBLE_EQ(back.flow->angular_noise_radps, angular ? 0.07 : 0.0) << yaml;
    EXPECT_DOUBLE_EQ(back.flow->velocity_noise_mps, angular ? 0.0 : 0.03) << yaml;
    EXPECT_DOUBLE_EQ(back.flow->height_noise_m, angular ? 0.0 : 0.01) << yaml;
  }
}

// The front end models radial-tangential distortion only; another model must not be undistorted
// with its equations, and a malformed intrinsics list must not leave zeros behind.
TEST(Dataset, CameraCalibRejectsAnUnsupportedDistortionModel) {
  const auto cam0 = [](const std::string& lines) {
    return DatasetCalib::load(ConfigReader::from_string(
        "format: lpvimo-dataset-1\nsensors:\n  cam0:\n    resolution: [8, 4]\n" + lines, "x"));
  };
  const std::string coeffs = "    distortion_coefficients: [-0.3, 0.1, 0, 0]\n";
  EXPECT_THROW(cam0("    distortion_model: equidistant\n" + coeffs), ConfigError);
  EXPECT_EQ(cam0("    distortion_model: radtan\n" + coeffs).cam->distortion_model,
            "radial-tangential");
  EXPECT_EQ(cam0("    distortion_model: none\n").cam->distortion_model, "none");
  EXPECT_THROW(cam0("    intrinsics: [400, 400, 4]\n"), ConfigError);
  EXPECT_THROW(DatasetCalib::load(ConfigReader::from_string(
                   "format: lpvimo-dataset-1\nsensors:\n  cam0:\n    resolution: [8]\n", "x")),
               ConfigError);
}

// A listed scan or image that cannot be read goes to on_unreadable; by default that stops the
// replay with the reader's error, a consumer that overrides it gets every other message.
TEST(Dataset, AnUnreadableFileIsReportedAndTheReplayGoesOn) {
  const fs::path dir = temp_dir("unreadable");
  DatasetCalib calib;
  calib.imu = ImuCalib{};
  calib.lidar = LidarCalib{};
  calib.lidar->base.rate_hz = 10;
  {
    DatasetWriter w(dir.string(), calib);
    for (int k = 0; k < 40; ++k) {
      ImuSample s;
      s.t_ns = k * 5'000'000;
      w.on_imu(s);
    }
    for (int k = 0; k < 2; ++k) {
      LidarScan scan;
      scan.t_ns = 10'000'000 + k * 100'000'000;
      scan.points.push_back({1, 2, 3, 4, 5, 0.05f});
      w.on_lidar(scan);
    }
    w.finish();
  }
  fs::remove(dir / "lidar0" / "data" / "10000000.pcd");
  const DatasetReader r(dir.string());
  Recorder plain;
  EXPECT_THROW(r.replay(plain), InputError);
  struct Tolerant : Recorder {
    std::vector<std::string> lost;
    void on_unreadable(const std::string& sensor, TimeNs t_ns, const std::string& what) override {
      lost.push_back(sensor + " " + std::to_string(t_ns) + " " + what);
    }
  } tolerant;
  r.replay(tolerant);
  ASSERT_EQ(tolerant.lost.size(), 1u);
  EXPECT_NE(tolerant.lost[0].find("lidar 10000000"), std::string::npos) << tolerant.lost[0];
  EXPECT_NE(tolerant.lost[0].find("10000000.pcd"), std::string::npos) << tolerant.lost[0];
  EXPECT_EQ(std::count(tolerant.order.begin(), tolerant.order.end(), 'l'), 1);
  EXPECT_EQ(std::count(tolerant.order.begin(), tolerant.order.end(), 'i'), 40);
}

// The flow's quality is an integer in 0..255; anything else is named, not cast.
TEST(Dataset, AFlowQualityOutsideItsRangeIsAnError) {
  const fs::path dir = temp_dir("flow_quality");
  DatasetCalib calib;
  calib.imu = ImuCalib{};
  calib.flow = FlowCalib{};
  {
    DatasetWriter w(dir.string(), calib);
    FlowSample f;
    f.t_ns = 10;
    f.quality = 200;
    w.on_flow(f);
    w.finish();
  }
  const fs::path csv = dir / "flow0" / "data.csv";
  std::string good;
  {
    std::ifstream in(csv);
    good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_NE(good.find(",200"), std::string::npos) << good;
  EXPECT_NO_THROW(DatasetReader(dir.string()));
  for (const std::string quality : {"4294967396", "254.9", "-1", "nan"}) {
    std::string bad = good;
    bad.replace(bad.rfind(",200"), 4, "," + quality);
    std::ofstream(csv) << bad;
    try {
      const DatasetReader r(dir.string());
      ADD_FAILURE() << "quality " << quality << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(quality), std::string::npos) << e.what();
    }
  }
}

// The body frame is the IMU's and its clock the reference: an imu0 extrinsic or offset, or a
// ground-truth offset, used to be read and then ignored. A strict file's block under the wrong
// sensor name (its `type` says so) used to be read as that sensor.
TEST(Dataset, CalibRefusesWhatWouldBeIgnored) {
  const auto load = [](const std::string& sensors) {
    return DatasetCalib::load(
        ConfigReader::from_string("format: lpvimo-dataset-1\nsensors:\n" + sensors, "calib.yaml"));
  };
  const auto error = [&](const std::string& sensors) {
    try {
      load(sensors);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("  imu0:\n    time_offset_s: 0.01\n").find("sensors.imu0.time_offset_s"),
            std::string::npos);
  EXPECT_NE(error("  imu0:\n    T_B_S: [0, -1, 0, 0,  1, 0, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]\n")
                .find("sensors.imu0.T_B_S"),
            std::string::npos);
  EXPECT_NE(error("  state_groundtruth_estimate0:\n    time_offset_s: -0.2\n")
                .find("state_groundtruth_estimate0.time_offset_s"),
            std::string::npos);
  EXPECT_NE(error("  mag0:\n    type: optical_flow\n").find("sensors.mag0.type"),
            std::string::npos);
  EXPECT_NO_THROW(
      load("  imu0:\n    type: imu\n    time_offset_s: 0\n"
           "    T_B_S: [1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]\n"
           "  mag0:\n    type: magnetometer\n    time_offset_s: 0.01\n"));
  // A lenient (Crazyflie-style) file names its types freely.
  EXPECT_NO_THROW(DatasetCalib::load(ConfigReader::from_string(
      "sensors:\n  state_groundtruth_estimate0:\n    type: pose_groundtruth\n", "calib.yaml")));
}

// Stated noises, geometry and angles must be usable: a negative noise was used as given, a
// 1e308 one overflowed the covariances, a declination of 1e20 deg flipped the heading, a
// polarizer angle of 1e308 was cast to int (undefined behaviour).
TEST(Dataset, CalibValuesOutsideTheirRangeAreConfigErrors) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"  imu0:\n    gyroscope_noise_density: 1e308\n", "imu0.gyroscope_noise_density"},
      {"  imu0:\n    accelerometer_random_walk: -1\n", "imu0.accelerometer_random_walk"},
      {"  flow0:\n    velocity_noise_mps: -1\n", "flow0.velocity_noise_mps"},
      {"  mag0:\n    declination_deg: 1e20\n", "mag0.declination_deg"},
      {"  mag0:\n    inclination_deg: 1000\n", "mag0.inclination_deg"},
      {"  mag0:\n    field_uT: 1e308\n", "mag0.field_uT"},
      {"  mag0:\n    noise_uT: -2\n", "mag0.noise_uT"},
      {"  lidar0:\n    rings: -3\n", "lidar0.rings"},
      {"  range0:\n    noise_m: -1\n", "range0.noise_m"},
      {"  cam0:\n    polarizer_pattern_deg: [1e308, 45, 135, 0]\n", "polarizer_pattern_deg"},
      {"  cam0:\n    polarizer_pattern_deg: [90.7, 45, 135, 0]\n", "polarizer_pattern_deg"},
  };
  for (const auto& [sensors, named] : cases) {
    try {
      DatasetCalib::load(ConfigReader::from_string("format: lpvimo-dataset-1\nsensors:\n" + sensors,
                                                   "calib.yaml"));
      ADD_FAILURE() << sensors << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << e.what();
    }
  }
}

// A 1 MB PNG can claim 32767×32767 pixels (1 GB decoded): refused from its header. A frame of
// another size than the calibration's is refused by the reader before decoding.
TEST(Dataset, AnOversizedPngIsRefusedBeforeDecoding) {
  const fs::path dir = temp_dir("png_bomb");
  fs::create_directories(dir);
  const fs::path png = dir / "small.png";
  ImageU8 img(6, 4, 1);
  write_png(png.string(), img);
  ASSERT_EQ(png_size(png.string()), (std::pair<int, int>{6, 4}));
  EXPECT_NO_THROW(refuse_oversized_png(png.string(), 24));
  EXPECT_THROW(refuse_oversized_png(png.string(), 23), InputError);
  // The same file with the header's width and height patched to 32767 (the decoder would
  // first fail the header's CRC; the size check never lets it start).
  std::string bytes;
  {
    std::ifstream in(png, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (const int at : {18, 22}) {
    bytes[at] = 0x7f;
    bytes[at + 1] = static_cast<char>(0xff);
  }
  std::ofstream(dir / "bomb.png", std::ios::binary) << bytes;
  try {
    read_png((dir / "bomb.png").string());
    FAIL() << "decoded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("refused before decoding"), std::string::npos) << e.what();
  }
  EXPECT_EQ(png_size((dir / "calib.yaml").string()), std::nullopt);  // no such file
}

// Notes with quotes, a backslash or a line break used to be written unescaped: the file did
// not read back (or read back as something else). So did a calibration without sensors.
TEST(Dataset, CalibNotesReadBackUnchanged) {
  DatasetCalib calib;
  calib.notes = "scene \"d\", C:\\runs\nline two\ttab";
  const DatasetCalib back =
      DatasetCalib::load(ConfigReader::from_string(calib.to_yaml(), "calib.yaml"));
  EXPECT_EQ(back.notes, calib.notes);
}

// A CSV number is a decimal: strtod also took hex (0x14 = 20) and leading blanks.
TEST(CsvTable, NumbersAreDecimal) {
  const CsvTable t = CsvTable::parse("#t,x\n1,0x14\n2,+2.5e-1\n3,1e400\n4,-0\n", "n.csv");
  EXPECT_THROW(t.number(0, 1), InputError);
  EXPECT_DOUBLE_EQ(t.number(1, 1), 0.25);
  EXPECT_THROW(t.number(2, 1), InputError);
  EXPECT_EQ(t.number(3, 1), 0.0);
  EXPECT_FALSE(parse_finite_decimal(" 1"));
  EXPECT_FALSE(parse_finite_decimal("inf"));
  EXPECT_FALSE(parse_finite_decimal("1.5abc"));
  EXPECT_FALSE(parse_finite_decimal("+-5"));
  EXPECT_FALSE(parse_decimal("+-nan"));
  EXPECT_EQ(parse_decimal("+2"), 2.0);
  EXPECT_EQ(parse_finite_decimal("-1.5"), -1.5);
}

// A folder without any calibration used to fail with "*/sensor.yaml: key 'sensors' must be a
// mapping", naming a file that does not exist.
TEST(Dataset, AFolderWithoutCalibrationSaysSo) {
  const fs::path dir = temp_dir("nocalib");
  fs::create_directories(dir / "imu0");
  std::ofstream(dir / "imu0" / "data.csv") << "#timestamp [ns],a,b,c,d,e,f\n1,0,0,0,0,0,9.8\n";
  try {
    const DatasetReader r(dir.string());
    FAIL() << "read without a calibration";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no calib.yaml"), std::string::npos) << e.what();
  }
}

// A broken EuRoC sensor.yaml used to be reported as "*/sensor.yaml" with a line number in the
// text assembled from all of them. The file and its own line are named.
TEST(Dataset, ABrokenEuRoCSensorFileIsNamedWithItsLine) {
  const fs::path dir = temp_dir("euroc_broken");
  fs::create_directories(dir / "imu0");
  fs::create_directories(dir / "cam0");
  std::ofstream(dir / "imu0" / "sensor.yaml") << "%YAML:1.0\nsensor_type: imu\nrate_hz: 200\n";
  std::ofstream(dir / "cam0" / "sensor.yaml")
      << "%YAML:1.0\nsensor_type: camera\nrate_hz: 20\nrate_hz: 30\n";
  std::ofstream(dir / "imu0" / "data.csv") << "#timestamp [ns],a,b,c,d,e,f\n1,0,0,0,0,0,9.8\n";
  try {
    const DatasetReader r(dir.string());
    FAIL() << "read a broken cam0/sensor.yaml";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((dir / "cam0" / "sensor.yaml").string()), std::string::npos) << what;
    EXPECT_NE(what.find("'rate_hz' (line 4)"), std::string::npos) << what;
  }
}

// The ground truth of a frame other than the body (a mocap marker body, T_B_S) is moved to the
// body: T_w_b = T_w_s · T_b_s⁻¹. It used to be read as the body's pose.
TEST(Dataset, GroundTruthOfAnotherFrameIsMovedToTheBody) {
  const fs::path dir = temp_dir("gt_frame");
  fs::create_directories(dir / "state_groundtruth_estimate0");
  // Marker frame s: 0.1 m along body x, turned 90° about z.
  std::ofstream(dir / "calib.yaml")
      << "format: lpvimo-dataset-1\nsensors:\n  imu0:\n    rate_hz: 200\n"
         "  state_groundtruth_estimate0:\n"
         "    T_B_S: [0, -1, 0, 0.1,  1, 0, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]\n";
  // The marker at (1, 2, 3), its axes turned 90° about z in the world.
  const double c = std::sqrt(0.5);
  std::ofstream(dir / "state_groundtruth_estimate0" / "data.csv")
      << "#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z\n5,1,2,3," << c << ",0,0," << c << "\n";
  const DatasetReader r(dir.string());
  ASSERT_EQ(r.ground_truth().size(), 1u);
  const NavState& s = r.ground_truth()[0].state;
  // R_w_b = R_w_s R_s_b = Rz(90°) Rz(-90°) = I; p_w_b = p_w_s − R_w_b t_b_s = (0.9, 2, 3).
  EXPECT_LT((s.p_w_b - Eigen::Vector3d(0.9, 2, 3)).norm(), 1e-9) << s.p_w_b.transpose();
  EXPECT_LT(s.q_w_b.angularDistance(Eigen::Quaterniond::Identity()), 1e-9);

  // With a velocity and biases (17 columns) the frame must be the body's.
  std::ofstream(dir / "state_groundtruth_estimate0" / "data.csv")
      << "#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z,v_x,v_y,v_z,a,b,c,d,e,f\n"
         "5,1,2,3,1,0,0,0,0,0,0,0,0,0,0,0,0\n";
  EXPECT_THROW(DatasetReader{dir.string()}, InputError);
}

// The flow kind is the data's: a calibration that names the other one is an error (its noise
// keys would be the wrong ones); one that names none takes the CSV's.
TEST(Dataset, FlowKindOfCalibrationAndDataAgree) {
  const fs::path dir = temp_dir("flow_kind");
  fs::create_directories(dir / "flow0");
  std::ofstream(dir / "flow0" / "data.csv")
      << "#timestamp [ns],flow_x [rad/s],flow_y [rad/s],quality\n5,0.1,0.2,200\n";
  const auto write_calib = [&](const std::string& flow0) {
    std::ofstream(dir / "calib.yaml") << "format: lpvimo-dataset-1\nsensors:\n  imu0:\n"
                                         "    rate_hz: 200\n  flow0:\n"
                                      << flow0;
  };
  write_calib("    measurement: velocity_height\n");
  try {
    const DatasetReader r(dir.string());
    FAIL() << "angular flow read under a velocity_height calibration";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("flow0/data.csv"), std::string::npos) << e.what();
  }
  write_calib("    rate_hz: 100\n");
  const DatasetReader r(dir.string());
  ASSERT_TRUE(r.calib().flow);
  EXPECT_TRUE(r.calib().flow->angular);
}

TEST(Dataset, StrictCalibRejectsUnknownKeys) {
  EXPECT_THROW(
      DatasetCalib::load(ConfigReader::from_string(
          "format: lpvimo-dataset-1\nsensors:\n  imu0:\n    rate_hz: 200\n    typo: 1\n", "x")),
      ConfigError);
}

TEST(Dataset, ReadsRealEuRoC) {
  LPVIMO_REQUIRE_DATA(root, "euroc_v101");
  const DatasetReader r(root);
  EXPECT_GT(r.imu().size(), 29000u);
  EXPECT_EQ(r.camera_stamps().size(), 95u);
  ASSERT_FALSE(r.ground_truth().empty());
  EXPECT_TRUE(r.ground_truth()[0].has_velocity_biases);
  EXPECT_NEAR(r.ground_truth()[0].state.b_g.z(), 0.0770299, 1e-9);
  EXPECT_NEAR(r.ground_truth()[0].state.b_a.x(), -0.0180115, 1e-9);
  ASSERT_TRUE(r.calib().cam && r.calib().imu);
  EXPECT_EQ(r.calib().cam->width, 752);
  EXPECT_DOUBLE_EQ(r.calib().cam->intrinsics[0], 458.654);
  EXPECT_NEAR(r.calib().cam->base.T_b_s.translation().x(), -0.0216401454975, 1e-12);
  EXPECT_DOUBLE_EQ(r.calib().imu->accelerometer_random_walk, 3.0e-3);
  const CameraFrame f = r.camera(0);
  EXPECT_EQ(f.image.width, 752);
  EXPECT_EQ(f.image.height, 480);
}

TEST(Dataset, ReadsRealCrazyflie) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj1");
  const DatasetReader r(root);
  EXPECT_EQ(r.imu().size(), 43380u);
  EXPECT_EQ(r.flow().size(), 3474u);
  EXPECT_EQ(r.range().size(), 1059u);
  EXPECT_EQ(r.ground_truth().size(), 12552u);
  EXPECT_TRUE(r.flow()[0].angular);
  EXPECT_FALSE(r.ground_truth()[0].has_velocity_biases);
  ASSERT_TRUE(r.calib().range && r.calib().flow);
  EXPECT_DOUBLE_EQ(r.calib().range->direction_s.z(), -1.0);
  EXPECT_NEAR(r.calib().imu->base.rate_hz, 954.7, 1e-9);
}

}  // namespace
}  // namespace lpvimo
