// The renderer-made levels of detail, built on the CPU from a scene LOD: thinned leaves and
// octahedral fruit (see ThinnedLodParams).
#include <cmath>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <utility>

#include "agri_fly/common/random.h"
#include "agri_fly/render/osmesa_renderer.h"

namespace agri_fly {

namespace {
// Copies triangles of `mesh` into `out` one by one, each (vertex, part) pair once, with the
// position `moved(part, vertex)` (identity by default): the common step of renderer-made LODs.
class TriangleCopier {
 public:
  TriangleCopier(const TriangleMesh& mesh, TriangleMesh* out) : mesh_(mesh), out_(out) {}
  template <class Move>
  void copy(std::size_t t, Move&& moved) {
    const PartId id = mesh_.triangle_part_ids[t];
    Eigen::Vector3i tri;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh_.triangles[t][k];
      const std::uint64_t key = (static_cast<std::uint64_t>(v) << 32) | id;
      auto it = remap_.find(key);
      if (it == remap_.end()) {
        out_->vertices_m.push_back(moved(id, mesh_.vertices_m[v]));
        if (!mesh_.normals.empty()) out_->normals.push_back(mesh_.normals[v]);
        if (!mesh_.colors.empty()) out_->colors.push_back(mesh_.colors[v]);
        it = remap_.emplace(key, static_cast<int>(out_->vertices_m.size()) - 1).first;
      }
      tri[k] = it->second;
    }
    out_->triangles.push_back(tri);
    out_->triangle_part_ids.push_back(id);
  }
  void copy(std::size_t t) {
    copy(t, [](PartId, const Eigen::Vector3f& p) { return p; });
  }

 private:
  const TriangleMesh& mesh_;
  TriangleMesh* out_;
  std::unordered_map<std::uint64_t, int> remap_;  // (vertex, part) -> index in out
};
}  // namespace

TriangleMesh thinLeaves(const TriangleMesh& mesh, const std::vector<PartType>& type_by_part_id, float keep_fraction) {
  auto isLeaf = [&](PartId id) { return id < type_by_part_id.size() && type_by_part_id[id] == PartType::kLeaf; };
  auto kept = [&](PartId id) {
    const double u = static_cast<double>(Random::deriveSeed(id, 0x1eaf) >> 11) * (1.0 / 9007199254740992.0);
    return u < keep_fraction;
  };
  // Centroid of each kept leaf's vertices.
  std::unordered_map<PartId, std::pair<Eigen::Vector3f, int>> centroid;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const PartId id = mesh.triangle_part_ids[t];
    if (!isLeaf(id) || !kept(id)) continue;
    auto& c = centroid.try_emplace(id, Eigen::Vector3f::Zero(), 0).first->second;
    for (int k = 0; k < 3; ++k) c.first += mesh.vertices_m[mesh.triangles[t][k]];
    c.second += 3;
  }
  const float scale = 1.0f / std::sqrt(keep_fraction);
  TriangleMesh out;
  out.vertices_m.reserve(mesh.vertexCount());
  TriangleCopier copier(mesh, &out);
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const PartId id = mesh.triangle_part_ids[t];
    const bool leaf = isLeaf(id);
    if (leaf && !kept(id)) continue;
    copier.copy(t, [&](PartId part, const Eigen::Vector3f& p) -> Eigen::Vector3f {
      if (!leaf) return p;
      const auto& c = centroid[part];
      const Eigen::Vector3f center = c.first / static_cast<float>(c.second);
      return center + scale * (p - center);
    });
  }
  return out;
}

TriangleMesh octahedralFruit(const TriangleMesh& mesh, const std::vector<PartType>& type_by_part_id) {
  auto isFruit = [&](PartId id) { return id < type_by_part_id.size() && type_by_part_id[id] == PartType::kFruit; };
  struct Fruit {
    Eigen::AlignedBox3f box;
    Eigen::Vector3f color_sum = Eigen::Vector3f::Zero();
    int corners = 0;
  };
  std::map<PartId, Fruit> fruits;  // ordered: the output does not depend on hashing
  TriangleMesh out;
  TriangleCopier copier(mesh, &out);
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const PartId id = mesh.triangle_part_ids[t];
    if (isFruit(id)) {
      Fruit& f = fruits[id];
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.triangles[t][k];
        f.box.extend(mesh.vertices_m[v]);
        const Rgb8 c = mesh.colors.empty() ? Rgb8{200, 200, 200} : mesh.colors[v];
        f.color_sum += Eigen::Vector3f(c.r, c.g, c.b);
        ++f.corners;
      }
      continue;
    }
    copier.copy(t);
  }
  const bool normals = !mesh.normals.empty() || mesh.vertices_m.empty();
  const bool colors = !mesh.colors.empty() || mesh.vertices_m.empty();
  for (const auto& kv : fruits) {
    const Fruit& f = kv.second;
    const Eigen::Vector3f center = f.box.center(), half = 0.65f * f.box.sizes();  // 1.3 x the half extents
    const Eigen::Vector3f mean = f.color_sum / static_cast<float>(f.corners);
    const Rgb8 color{static_cast<std::uint8_t>(std::lround(mean.x())), static_cast<std::uint8_t>(std::lround(mean.y())),
                     static_cast<std::uint8_t>(std::lround(mean.z()))};
    const int v0 = static_cast<int>(out.vertices_m.size());
    for (int axis = 0; axis < 3; ++axis) {
      for (float sign : {1.0f, -1.0f}) {  // v0 + 2 axis (+x, +y, +z), v0 + 2 axis + 1 (-x, -y, -z)
        Eigen::Vector3f dir = Eigen::Vector3f::Zero();
        dir[axis] = sign;
        out.vertices_m.push_back(center + dir.cwiseProduct(half));
        if (normals) out.normals.push_back(dir);
        if (colors) out.colors.push_back(color);
      }
    }
    // One triangle per octant (x, y, z signs), counter-clockwise from outside.
    for (int sx = 0; sx < 2; ++sx) {
      for (int sy = 0; sy < 2; ++sy) {
        for (int sz = 0; sz < 2; ++sz) {
          const int x = v0 + sx, y = v0 + 2 + sy, z = v0 + 4 + sz;
          const bool flip = (sx + sy + sz) % 2 == 1;  // an odd number of negative axes mirrors the winding
          out.triangles.emplace_back(x, flip ? z : y, flip ? y : z);
          out.triangle_part_ids.push_back(kv.first);
        }
      }
    }
  }
  return out;
}

}  // namespace agri_fly
