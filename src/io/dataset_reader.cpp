#include "lpvimo/io/dataset_reader.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "lpvimo/io/csv_table.hpp"
#include "lpvimo/io/image_io.hpp"
#include "lpvimo/io/pcd_io.hpp"

namespace lpvimo {

namespace fs = std::filesystem;

namespace {
bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// Fills `calib` from EuRoC per-sensor sensor.yaml files (only those present).
void load_euroc_calib(const fs::path& root, DatasetCalib& calib) {
  std::ostringstream yaml;
  yaml << "sensors:\n";
  bool any = false;
  for (const char* sensor : {"imu0", "cam0", "state_groundtruth_estimate0"}) {
    const fs::path p = root / sensor / "sensor.yaml";
    if (!fs::exists(p)) continue;
    any = true;
    std::ifstream in(p);
    std::ostringstream text;
    text << in.rdbuf();
    std::string body = text.str();
    // EuRoC's sensor.yaml starts with OpenCV's "%YAML:1.0", which is not a YAML 1.2 directive:
    // commented out, so that the lines keep their numbers.
    if (starts_with(body, "%YAML:")) body.insert(0, "#");
    // Parsed alone first, so that a syntax error or a duplicate key names this file and its
    // own line rather than a line of the text assembled below.
    (void)ConfigReader::from_string(body, p.string());
    // Indent the sensor file under "sensors: <name>:".
    yaml << "  " << sensor << ":\n";
    std::istringstream lines(body);
    std::string line;
    while (std::getline(lines, line)) yaml << "    " << line << "\n";
  }
  if (!any) {
    throw InputError(root.string() +
                     ": no calib.yaml and no EuRoC imu0/sensor.yaml or cam0/sensor.yaml: not a "
                     "dataset folder (docs/dataset-format.md)");
  }
  calib =
      DatasetCalib::load(ConfigReader::from_string(yaml.str(), (root / "*/sensor.yaml").string()));
}

// Ground truth given for a frame s other than the body: T_w_b = T_w_s · T_b_s⁻¹. A velocity
// and biases (the 17-column form) would need the rotation rate for the lever arm, so there
// the frame must be the body's.
void move_ground_truth_to_body(const SE3& T_b_s, const fs::path& file,
                               std::vector<GroundTruthSample>& samples) {
  if (T_b_s.matrix().isIdentity(1e-12)) return;
  const SE3 T_s_b = T_b_s.inverse();
  for (GroundTruthSample& g : samples) {
    if (g.has_velocity_biases) {
      throw InputError(file.string() +
                       ": a ground truth with velocity and biases must be of the body frame, "
                       "but its T_B_S is not the identity");
    }
    const SE3 T_w_b = SE3(g.state.q_w_b, g.state.p_w_b) * T_s_b;
    g.state.q_w_b = T_w_b.quaternion();
    g.state.p_w_b = T_w_b.translation();
  }
}

std::vector<ImuSample> read_imu(const fs::path& file) {
  const CsvTable t = CsvTable::read(file.string());
  t.require_cols({7});
  t.require_increasing_stamps();
  std::vector<ImuSample> out(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    out[r].t_ns = t.stamp(r);
    for (int i = 0; i < 3; ++i) {
      out[r].gyro_radps[i] = t.number(r, 1 + i);
      out[r].acc_mps2[i] = t.number(r, 4 + i);
    }
  }
  return out;
}

std::vector<GroundTruthSample> read_ground_truth(const fs::path& file) {
  const CsvTable t = CsvTable::read(file.string());
  t.require_cols({8, 17});
  t.require_increasing_stamps();
  require_wxyz_quaternion_columns(t.header(), 4, t.source());
  std::vector<GroundTruthSample> out(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    NavState& s = out[r].state;
    s.t_ns = t.stamp(r);
    s.p_w_b = Eigen::Vector3d(t.number(r, 1), t.number(r, 2), t.number(r, 3));
    Eigen::Quaterniond q(t.number(r, 4), t.number(r, 5), t.number(r, 6), t.number(r, 7));
    if (std::abs(q.norm() - 1.0) > 1e-2) {
      throw InputError(t.where(r) + ": quaternion norm " + message_number(q.norm()) + " is not 1");
    }
    s.q_w_b = q.normalized();
    out[r].has_velocity_biases = t.cols() == 17;
    if (t.cols() == 17) {
      for (int i = 0; i < 3; ++i) {
        s.v_w[i] = t.number(r, 8 + i);
        s.b_g[i] = t.number(r, 11 + i);  // EuRoC order: gyro bias, then accelerometer bias
        s.b_a[i] = t.number(r, 14 + i);
      }
    }
  }
  return out;
}

// A file list folder (lidar0/, cam0/): data.csv with "timestamp, filename", files in data/.
void read_file_list(const fs::path& dir, std::vector<TimeNs>& stamps,
                    std::vector<std::string>& files) {
  const CsvTable t = CsvTable::read((dir / "data.csv").string());
  t.require_cols({2});
  t.require_increasing_stamps();
  for (std::size_t r = 0; r < t.rows(); ++r) {
    stamps.push_back(t.stamp(r));
    files.push_back((dir / "data" / t.text(r, 1)).string());
  }
}
}  // namespace

DatasetReader::DatasetReader(const std::string& root) {
  fs::path base(root);
  if (!fs::is_directory(base)) throw InputError(root + ": dataset folder does not exist");
  fs::path sensors = fs::is_directory(base / "mav0") ? base / "mav0" : base;
  sensor_root_ = sensors.string();

  if (fs::exists(sensors / "calib.yaml")) {
    calib_ = DatasetCalib::load(ConfigReader::from_file((sensors / "calib.yaml").string()));
  } else if (fs::exists(base / "calib.yaml")) {
    calib_ = DatasetCalib::load(ConfigReader::from_file((base / "calib.yaml").string()));
  } else {
    load_euroc_calib(sensors, calib_);
  }

  if (fs::exists(sensors / "imu0/data.csv")) imu_ = read_imu(sensors / "imu0/data.csv");
  const fs::path gt = sensors / "state_groundtruth_estimate0/data.csv";
  if (fs::exists(gt)) {
    ground_truth_ = read_ground_truth(gt);
    if (calib_.ground_truth)
      move_ground_truth_to_body(calib_.ground_truth->T_b_s, gt, ground_truth_);
  }

  if (fs::exists(sensors / "mag0/data.csv")) {
    const CsvTable t = CsvTable::read((sensors / "mag0/data.csv").string());
    t.require_cols({4});
    t.require_increasing_stamps();
    for (std::size_t r = 0; r < t.rows(); ++r) {
      mag_.push_back({t.stamp(r), Eigen::Vector3d(t.number(r, 1), t.number(r, 2), t.number(r, 3))});
    }
  }
  if (fs::exists(sensors / "flow0/data.csv")) {
    const CsvTable t = CsvTable::read((sensors / "flow0/data.csv").string());
    t.require_cols({4, 5});
    t.require_increasing_stamps();
    const bool angular = t.cols() == 4;
    if (angular != starts_with(t.header()[1], "flow_x")) {
      throw InputError(t.source() + ": header '" + t.header()[1] +
                       "' does not match the column count (flow_x… has 4, v_x… has 5)");
    }
    // The kind is the data's; a calibration that names it must agree (its noise keys are the
    // ones of that kind).
    if (calib_.flow && calib_.flow->measurement_stated && calib_.flow->angular != angular) {
      throw InputError(t.source() + ": " + (angular ? "angular flow" : "velocity and height") +
                       ", but the calibration's flow0 measurement is " +
                       (calib_.flow->angular ? "angular" : "velocity_height"));
    }
    if (calib_.flow) calib_.flow->angular = angular;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      FlowSample f;
      f.t_ns = t.stamp(r);
      f.angular = angular;
      if (angular) {
        f.flow_x_radps = t.number(r, 1);
        f.flow_y_radps = t.number(r, 2);
      } else {
        f.v_x_mps = t.number(r, 1);
        f.v_y_mps = t.number(r, 2);
        f.height_m = t.number(r, 3);
      }
      // Checked as read: a cast of a value outside int's range is undefined.
      const double quality = t.number(r, t.cols() - 1);
      if (!(quality >= 0.0 && quality <= 255.0) || quality != std::floor(quality)) {
        throw InputError(t.where(r) + ": quality " + t.text(r, t.cols() - 1) +
                         " is not an integer in 0..255");
      }
      f.quality = static_cast<int>(quality);
      flow_.push_back(f);
    }
  }
  if (fs::exists(sensors / "range0/data.csv")) {
    const CsvTable t = CsvTable::read((sensors / "range0/data.csv").string());
    t.require_cols({2});
    t.require_increasing_stamps();
    for (std::size_t r = 0; r < t.rows(); ++r) range_.push_back({t.stamp(r), t.number(r, 1)});
  }
  if (fs::exists(sensors / "lidar0/data.csv"))
    read_file_list(sensors / "lidar0", lidar_stamps_, lidar_files_);
  if (fs::exists(sensors / "cam0/data.csv"))
    read_file_list(sensors / "cam0", camera_stamps_, camera_files_);
}

