#pragma once
// The inside of a built Scene, shared by scene.cpp (building, queries) and scene_cache.cpp
// (writing and reading a built scene). Not installed: no one else depends on its layout.
#include <memory>
#include <mutex>
#include <vector>

#include "agri_fly/scene/scene.h"
#include "bvh.h"

namespace agri_fly {

struct Scene::Impl {
  SceneParams params;
  std::vector<PlacedPlant> plants;
  std::vector<PlacedPlant> fixtures;
  std::vector<Part> parts;
  std::vector<SceneChunk> chunks;
  std::vector<Capsule> capsules;
  /// Per-chunk triangle BVHs, built on first use (a scene that is only rendered never pays
  /// for them) or all at once by buildIndices(); call_once keeps concurrent queries safe.
  mutable std::vector<scene_detail::Bvh> chunk_bvh;
  mutable std::unique_ptr<std::once_flag[]> chunk_bvh_once;
  scene_detail::Bvh top_bvh;
  scene_detail::Bvh structure_top_bvh;                    ///< over structure chunks only: sphere tests skip plants
  std::vector<std::uint32_t> structure_chunks;  ///< chunk index of each structure_top_bvh primitive
  scene_detail::Bvh capsule_bvh;
  std::vector<Capsule> capsules_in_bvh_order;  ///< contiguous per leaf, for the sphere test
  PartId ground_id = kNoPart;
  Eigen::AlignedBox2f ground_extent;

  const scene_detail::Bvh& chunkBvh(std::size_t c) const {
    std::call_once(chunk_bvh_once[c], [&]() {
      const TriangleMesh& m = chunks[c].lods[0];
      std::vector<Eigen::AlignedBox3f> boxes(m.triangles.size());
      for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        const Eigen::Vector3i& tri = m.triangles[t];
        boxes[t] = Eigen::AlignedBox3f(m.vertices_m[tri[0]]);
        boxes[t].extend(m.vertices_m[tri[1]]);
        boxes[t].extend(m.vertices_m[tri[2]]);
      }
      chunk_bvh[c] = scene_detail::Bvh(boxes);
    });
    return chunk_bvh[c];
  }

  bool soft(PartId id) const {
    const PartType t = parts[id - 1].type;
    return t == PartType::kLeaf || t == PartType::kFruit || t == PartType::kFlower;
  }

  /// Builds the top-level, structure and capsule BVHs from chunks and capsules (chunk BVHs stay lazy).
  void index();
};

}  // namespace agri_fly
