#include "lpvimo/lidar/feature_extractor.hpp"

#include <algorithm>
#include <cmath>

#include "config_check.hpp"

namespace lpvimo {

FeatureConfig FeatureConfig::load(const ConfigReader& reader) {
  FeatureConfig c;
  reader.get("half_window", c.half_window);
  reader.get("sectors", c.sectors);
  reader.get("max_edges_per_sector", c.max_edges_per_sector);
  reader.get("edge_threshold", c.edge_threshold);
  reader.get("plane_threshold", c.plane_threshold);
  reader.get("occlusion_gap_m", c.occlusion_gap_m);
  reader.get("parallel_ratio", c.parallel_ratio);
  reader.get("plane_voxel_m", c.plane_voxel_m);
  reader.get("min_ring_points", c.min_ring_points);
  detail::validate_loaded(reader, c);
  return c;
}

void FeatureConfig::validate() const {
  // The upper bounds are far beyond a ring's points (a few thousand); above them the window and
  // sector arithmetic overflows int.
  if (half_window < 1 || half_window > 10000) throw ConfigError("half_window must be in [1, 10^4]");
  if (sectors < 1 || sectors > 10000) throw ConfigError("sectors must be in [1, 10^4]");
  if (max_edges_per_sector < 0 || max_edges_per_sector > 1000000) {
    throw ConfigError("max_edges_per_sector must be in [0, 10^6]");
  }
  if (!(plane_threshold >= 0.0) || !(edge_threshold > plane_threshold)) {
    throw ConfigError("plane_threshold must be >= 0 and < edge_threshold");
  }
  if (!(occlusion_gap_m > 0.0) || !(parallel_ratio > 0.0) || !(plane_voxel_m > 0.0)) {
    throw ConfigError("occlusion_gap_m, parallel_ratio and plane_voxel_m must be > 0");
  }
  if (min_ring_points < 2 * half_window + 1 || min_ring_points > 10000000) {
    throw ConfigError("min_ring_points must be in [2*half_window+1, 10^7]");
  }
}

namespace {

// Point indices of each ring in scan order: by time when the scan has it (usually already in
// order, then nothing is sorted), by azimuth otherwise.
std::vector<std::vector<int>> order_rings(const LidarScan& scan, int num_rings) {
  std::vector<std::vector<int>> rings(static_cast<std::size_t>(num_rings));
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const std::uint16_t ring = scan.points[i].ring;
    if (ring < num_rings) rings[ring].push_back(static_cast<int>(i));
  }
  for (auto& ring : rings) {
    if (scan.has_time) {
      auto by_time = [&](int a, int b) { return scan.points[a].time < scan.points[b].time; };
      if (!std::is_sorted(ring.begin(), ring.end(), by_time)) {
        std::stable_sort(ring.begin(), ring.end(), by_time);
      }
    } else {
      std::vector<std::pair<float, int>> keyed(ring.size());
      for (std::size_t k = 0; k < ring.size(); ++k) {
        const LidarPoint& p = scan.points[ring[k]];
        keyed[k] = {std::atan2(p.y, p.x), ring[k]};
      }
      std::sort(keyed.begin(), keyed.end());
      for (std::size_t k = 0; k < ring.size(); ++k) ring[k] = keyed[k].second;
    }
  }
  return rings;
}

// One ring: smoothness, reliability and the pick of edges and planes.
class RingFeatures {
 public:
  RingFeatures(const LidarScan& scan, const std::vector<int>& ring, const FeatureConfig& config)
      : scan_(scan), ring_(ring), cfg_(config), n_(static_cast<int>(ring.size())) {
    range_.resize(ring.size());
    for (int i = 0; i < n_; ++i) {
      const LidarPoint& p = scan.points[ring[i]];
      range_[i] = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    }
    smoothness_.assign(ring.size(), 0.0f);
    unreliable_.assign(ring.size(), 0);
    picked_.assign(ring.size(), 0);
  }

