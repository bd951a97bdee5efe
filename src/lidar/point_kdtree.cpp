// A small static kd-tree: median splits on the widest axis, buckets of up to kLeafSize points,
// depth-first k-NN with a sorted fixed-size candidate list. Written for lpvimo because PCL's
// KdTreeFLANN enters an OpenMP region on every single-point query (measured: more than half of
// the registration time went to libgomp and the kernel), and nanoflann is not installed.
#include "lpvimo/lidar/point_kdtree.hpp"

#include <algorithm>
#include <numeric>

namespace lpvimo {
namespace {
constexpr int kLeafSize = 8;
}  // namespace

struct PointKdTree::Impl {
  struct Node {
    int begin = 0, end = 0;     // range in `order` (leaves)
    int left = -1, right = -1;  // children (inner nodes)
    int axis = 0;
    float split = 0.0f;
  };
  PointCloud3f points;       // as given
  std::vector<int> order;    // original index of the i-th point in leaf order
  PointCloud3f leaf_points;  // points in leaf order: a leaf scans contiguous memory
  std::vector<Node> nodes;

  int build(int begin, int end) {
    const int id = static_cast<int>(nodes.size());
    nodes.push_back({begin, end});
    if (end - begin <= kLeafSize) return id;
    Eigen::Vector3f lo = points[order[begin]], hi = lo;
    for (int i = begin + 1; i < end; ++i) {
      lo = lo.cwiseMin(points[order[i]]);
      hi = hi.cwiseMax(points[order[i]]);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int mid = begin + (end - begin) / 2;
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](int a, int b) { return points[a][axis] < points[b][axis]; });
    const float split = points[order[mid]][axis];
    const int left = build(begin, mid);
    const int right = build(mid, end);
    Node& n = nodes[static_cast<std::size_t>(id)];
    n.axis = axis;
    n.split = split;
    n.left = left;
    n.right = right;
    return id;
  }

  // Candidates sorted by distance; `worst` bounds what is still of interest: the k-th distance
  // once k are known, the caller's radius before.
  struct Search {
    const Eigen::Vector3f& q;
    int k;
    float max_d2;
    std::vector<int>& idx;
    std::vector<float>& d2;
    float worst() const { return static_cast<int>(d2.size()) < k ? max_d2 : d2.back(); }
    void offer(int i, float dist2) {
      if (dist2 >= worst()) return;
      if (static_cast<int>(d2.size()) < k) {
        d2.push_back(dist2);
        idx.push_back(i);
      }
      // Insertion from the back keeps the (short) list sorted.
      int pos = static_cast<int>(d2.size()) - 1;
      for (; pos > 0 && d2[pos - 1] > dist2; --pos) {
        d2[pos] = d2[pos - 1];
        idx[pos] = idx[pos - 1];
      }
      d2[pos] = dist2;
      idx[pos] = i;
    }
  };

  // `offset` holds the per-axis distance from q to the current cell and `cell_d2` its squared
  // norm: a lower bound on the distance to every point of the cell (Arya & Mount 1993).
  void search(int id, Search& s, Eigen::Vector3f& offset, float cell_d2) const {
    const Node& n = nodes[static_cast<std::size_t>(id)];
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) s.offer(order[i], (leaf_points[i] - s.q).squaredNorm());
      return;
    }
    const float diff = s.q[n.axis] - n.split;
    const int near = diff < 0.0f ? n.left : n.right;
    const int far = diff < 0.0f ? n.right : n.left;
    search(near, s, offset, cell_d2);
    const float old_offset = offset[n.axis];
    const float far_d2 = cell_d2 - old_offset * old_offset + diff * diff;
    if (far_d2 < s.worst()) {
      offset[n.axis] = diff;
      search(far, s, offset, far_d2);
      offset[n.axis] = old_offset;
    }
  }
};

PointKdTree::PointKdTree() : impl_(std::make_unique<Impl>()) {}
PointKdTree::~PointKdTree() = default;
PointKdTree::PointKdTree(PointKdTree&&) noexcept = default;
PointKdTree& PointKdTree::operator=(PointKdTree&&) noexcept = default;

void PointKdTree::build(const PointCloud3f& points) {
  impl_ = std::make_unique<Impl>();
  impl_->points = points;
  impl_->order.resize(points.size());
  std::iota(impl_->order.begin(), impl_->order.end(), 0);
  impl_->nodes.reserve(2 * points.size() / kLeafSize + 2);
  if (!points.empty()) impl_->build(0, static_cast<int>(points.size()));
  impl_->leaf_points.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) impl_->leaf_points[i] = points[impl_->order[i]];
}

void PointKdTree::knn(const Eigen::Vector3f& query, int k, std::vector<int>& indices,
                      std::vector<float>& sq_dist_m2, float max_sq_dist_m2) const {
  indices.clear();
  sq_dist_m2.clear();
  if (impl_->nodes.empty() || k <= 0) return;
  Impl::Search s{query, k, max_sq_dist_m2, indices, sq_dist_m2};
  Eigen::Vector3f offset = Eigen::Vector3f::Zero();
  impl_->search(0, s, offset, 0.0f);
}

std::size_t PointKdTree::size() const { return impl_->points.size(); }

}  // namespace lpvimo
