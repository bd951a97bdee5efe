#include "lpvimo/io/dataset_writer.hpp"

#include <filesystem>
#include <iomanip>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/image_io.hpp"
#include "lpvimo/io/pcd_io.hpp"

namespace lpvimo {

namespace fs = std::filesystem;

DatasetWriter::DatasetWriter(const std::string& root, DatasetCalib calib)
    : root_(root), calib_(std::move(calib)) {
  std::error_code ec;
  fs::create_directories(root_, ec);
  if (ec) throw InputError(root_ + ": cannot create dataset folder: " + ec.message());
}

DatasetWriter::~DatasetWriter() {
  try {
    finish();
  } catch (...) {  // a destructor must not throw; finish() explicitly to see the error
  }
}

std::ofstream& DatasetWriter::csv(const std::string& sensor, const std::string& header) {
  auto it = files_.find(sensor);
  if (it != files_.end()) return *it->second;
  const fs::path dir = fs::path(root_) / sensor;
  fs::create_directories(dir);
  if (sensor == "lidar0" || sensor == "cam0") fs::create_directories(dir / "data");
  auto f = std::make_unique<std::ofstream>(dir / "data.csv");
  if (!*f) throw InputError((dir / "data.csv").string() + ": cannot write");
  *f << std::setprecision(10) << "#timestamp [ns]," << header << "\n";
  return *files_.emplace(sensor, std::move(f)).first->second;
}

void DatasetWriter::on_imu(const ImuSample& s) {
  std::ofstream& f = csv("imu0",
                         "w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
                         "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]");
  f << s.t_ns << ',' << s.gyro_radps.x() << ',' << s.gyro_radps.y() << ',' << s.gyro_radps.z()
    << ',' << s.acc_mps2.x() << ',' << s.acc_mps2.y() << ',' << s.acc_mps2.z() << '\n';
  ++counts_["imu0"];
}

void DatasetWriter::on_mag(const MagSample& s) {
  std::ofstream& f = csv("mag0", "m_x [uT],m_y [uT],m_z [uT]");
  f << s.t_ns << ',' << s.field_uT.x() << ',' << s.field_uT.y() << ',' << s.field_uT.z() << '\n';
  ++counts_["mag0"];
}

void DatasetWriter::on_flow(const FlowSample& s) {
  if (s.angular) {
    std::ofstream& f = csv("flow0", "flow_x [rad s^-1],flow_y [rad s^-1],quality");
    f << s.t_ns << ',' << s.flow_x_radps << ',' << s.flow_y_radps << ',' << s.quality << '\n';
  } else {
    std::ofstream& f = csv("flow0", "v_x [m s^-1],v_y [m s^-1],height [m],quality");
    f << s.t_ns << ',' << s.v_x_mps << ',' << s.v_y_mps << ',' << s.height_m << ',' << s.quality
      << '\n';
  }
  ++counts_["flow0"];
}

void DatasetWriter::on_range(const RangeSample& s) {
  csv("range0", "range [m]") << s.t_ns << ',' << s.range_m << '\n';
  ++counts_["range0"];
}

void DatasetWriter::on_lidar(const LidarScan& scan) {
  std::ofstream& f = csv("lidar0", "filename");
  const std::string name = std::to_string(scan.t_ns) + ".pcd";
  write_pcd((fs::path(root_) / "lidar0" / "data" / name).string(), scan);
  f << scan.t_ns << ',' << name << '\n';
  ++counts_["lidar0"];
}

void DatasetWriter::on_camera(const CameraFrame& frame) {
  std::ofstream& f = csv("cam0", "filename");
  const std::string name = std::to_string(frame.t_ns) + ".png";
  write_png((fs::path(root_) / "cam0" / "data" / name).string(), frame.image);
  f << frame.t_ns << ',' << name << '\n';
  ++counts_["cam0"];
}

void DatasetWriter::on_ground_truth(const GroundTruthSample& g) {
  std::ofstream& f =
      csv("state_groundtruth_estimate0",
          "p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],"
          "v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],b_w_RS_S_x [rad s^-1],"
          "b_w_RS_S_y [rad s^-1],b_w_RS_S_z [rad s^-1],b_a_RS_S_x [m s^-2],b_a_RS_S_y [m s^-2],"
          "b_a_RS_S_z [m s^-2]");
  const NavState& s = g.state;
  f << s.t_ns;
  for (int i = 0; i < 3; ++i) f << ',' << s.p_w_b[i];
  f << ',' << s.q_w_b.w() << ',' << s.q_w_b.x() << ',' << s.q_w_b.y() << ',' << s.q_w_b.z();
  for (const Eigen::Vector3d* v : {&s.v_w, &s.b_g, &s.b_a}) {
    for (int i = 0; i < 3; ++i) f << ',' << (*v)[i];
  }
  f << '\n';
  ++counts_["state_groundtruth_estimate0"];
}

void DatasetWriter::finish() {
  if (finished_) return;
  finished_ = true;
  for (auto& [name, file] : files_) {
    file->flush();
    if (!*file) throw InputError(root_ + "/" + name + "/data.csv: write failed");
  }
  std::ofstream calib(fs::path(root_) / "calib.yaml");
  calib << calib_.to_yaml();
  if (!calib) throw InputError(root_ + "/calib.yaml: cannot write");
}

}  // namespace lpvimo