  void run(ScanFeatures& out, PointCloud3f& planes) {
    const int w = cfg_.half_window;
    // Smoothness c_i = (Σ_{j≠0, |j|≤w} r_{i+j} − 2w·r_i)² [m²] (LOAM eq. 1 on ranges, as in
    // LIO-SAM): near 0 on a flat surface, large at a corner or an edge.
    for (int i = w; i < n_ - w; ++i) {
      float diff = -2.0f * w * range_[i];
      for (int j = -w; j <= w; ++j) diff += j == 0 ? 0.0f : range_[i + j];
      smoothness_[i] = diff * diff;
    }
    mark_unreliable(out);
    const int first = w, last = n_ - w;  // [first, last) has a smoothness value
    for (int s = 0; s < cfg_.sectors; ++s) {
      const int begin = first + (last - first) * s / cfg_.sectors;
      const int end = first + (last - first) * (s + 1) / cfg_.sectors;
      pick_edges(begin, end, out);
    }
    for (int i = first; i < last; ++i) {
      if (!unreliable_[i] && picked_[i] != kEdge && smoothness_[i] < cfg_.plane_threshold) {
        planes.push_back(point(i));
      }
    }
  }

 private:
  static constexpr char kEdge = 2;

  Eigen::Vector3f point(int i) const {
    const LidarPoint& p = scan_.points[ring_[i]];
    return {p.x, p.y, p.z};
  }

  // Occlusion: at a range jump the farther side is partly hidden and looks like a false edge.
  // Parallel beams: a surface nearly parallel to the beam gives jumps on both sides.
  void mark_unreliable(ScanFeatures& out) {
    const int w = cfg_.half_window;
    for (int i = w; i < n_ - w - 1; ++i) {
      const float gap = range_[i] - range_[i + 1];
      if (gap > cfg_.occlusion_gap_m) {
        for (int j = i - w; j <= i; ++j) mark(j, out.rejected_occluded);
      } else if (-gap > cfg_.occlusion_gap_m) {
        for (int j = i + 1; j <= i + 1 + w; ++j) mark(j, out.rejected_occluded);
      }
    }
    for (int i = 1; i < n_ - 1; ++i) {
      const float limit = static_cast<float>(cfg_.parallel_ratio) * range_[i];
      if (std::abs(range_[i - 1] - range_[i]) > limit &&
          std::abs(range_[i + 1] - range_[i]) > limit) {
        mark(i, out.rejected_parallel);
      }
    }
  }

  void mark(int i, std::size_t& counter) {
    if (!unreliable_[i]) ++counter;
    unreliable_[i] = 1;
  }

  void pick_edges(int begin, int end, ScanFeatures& out) {
    if (end <= begin) return;
    std::vector<int> order;  // edge candidates only: most points are far below the threshold
    for (int i = begin; i < end; ++i) {
      if (smoothness_[i] > cfg_.edge_threshold && !unreliable_[i]) order.push_back(i);
    }
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return smoothness_[a] > smoothness_[b]; });
    int taken = 0;
    for (int i : order) {
      if (taken >= cfg_.max_edges_per_sector) break;
      if (picked_[i]) continue;
      out.edges.push_back(point(i));
      picked_[i] = kEdge;
      ++taken;
      // Neighbours of an edge are not edges themselves: spreads the picks along the ring.
      for (int j = std::max(0, i - cfg_.half_window); j <= std::min(n_ - 1, i + cfg_.half_window);
           ++j) {
        if (!picked_[j]) picked_[j] = 1;
      }
    }
  }

  const LidarScan& scan_;
  const std::vector<int>& ring_;
  const FeatureConfig& cfg_;
  const int n_;
  std::vector<float> range_, smoothness_;
  std::vector<char> unreliable_, picked_;
};

}  // namespace

ScanFeatures extract_features(const LidarScan& scan, int num_rings, const FeatureConfig& config) {
  ScanFeatures out;
  PointCloud3f planes;
  planes.reserve(scan.points.size());
  for (const std::vector<int>& ring : order_rings(scan, num_rings)) {
    if (static_cast<int>(ring.size()) < config.min_ring_points) continue;
    RingFeatures(scan, ring, config).run(out, planes);
  }
  out.planes = voxel_downsample(planes, config.plane_voxel_m);
  return out;
}

}  // namespace lpvimo
