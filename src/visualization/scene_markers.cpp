#include "agri_fly/visualization/scene_markers.h"

#include <algorithm>

#include "agri_fly/scene/scene.h"

namespace agri_fly {

Rgba partTypeColor(PartType type) {
  switch (type) {
    case PartType::kGround: return {0.43f, 0.35f, 0.24f, 1.0f};
    case PartType::kTrunk: return {0.35f, 0.25f, 0.15f, 1.0f};
    case PartType::kBranch: return {0.55f, 0.40f, 0.25f, 1.0f};
    case PartType::kLeaf: return {0.20f, 0.60f, 0.20f, 1.0f};
    case PartType::kFruit: return {0.90f, 0.20f, 0.15f, 1.0f};
    case PartType::kFlower: return {0.95f, 0.85f, 0.90f, 1.0f};
    case PartType::kStructure: return {0.65f, 0.65f, 0.70f, 1.0f};
  }
  return {0.0f, 0.0f, 0.0f, 1.0f};
}

SceneMarkers sceneMarkers(const Scene& scene, const SceneMarkerParams& params) {
  SceneMarkers out;
  int id = 0;
  for (const SceneChunk& chunk : scene.chunks()) {
    if (chunk.lods.empty()) continue;
    const std::size_t last = chunk.lods.size() - 1;
    const std::size_t lod = params.lod < 0 ? last : std::min<std::size_t>(static_cast<std::size_t>(params.lod), last);
    const TriangleMesh& mesh = chunk.lods[lod];
    if (params.max_triangles > 0 && out.triangles + static_cast<long>(mesh.triangleCount()) > params.max_triangles) {
      out.truncated = true;
      break;
    }
    MarkerGeometry m;
    m.ns = chunk.plant_id ? "plants" : "fixtures";
    m.id = id++;  // every chunk reached has its id, drawn or not
    m.shape = MarkerShape::kTriangleList;
    m.color = Rgba{0.0f, 0.0f, 0.0f, 1.0f};
    m.points.reserve(3 * mesh.triangleCount());
    m.colors.reserve(3 * mesh.triangleCount());
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
      const PartType type = scene.part(mesh.triangle_part_ids[t]).type;
      if (!params.leaves && type == PartType::kLeaf) continue;
      const Rgba c = partTypeColor(type);
      for (int k = 0; k < 3; ++k) {
        m.points.push_back(mesh.vertices_m[mesh.triangles[t][k]].cast<double>());
        m.colors.push_back(c);
      }
    }
    out.triangles += static_cast<long>(m.points.size() / 3);
    if (!m.points.empty()) out.markers.push_back(std::move(m));
  }
  return out;
}

}  // namespace agri_fly
