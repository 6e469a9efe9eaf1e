#include "agri_fly/render/scene_adapter.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/render/camera_model.h"
#include "agri_fly/render/osmesa_renderer.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/scene/sky_view.h"

namespace agri_fly {

std::vector<PartType> partTypeTable(const Scene& scene) {
  const auto& parts = scene.parts();
  std::vector<PartType> types(parts.size() + 1, PartType::kGround);
  for (const Part& p : parts) {
    if (p.id < types.size()) types[p.id] = p.type;
  }
  return types;
}

namespace {

// The ground as a grid of cells of at most `cell_m`, so that the sky light baked per vertex can
// fall off under a crown (the scene's ground is one quad). Same colour, normal and part id.
TriangleMesh groundGrid(const TriangleMesh& ground, float cell_m) {
  const Eigen::AlignedBox3f box = ground.bounds();
  const int nx = std::max(1, static_cast<int>(std::ceil(box.sizes().x() / cell_m)));
  const int ny = std::max(1, static_cast<int>(std::ceil(box.sizes().y() / cell_m)));
  TriangleMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.vertices_m.emplace_back(box.min().x() + box.sizes().x() * i / nx, box.min().y() + box.sizes().y() * j / ny,
                                box.min().z());
  m.normals.assign(m.vertices_m.size(), Eigen::Vector3f::UnitZ());
  m.colors.assign(m.vertices_m.size(), ground.colors.empty() ? Rgb8{200, 200, 200} : ground.colors[0]);
  const PartId id = ground.triangle_part_ids.at(0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 2, d = a + nx + 1;
      m.triangles.emplace_back(a, b, c);
      m.triangles.emplace_back(a, c, d);
      m.triangle_part_ids.insert(m.triangle_part_ids.end(), {id, id});
    }
  return m;
}

}  // namespace

std::size_t uploadScene(const Scene& scene, OsmesaRenderer* renderer, std::shared_ptr<const SkyViewField> sky) {
  renderer->setPartTypes(partTypeTable(scene));  // first: thinned LODs need to know the leaves
  const bool occlusion = renderer->params().ambient_occlusion;
  if (occlusion) {
    // The field lives as long as the renderer may upload: it is baked into the vertices.
    if (!sky) sky = std::make_shared<const SkyViewField>(scene);
    renderer->setSkyView([sky](const Eigen::Vector3f& p) { return sky->at(p); });
  }
  std::size_t triangles = 0;
  for (const SceneChunk& chunk : scene.chunks()) {
    // The ground goes on beyond the view distance, in the sky model's lower half, in the scene's
    // ground colour at its height, seeing the sky its open part sees on average (the mean over a
    // 1 m grid of the ground: rows of plants farther on shade it as these do).
    const bool ground = chunk.kind == PartType::kGround && !chunk.lods.empty();
    const TriangleMesh grid = ground && occlusion ? groundGrid(chunk.lods[0], kGroundCellM) : TriangleMesh();
    if (ground && !chunk.lods[0].colors.empty()) {
      float sky_view = 1.0f;
      if (!grid.vertices_m.empty()) {
        double sum = 0;
        for (const Eigen::Vector3f& v : grid.vertices_m) sum += sky->at(v);
        sky_view = static_cast<float>(sum / grid.vertices_m.size());
      }
      renderer->setDistantGround(chunk.lods[0].colors[0], chunk.bounds.max().z(), std::clamp(sky_view, 0.0f, 1.0f));
    }
    const bool flat_ground = occlusion && ground && chunk.lods.size() == 1 && chunk.lods[0].triangleCount() <= 2 &&
                             chunk.lods[0].triangleCount() > 0;
    if (flat_ground) {
      renderer->addChunk(chunk.bounds, {grid}, chunk.lod_max_distance_m);
    } else {
      renderer->addChunk(chunk.bounds, chunk.lods, chunk.lod_max_distance_m);
    }
    triangles += chunk.lods.empty() ? 0 : chunk.lods[0].triangleCount();
  }
  return triangles;
}

std::vector<Eigen::AlignedBox3f> drawnPlantBounds(const Scene& scene, const OsmesaRenderer& renderer) {
  std::vector<Eigen::AlignedBox3f> bounds;
  for (std::size_t i = 0; i < scene.chunks().size(); ++i) {
    const std::uint32_t plant = scene.chunks()[i].plant_id;
    if (bounds.size() <= plant) bounds.resize(plant + 1);
    bounds[plant].extend(renderer.chunkBounds(i));
  }
  return bounds;
}

DatasetWriter::CategoryResolver sceneCategoryResolver(const Scene& scene, const std::string& models_dir) {
  std::map<std::uint32_t, std::string> fruit_type_by_plant;
  std::map<std::string, std::string> fruit_type_by_species;
  for (const PlacedPlant& plant : scene.plants()) {
    auto it = fruit_type_by_species.find(plant.species);
    if (it == fruit_type_by_species.end()) {
      std::string type = plant.species;
      const std::string path = models_dir + "/species/" + plant.species + ".yaml";
      try {
        const YamlReader y = YamlReader::fromFile(path);
        type = y.getString("fruit.type", plant.species);
      } catch (const ConfigError&) {
        // Imported meshes have no species file: their fruit is named after the species.
      }
      if (type.empty() || type == "none") type = "fruit";
      it = fruit_type_by_species.emplace(plant.species, type).first;
    }
    fruit_type_by_plant[plant.plant_id] = it->second;
  }
  std::vector<std::string> category(scene.parts().size() + 1);
  for (const Part& p : scene.parts()) {
    if (p.id >= category.size()) continue;
    switch (p.type) {
      case PartType::kFruit: {
        auto f = fruit_type_by_plant.find(p.plant_id);
        category[p.id] = f != fruit_type_by_plant.end() ? f->second : "fruit";
        break;
      }
      case PartType::kLeaf: category[p.id] = "leaf"; break;
      case PartType::kBranch: category[p.id] = "branch"; break;
      case PartType::kTrunk: category[p.id] = "trunk"; break;
      default: break;
    }
  }
  return [category](PartId id) -> std::string { return id < category.size() ? category[id] : std::string(); };
}

std::vector<FruitInView> visibleFruits(OsmesaRenderer* renderer, const Scene& scene, const PinholeCameraParams& camera,
                                       const Eigen::Isometry3d& world_T_optical, bool include_occluded,
                                       int raycast_samples) {
  PinholeCameraParams wide = camera;  // depth validity must not hide fruit
  wide.near_m = camera.clip_near_m;
  wide.far_m = camera.view_distance_m;
  RenderRequest everything;
  everything.rgb = false;
  everything.full_detail = true;
  RenderRequest alone = everything;
  alone.part_type_mask = RenderRequest::maskOf(PartType::kFruit);
  const RenderedFrame full = renderer->render(wide, world_T_optical, everything);
  const RenderedFrame isolated = renderer->render(wide, world_T_optical, alone);
  const auto vis = measureVisibility(full, isolated);

  // For the ray-cast cross-check: each fruit's unoccluded pixels, in row-major order.
  std::map<PartId, std::vector<std::pair<int, int>>> pixels;
  if (raycast_samples > 0) {
    for (int v = 0; v < isolated.height_px; ++v) {
      for (int u = 0; u < isolated.width_px; ++u) {
        const PartId id = isolated.instance[isolated.index(u, v)];
        if (id != kNoPart) pixels[id].emplace_back(u, v);
      }
    }
  }
  const Eigen::Vector3d eye = world_T_optical.translation();
  std::vector<FruitInView> out;
  for (const PartVisibility& v : vis) {
    if (!include_occluded && v.visible_px == 0) continue;
    const Part& part = scene.part(v.part_id);
    if (part.type != PartType::kFruit) continue;
    FruitInView f;
    f.visibility = v;
    f.plant_id = part.plant_id;
    f.position_m = part.position_m;
    f.radius_m = 0.5 * part.size_m.maxCoeff();
    f.distance_m = (part.position_m.cast<double>() - eye).norm();
    if (raycast_samples > 0) {
      // Rays through evenly spaced pixels of the fruit's unoccluded silhouette: the share whose
      // first scene hit (BVH over full-detail triangles) is this fruit estimates visible_fraction
      // independently of the rasteriser.
      const auto& px = pixels[v.part_id];
      const std::size_t n = std::min<std::size_t>(px.size(), static_cast<std::size_t>(raycast_samples));
      int clear = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const auto& uv = px[i * px.size() / n];
        const Eigen::Vector3d dir = world_T_optical.linear() * camera.rayDirection(uv.first, uv.second);
        const auto hit = scene.raycast(eye.cast<float>(), dir.cast<float>(), static_cast<float>(camera.view_distance_m * 2));
        if (hit && hit->part_id == v.part_id) ++clear;
      }
      f.raycast_visible_fraction = n ? static_cast<double>(clear) / n : -1.0;
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace agri_fly
