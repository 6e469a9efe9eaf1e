#include "bvh.h"

namespace agri_fly {
namespace scene_detail {

namespace {
// Boxes and ids side by side, partitioned in place: contiguous memory keeps the O(n log n)
// build cache-friendly for the millions of triangles of an orchard.
struct Item {
  Eigen::Vector3f lo, hi;
  std::uint32_t id;
};
}  // namespace

Bvh::Bvh(const std::vector<Eigen::AlignedBox3f>& boxes, int leaf_size) {
  const std::uint32_t n = static_cast<std::uint32_t>(boxes.size());
  if (n == 0) return;
  std::vector<Item> items(n);
  for (std::uint32_t i = 0; i < n; ++i) items[i] = Item{boxes[i].min(), boxes[i].max(), i};
  nodes_.reserve(2 * (n / std::max(1, leaf_size)) + 2);
  struct Task {
    std::uint32_t node, first, count;
  };
  std::vector<Task> tasks;
  nodes_.push_back(Node{});
  tasks.push_back({0, 0, n});
  while (!tasks.empty()) {
    const Task task = tasks.back();
    tasks.pop_back();
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector3f hi = -lo, clo = lo, chi = hi;
    for (std::uint32_t i = task.first; i < task.first + task.count; ++i) {
      const Item& it = items[i];
      lo = lo.cwiseMin(it.lo);
      hi = hi.cwiseMax(it.hi);
      const Eigen::Vector3f c = it.lo + it.hi;  // twice the centroid: only the order matters
      clo = clo.cwiseMin(c);
      chi = chi.cwiseMax(c);
    }
    nodes_[task.node].lo = lo;
    nodes_[task.node].hi = hi;
    if (task.count <= static_cast<std::uint32_t>(leaf_size) || (chi - clo).maxCoeff() <= 0.0f) {
      nodes_[task.node].first = task.first;
      nodes_[task.node].count = task.count;
      continue;
    }
    int axis = 0;
    (chi - clo).maxCoeff(&axis);
    const std::uint32_t half = task.count / 2;
    auto begin = items.begin() + task.first;
    // Tie-break on the id so the split (and every query result) is fully deterministic.
    std::nth_element(begin, begin + half, begin + task.count, [axis](const Item& a, const Item& b) {
      const float ca = a.lo[axis] + a.hi[axis], cb = b.lo[axis] + b.hi[axis];
      return ca < cb || (ca == cb && a.id < b.id);
    });
    const std::uint32_t left = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(Node{});
    nodes_.push_back(Node{});
    nodes_[task.node].first = left;
    nodes_[task.node].count = 0;
    tasks.push_back({left, task.first, half});
    tasks.push_back({left + 1, task.first + half, task.count - half});
  }
  order_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) order_[i] = items[i].id;
}

}  // namespace scene_detail
}  // namespace agri_fly
