#pragma once
// A bounding-volume hierarchy over axis-aligned boxes (private to the scene module). Built by
// median splits on the widest centroid axis: deterministic, O(n log n), good enough for the
// few-million-primitive scenes here. Primitives are referred to by their index at build time.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace agri_fly {
namespace scene_detail {

class Bvh {
 public:
  struct Node {
    Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();
    std::uint32_t first = 0;  ///< leaf: first index into order_; inner: left child (right = first + 1)
    std::uint32_t count = 0;  ///< leaf: primitive count; 0 = inner node
  };

  Bvh() = default;
  /// `boxes[i]` bounds primitive i; a leaf holds at most `leaf_size` primitives.
  explicit Bvh(const std::vector<Eigen::AlignedBox3f>& boxes, int leaf_size = 4);

  bool empty() const { return nodes_.empty(); }
  std::size_t memoryBytes() const { return nodes_.capacity() * sizeof(Node) + order_.capacity() * 4; }

  /// Primitive ids in leaf order: data stored in this order (see visitOverlapping's by_slot)
  /// is read sequentially by the queries.
  const std::vector<std::uint32_t>& order() const { return order_; }

  /// Calls f(prim) for every primitive whose box overlaps `query`; with by_slot, f receives the
  /// primitive's position in order() instead.
  template <class F>
  void visitOverlapping(const Eigen::AlignedBox3f& query, F&& f, bool by_slot = false) const {
    if (nodes_.empty()) return;
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if ((query.min().array() > node.hi.array()).any() || (query.max().array() < node.lo.array()).any()) continue;
      if (node.count > 0) {
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) f(by_slot ? i : order_[i]);
      } else {
        stack[top++] = node.first;
        stack[top++] = node.first + 1;
      }
    }
  }

  /// Front-to-back ray traversal: f(prim, t_max) may shrink t_max (a closer hit) [m along the ray].
  template <class F>
  void traverseRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& inv_dir, float& t_max, F&& f) const {
    if (nodes_.empty()) return;
    std::uint32_t stack[64];
    float stack_t[64];
    int top = 0;
    float t0 = 0.0f;
    if (!slab(nodes_[0], origin, inv_dir, t_max, &t0)) return;
    stack[top] = 0;
    stack_t[top++] = t0;
    while (top > 0) {
      --top;
      if (stack_t[top] > t_max) continue;
      const Node& node = nodes_[stack[top]];
      if (node.count > 0) {
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) f(order_[i], t_max);
        continue;
      }
      float ta = 0.0f, tb = 0.0f;
      const bool hit_a = slab(nodes_[node.first], origin, inv_dir, t_max, &ta);
      const bool hit_b = slab(nodes_[node.first + 1], origin, inv_dir, t_max, &tb);
      // Push the farther child first so the nearer one is visited first and shrinks t_max.
      if (hit_a && hit_b) {
        if (ta <= tb) {
          stack[top] = node.first + 1; stack_t[top++] = tb;
          stack[top] = node.first;     stack_t[top++] = ta;
        } else {
          stack[top] = node.first;     stack_t[top++] = ta;
          stack[top] = node.first + 1; stack_t[top++] = tb;
        }
      } else if (hit_a) {
        stack[top] = node.first; stack_t[top++] = ta;
      } else if (hit_b) {
        stack[top] = node.first + 1; stack_t[top++] = tb;
      }
    }
  }

  /// Branch and bound for the nearest primitive: f(prim, best) may lower `best`; subtrees whose
  /// box is farther than `best` from the point are skipped.
  template <class F>
  void traverseNearest(const Eigen::Vector3f& point, float& best, F&& f) const {
    if (nodes_.empty()) return;
    std::uint32_t stack[64];
    float stack_d[64];
    int top = 0;
    stack[top] = 0;
    stack_d[top++] = boxDistance(nodes_[0], point);
    while (top > 0) {
      --top;
      // A box at distance 0 may hold a primitive the point is inside (negative distance).
      if (stack_d[top] > std::max(best, 0.0f)) continue;
      const Node& node = nodes_[stack[top]];
      if (node.count > 0) {
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) f(order_[i], best);
        continue;
      }
      const float da = boxDistance(nodes_[node.first], point);
      const float db = boxDistance(nodes_[node.first + 1], point);
      if (da <= db) {
        stack[top] = node.first + 1; stack_d[top++] = db;
        stack[top] = node.first;     stack_d[top++] = da;
      } else {
        stack[top] = node.first;     stack_d[top++] = da;
        stack[top] = node.first + 1; stack_d[top++] = db;
      }
    }
  }

 private:
  static bool slab(const Node& n, const Eigen::Vector3f& o, const Eigen::Vector3f& inv, float t_max, float* t_enter) {
    const Eigen::Array3f t1 = (n.lo - o).array() * inv.array();
    const Eigen::Array3f t2 = (n.hi - o).array() * inv.array();
    // NaN (0 * inf on a slab plane) is dropped by std::min/max ordering below.
    float tn = 0.0f, tf = t_max;
    for (int k = 0; k < 3; ++k) {
      const float a = std::min(t1[k], t2[k]);
      const float b = std::max(t1[k], t2[k]);
      if (a > tn) tn = a;
      if (b < tf) tf = b;
    }
    *t_enter = tn;
    return tn <= tf;
  }
  static float boxDistance(const Node& n, const Eigen::Vector3f& p) {
    const Eigen::Vector3f d = (n.lo - p).cwiseMax(p - n.hi).cwiseMax(Eigen::Vector3f::Zero());
    return d.norm();
  }

  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;
};

}  // namespace scene_detail
}  // namespace agri_fly
