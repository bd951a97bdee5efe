#include "lpvimo/lidar/local_map.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "config_check.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {

LocalMapConfig LocalMapConfig::load(const ConfigReader& reader) {
  LocalMapConfig c;
  reader.get("max_keyframes", c.max_keyframes);
  reader.get("recent_keyframes", c.recent_keyframes);
  reader.get("max_stored_keyframes", c.max_stored_keyframes);
  reader.get("radius_m", c.radius_m);
  reader.get("edge_voxel_m", c.edge_voxel_m);
  reader.get("plane_voxel_m", c.plane_voxel_m);
  reader.get("keyframe_distance_m", c.keyframe_distance_m);
  reader.get("keyframe_angle_rad", c.keyframe_angle_rad);
  reader.get("grid_at_first_keyframe", c.grid_at_first_keyframe);
  if (reader.has("voxel_point")) {
    std::string name;
    reader.get("voxel_point", name);
    if (name == "centroid") {
      c.voxel_point = VoxelPoint::kCentroid;
    } else if (name == "nearest") {
      c.voxel_point = VoxelPoint::kNearestToCentroid;
    } else {
      throw ConfigError(reader.where("voxel_point") + ": unknown voxel point '" + name +
                        "' (expected centroid or nearest)");
    }
  }
  detail::validate_loaded(reader, c);
  return c;
}

void LocalMapConfig::validate() const {
  if (max_keyframes < 1) throw ConfigError("max_keyframes must be >= 1");
  if (recent_keyframes < 1) throw ConfigError("recent_keyframes must be >= 1");
  if (max_stored_keyframes < max_keyframes) {
    throw ConfigError("max_stored_keyframes must be >= max_keyframes");
  }
  if (!(radius_m > 0.0) || !(edge_voxel_m > 0.0) || !(plane_voxel_m > 0.0)) {
    throw ConfigError("radius_m, edge_voxel_m and plane_voxel_m must be > 0");
  }
  if (!(keyframe_distance_m >= 0.0) || !(keyframe_angle_rad >= 0.0)) {
    throw ConfigError("keyframe_distance_m and keyframe_angle_rad must be >= 0");
  }
}

LocalMap::LocalMap(const LocalMapConfig& config) : config_(config) { config_.validate(); }

bool LocalMap::is_new_keyframe(const SE3& T_m_l) const {
  if (keyframes_.empty()) return true;
  const SE3 delta = keyframes_.back().T_m_l.inverse() * T_m_l;
  return delta.translation().norm() >= config_.keyframe_distance_m ||
         quat_log(delta.quaternion()).norm() >= config_.keyframe_angle_rad;
}

void LocalMap::add_keyframe(const SE3& T_m_l, const ScanFeatures& features) {
  if (config_.grid_at_first_keyframe && keyframes_.empty() && forgotten_ == 0) {
    const Eigen::Matrix3d R = T_m_l.rotation();
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    T_m_grid_ =
        SE3(Eigen::Matrix3d(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())), T_m_l.translation());
  }
  keyframes_.push_back({T_m_l, features});
  while (static_cast<int>(keyframes_.size()) > config_.max_stored_keyframes) {
    keyframes_.pop_front();
    ++forgotten_;
  }
  rebuild();
}

std::size_t LocalMap::recent_count() const {
  return std::min<std::size_t>({keyframes_.size(), static_cast<std::size_t>(config_.max_keyframes),
                                static_cast<std::size_t>(config_.recent_keyframes)});
}

std::vector<std::size_t> LocalMap::select_keyframes() const {
  const Eigen::Vector3d p_newest = keyframes_.back().T_m_l.translation();
  const std::size_t n = keyframes_.size(), recent = recent_count();
  std::vector<double> distance(n);
  for (std::size_t i = 0; i < n; ++i) {
    distance[i] = (keyframes_[i].T_m_l.translation() - p_newest).norm();
  }
  const std::size_t max_map = static_cast<std::size_t>(config_.max_keyframes);
  std::vector<std::size_t> selected;
  for (std::size_t i = n - recent; i < n; ++i) {
    if (distance[i] <= config_.radius_m) selected.push_back(i);
  }
  // The older ones, nearest first (ties: the newer first), within the radius.
  std::vector<std::size_t> older;
  for (std::size_t i = 0; i < n - recent; ++i) {
    if (distance[i] <= config_.radius_m) older.push_back(i);
  }
  std::stable_sort(older.begin(), older.end(), [&](std::size_t a, std::size_t b) {
    return distance[a] < distance[b] || (distance[a] == distance[b] && a > b);
  });
  for (std::size_t i : older) {
    if (selected.size() >= max_map) break;
    selected.push_back(i);
  }
  return selected;
}

void LocalMap::rebuild() {
  const std::vector<std::size_t> selected = select_keyframes();
  const std::size_t first_recent = keyframes_.size() - recent_count();
  num_in_map_ = selected.size();
  revisited_ = 0;
  // The points are voxelized in the grid frame and returned to the map frame.
  const SE3 T_grid_m = T_m_grid_.inverse();
  PointCloud3f edges, planes;
  for (std::size_t i : selected) {
    revisited_ += i < first_recent;
    const Keyframe& kf = keyframes_[i];
    const SE3 T_grid_l = T_grid_m * kf.T_m_l;
    const Eigen::Matrix3f R = T_grid_l.rotation().cast<float>();
    const Eigen::Vector3f t = T_grid_l.translation().cast<float>();
    for (const Eigen::Vector3f& p : kf.features.edges) edges.push_back(R * p + t);
    for (const Eigen::Vector3f& p : kf.features.planes) planes.push_back(R * p + t);
  }
  edges_m_ = voxel_downsample(edges, config_.edge_voxel_m, config_.voxel_point);
  planes_m_ = voxel_downsample(planes, config_.plane_voxel_m, config_.voxel_point);
  if (config_.grid_at_first_keyframe) {  // otherwise the grid frame is the map frame
    const Eigen::Matrix3f R_m_grid = T_m_grid_.rotation().cast<float>();
    const Eigen::Vector3f t_m_grid = T_m_grid_.translation().cast<float>();
    for (PointCloud3f* cloud : {&edges_m_, &planes_m_}) {
      for (Eigen::Vector3f& p : *cloud) p = R_m_grid * p + t_m_grid;
    }
  }
  edge_tree_.build(edges_m_);
  plane_tree_.build(planes_m_);
}

}  // namespace lpvimo
