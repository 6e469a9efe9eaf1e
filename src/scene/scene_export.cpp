#include "agri_fly/scene/scene_export.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "agri_fly/common/config_error.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/scene/scene_mesh_io.h"

namespace agri_fly {

namespace {

std::ofstream openForWrite(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  std::ofstream out(path);
  if (!out) throw ConfigError(path, "", "cannot open the file for writing");
  return out;
}

std::vector<PartId> idsOrAll(const Scene& scene, const std::vector<PartId>& ids) {
  if (!ids.empty()) return ids;
  std::vector<PartId> all(scene.parts().size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<PartId>(i + 1);
  return all;
}

}  // namespace

void writeGroundTruthCsv(const Scene& scene, const std::string& path, const std::vector<PartId>& ids) {
  std::ofstream out = openForWrite(path);
  out << "id,plant_id,type,level,parent_id,x,y,z,qw,qx,qy,qz,sx,sy,sz\n";
  char line[512];
  for (PartId id : idsOrAll(scene, ids)) {
    const Part& p = scene.part(id);
    // %.9g round-trips a float exactly.
    std::snprintf(line, sizeof(line), "%u,%u,%s,%u,%u,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", p.id,
                  p.plant_id, partTypeName(p.type), static_cast<unsigned>(p.level), p.parent_id, p.position_m.x(),
                  p.position_m.y(), p.position_m.z(), p.orientation.w(), p.orientation.x(), p.orientation.y(),
                  p.orientation.z(), p.size_m.x(), p.size_m.y(), p.size_m.z());
    out << line;
  }
  if (!out) throw ConfigError(path, "", "write failed");
}

void writeGroundTruthJson(const Scene& scene, const std::string& path, const std::vector<PartId>& ids) {
  nlohmann::json j;
  j["scene"] = scene.params().name;
  j["seed"] = scene.params().seed;
  nlohmann::json plants = nlohmann::json::array();
  for (const PlacedPlant& p : scene.plants()) {
    const Eigen::Quaterniond q(p.pose.linear());
    plants.push_back({{"plant_id", p.plant_id},
                      {"species", p.species},
                      {"position_m", {p.pose.translation().x(), p.pose.translation().y(), p.pose.translation().z()}},
                      {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                      {"scale", p.scale},
                      {"bounds_min_m", {p.world_bounds.min().x(), p.world_bounds.min().y(), p.world_bounds.min().z()}},
                      {"bounds_max_m", {p.world_bounds.max().x(), p.world_bounds.max().y(), p.world_bounds.max().z()}},
                      {"first_part_id", p.first_part_id},
                      {"part_count", p.part_count}});
  }
  j["plants"] = std::move(plants);
  nlohmann::json parts = nlohmann::json::array();
  for (PartId id : idsOrAll(scene, ids)) {
    const Part& p = scene.part(id);
    parts.push_back({{"id", p.id},
                     {"plant_id", p.plant_id},
                     {"type", partTypeName(p.type)},
                     {"level", p.level},
                     {"parent_id", p.parent_id},
                     {"position_m", {p.position_m.x(), p.position_m.y(), p.position_m.z()}},
                     {"orientation_wxyz", {p.orientation.w(), p.orientation.x(), p.orientation.y(), p.orientation.z()}},
                     {"size_m", {p.size_m.x(), p.size_m.y(), p.size_m.z()}}});
  }
  j["parts"] = std::move(parts);
  std::ofstream out = openForWrite(path);
  out << j.dump() << "\n";
  if (!out) throw ConfigError(path, "", "write failed");
}

void exportSceneMesh(const Scene& scene, const std::string& path, int lod) {
  TriangleMesh all;
  for (const SceneChunk& c : scene.chunks()) {
    const std::size_t l = std::min<std::size_t>(static_cast<std::size_t>(std::max(lod, 0)), c.lods.size() - 1);
    all.append(c.lods[l]);
  }
  exportMesh(all, scene.parts(), path);
}

std::string sceneSummaryJson(const Scene& scene, double seconds) {
  nlohmann::ordered_json j;
  j["plants"] = scene.plants().size();
  nlohmann::ordered_json parts;
  const std::vector<std::size_t> counts = scene.partCountsByType();
  for (int t = 1; t < kPartTypeCount; ++t) parts[partTypeName(static_cast<PartType>(t))] = counts[t];
  parts["ground"] = counts[0];
  j["parts"] = parts;
  j["triangles"] = scene.triangleCount(0);
  j["seconds"] = std::round(seconds * 1000.0) / 1000.0;
  return j.dump();
}

}  // namespace agri_fly
