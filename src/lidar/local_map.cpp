#include "lpvimo/lidar/local_map.hpp"

#include "config_check.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {

LocalMapConfig LocalMapConfig::load(const ConfigReader& reader) {
  LocalMapConfig c;
  reader.get("max_keyframes", c.max_keyframes);
  reader.get("radius_m", c.radius_m);
  reader.get("edge_voxel_m", c.edge_voxel_m);
  reader.get("plane_voxel_m", c.plane_voxel_m);
  reader.get("keyframe_distance_m", c.keyframe_distance_m);
  reader.get("keyframe_angle_rad", c.keyframe_angle_rad);
  detail::validate_loaded(reader, c);
  return c;
}

void LocalMapConfig::validate() const {
  if (max_keyframes < 1) throw ConfigError("max_keyframes must be >= 1");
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
  keyframes_.push_back({T_m_l, features});
  // Bounds: the newest keyframe always stays; distant and surplus old ones are forgotten.
  const Eigen::Vector3d p_newest = T_m_l.translation();
  std::deque<Keyframe> kept;
  for (Keyframe& kf : keyframes_) {
    if ((kf.T_m_l.translation() - p_newest).norm() <= config_.radius_m) {
      kept.push_back(std::move(kf));
    } else {
      ++forgotten_;
    }
  }
  while (static_cast<int>(kept.size()) > config_.max_keyframes) {
    kept.pop_front();
    ++forgotten_;
  }
  keyframes_ = std::move(kept);
  rebuild();
}

void LocalMap::rebuild() {
  PointCloud3f edges, planes;
  for (const Keyframe& kf : keyframes_) {
    const Eigen::Matrix3f R = kf.T_m_l.rotation().cast<float>();
    const Eigen::Vector3f t = kf.T_m_l.translation().cast<float>();
    for (const Eigen::Vector3f& p : kf.features.edges) edges.push_back(R * p + t);
    for (const Eigen::Vector3f& p : kf.features.planes) planes.push_back(R * p + t);
  }
  edges_m_ = voxel_downsample(edges, config_.edge_voxel_m);
  planes_m_ = voxel_downsample(planes, config_.plane_voxel_m);
  edge_tree_.build(edges_m_);
  plane_tree_.build(planes_m_);
}

}  // namespace lpvimo