LidarScan DatasetReader::lidar(std::size_t i) const {
  return read_pcd(lidar_files_.at(i), lidar_stamps_.at(i));
}

CameraFrame DatasetReader::camera(std::size_t i) const {
  CameraFrame f;
  f.t_ns = camera_stamps_.at(i);
  // A frame of another size than the calibration's is refused before it is decoded (a small
  // file can claim a huge image).
  if (calib_.cam && calib_.cam->width > 0) {
    const auto size = png_size(camera_files_.at(i));
    if (size && (size->first != calib_.cam->width || size->second != calib_.cam->height)) {
      throw InputError(camera_files_[i] + ": " + std::to_string(size->first) + "x" +
                       std::to_string(size->second) + " pixels, the calibration's cam0 is " +
                       std::to_string(calib_.cam->width) + "x" +
                       std::to_string(calib_.cam->height));
    }
  }
  f.image = read_png(camera_files_.at(i));
  if (f.image.channels != 1)
    throw InputError(camera_files_[i] + ": camera frames must be 1-channel");
  return f;
}

namespace {

// Reads one listed file and hands it on; a file that cannot be read goes to on_unreadable (only
// the reading is guarded: an error of the consumer's own is not taken for one).
template <typename Read, typename Deliver>
void read_then(DatasetConsumer& consumer, const char* sensor, TimeNs t_ns, Read read,
               Deliver deliver) {
  decltype(read()) message;
  try {
    message = read();
  } catch (const InputError& e) {
    consumer.on_unreadable(sensor, t_ns, e.what());
    return;
  } catch (const std::exception& e) {  // a decoder's own (OpenCV, std::filesystem, bad_alloc)
    consumer.on_unreadable(
        sensor, t_ns,
        std::string(sensor) + " file at " + std::to_string(t_ns) + " ns: " + e.what());
    return;
  }
  deliver(message);
}

}  // namespace

void DatasetConsumer::on_unreadable(const std::string& /*sensor*/, TimeNs /*t_ns*/,
                                    const std::string& what) {
  throw InputError(what);
}

void DatasetReader::replay(DatasetConsumer& consumer) const {
  // (IMU-clock key, kind, index); kind order breaks ties.
  std::vector<std::tuple<TimeNs, int, std::size_t>> events;
  auto offset = [](const auto& c) { return c ? s_to_ns(c->base.time_offset_s) : TimeNs{0}; };
  for (std::size_t i = 0; i < imu_.size(); ++i) events.emplace_back(imu_[i].t_ns, 0, i);
  for (std::size_t i = 0; i < ground_truth_.size(); ++i)
    events.emplace_back(ground_truth_[i].state.t_ns, 1, i);
  for (std::size_t i = 0; i < mag_.size(); ++i)
    events.emplace_back(mag_[i].t_ns + offset(calib_.mag), 2, i);
  for (std::size_t i = 0; i < flow_.size(); ++i)
    events.emplace_back(flow_[i].t_ns + offset(calib_.flow), 3, i);
  for (std::size_t i = 0; i < range_.size(); ++i)
    events.emplace_back(range_[i].t_ns + offset(calib_.range), 4, i);
  const TimeNs sweep_ns = calib_.lidar && calib_.lidar->base.rate_hz > 0
                              ? s_to_ns(1.0 / calib_.lidar->base.rate_hz)
                              : 0;
  for (std::size_t i = 0; i < lidar_stamps_.size(); ++i) {
    events.emplace_back(lidar_stamps_[i] + offset(calib_.lidar) + sweep_ns, 5, i);
  }
  for (std::size_t i = 0; i < camera_stamps_.size(); ++i)
    events.emplace_back(camera_stamps_[i] + offset(calib_.cam), 6, i);
  std::stable_sort(events.begin(), events.end());
  for (const auto& [t, kind, i] : events) {
    (void)t;
    switch (kind) {
      case 0:
        consumer.on_imu(imu_[i]);
        break;
      case 1:
        consumer.on_ground_truth(ground_truth_[i]);
        break;
      case 2:
        consumer.on_mag(mag_[i]);
        break;
      case 3:
        consumer.on_flow(flow_[i]);
        break;
      case 4:
        consumer.on_range(range_[i]);
        break;
      case 5:
        read_then(
            consumer, "lidar", lidar_stamps_[i], [&] { return lidar(i); },
            [&](const LidarScan& scan) { consumer.on_lidar(scan); });
        break;
      default:
        read_then(
            consumer, "camera", camera_stamps_[i], [&] { return camera(i); },
            [&](const CameraFrame& frame) { consumer.on_camera(frame); });
        break;
    }
  }
}

}  // namespace lpvimo
