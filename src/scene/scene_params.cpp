#include "agri_fly/scene/scene_params.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/content_digest.h"
#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/yaml_reader.h"

namespace agri_fly {

namespace {

bool finitePositive(double x) { return std::isfinite(x) && x > 0.0; }

// The keys of a scene file. Ranges are the params' validate(); structure entries are checked by
// readStructure (their keys depend on their type).
ConfigSchema detailKeys() {
  ConfigSchema s;
  s.integer("trunk_facets").integer("branch_facets").integer("max_meshed_level").boolean("leaves")
      .boolean("leaf_single_quad").integer("fruit_subdivisions");
  return s;
}

ConfigSchema blockSchema() {
  ConfigSchema lod = detailKeys();
  lod.number("max_distance_m");
  ConfigSchema trellis;
  trellis.boolean("enabled").number("end_overhang_m");
  addStructureKeys("trellis", &trellis);
  ConfigSchema s;
  s.string("name").any("species").required().integer("rows").integer("plants_per_row").number("row_spacing_m")
      .number("plant_spacing_m").numbers("origin_m", 3).number("row_direction_deg").numbers("tier_heights_m")
      .number("scale_mean").number("scale_sigma").number("yaw_jitter_deg").number("position_jitter_m")
      .number("missing_probability").mapList("lods", lod).map("trellis", trellis);
  return s;
}

ConfigSchema sceneSchema() {
  ConfigSchema ground;
  ground.boolean("enabled").numbers("center_m", 2).numbers("size_m", 2).numbers("color", 3, ConfigRange::closed(0, 255));
  ConfigSchema import;
  import.string("file").required().string("species").numbers("origin_m", 3).number("yaw_deg").number("scale")
      .boolean("z_up");
  ConfigSchema s;
  s.string("name").required().number("seed").integer("build_threads").map("ground", ground)
      .mapList("blocks", blockSchema()).any("structures").mapList("imports", import);
  return s;
}

Rgb8 readColor(const YamlReader& r, const std::string& key, Rgb8 fallback) {
  if (!r.has(key)) return fallback;
  const std::vector<double> c = r.getDoubleList(key);
  if (c.size() != 3) r.fail(key, "a colour is a list of 3 values in [0, 255]");
  for (double v : c)
    if (v < 0.0 || v > 255.0) r.fail(key, "a colour is a list of 3 values in [0, 255]");
  return Rgb8{static_cast<std::uint8_t>(std::lround(c[0])), static_cast<std::uint8_t>(std::lround(c[1])),
              static_cast<std::uint8_t>(std::lround(c[2]))};
}

std::vector<SpeciesWeight> readSpecies(const YamlReader& r) {
  std::vector<SpeciesWeight> out;
  if (!r.has("species")) r.fail("species", "missing: a species name or a map {species: weight}");
  try {
    out.push_back({r.getString("species"), 1.0});
    return out;
  } catch (const ConfigError&) {
    // Not a scalar: a weighted mix.
  }
  const YamlReader mix = r.child("species");
  for (const std::string& name : mix.keys()) {
    const double w = mix.getDouble(name);
    if (!finitePositive(w)) mix.fail(name, "a species weight must be > 0");
    out.push_back({name, w});
  }
  if (out.empty()) r.fail("species", "the species mix is empty");
  return out;
}

PlantDetailParams readDetail(const YamlReader& r, PlantDetailParams d) {
  d.trunk_facets = r.getInt("trunk_facets", d.trunk_facets);
  d.branch_facets = r.getInt("branch_facets", d.branch_facets);
  d.max_meshed_level = r.getInt("max_meshed_level", d.max_meshed_level);
  d.leaves = r.getBool("leaves", d.leaves);
  d.leaf_single_quad = r.getBool("leaf_single_quad", d.leaf_single_quad);
  d.fruit_subdivisions = r.getInt("fruit_subdivisions", d.fruit_subdivisions);
  return d;
}

PlantBlockParams readBlock(const YamlReader& r, int index) {
  PlantBlockParams b;
  b.name = r.getString("name", "block" + std::to_string(index));
  b.species = readSpecies(r);
  b.rows = r.getInt("rows", b.rows);
  b.plants_per_row = r.getInt("plants_per_row", b.plants_per_row);
  b.row_spacing_m = r.getDouble("row_spacing_m", b.row_spacing_m);
  b.plant_spacing_m = r.getDouble("plant_spacing_m", b.plant_spacing_m);
  b.origin_m = r.getVector3("origin_m", b.origin_m);
  b.row_direction_deg = r.getDouble("row_direction_deg", b.row_direction_deg);
  if (r.has("tier_heights_m")) b.tier_heights_m = r.getDoubleList("tier_heights_m");
  b.scale_mean = r.getDouble("scale_mean", b.scale_mean);
  b.scale_sigma = r.getDouble("scale_sigma", b.scale_sigma);
  b.yaw_jitter_deg = r.getDouble("yaw_jitter_deg", b.yaw_jitter_deg);
  b.position_jitter_m = r.getDouble("position_jitter_m", b.position_jitter_m);
  b.missing_probability = r.getDouble("missing_probability", b.missing_probability);
  if (r.has("lods")) {
    PlantDetailParams previous;
    for (const YamlReader& lr : r.sequence("lods")) {
      SceneLodParams lod;
      lod.detail = readDetail(lr, previous);  // each LOD starts from the one before: list only what changes
      lod.max_distance_m = static_cast<float>(lr.getDouble("max_distance_m", 1e9));
      lr.throwIfInvalid(lod.detail.validate());
      previous = lod.detail;
      b.lods.push_back(lod);
    }
  }
  if (r.has("trellis")) {
    const YamlReader t = r.child("trellis");
    b.trellis.enabled = t.getBool("enabled", true);
    b.trellis.end_overhang_m = t.getDouble("end_overhang_m", b.trellis.end_overhang_m);
    b.trellis.trellis = loadTrellisParams(t);
    t.throwIfInvalid(b.trellis.validate());
  }
  return b;
}

StructureParams readStructure(const YamlReader& r) {
  StructureParams s;
  if (!r.has("type")) {
    // Which keys are valid depends on the type: without one, only a misspelt `type` can be named.
    for (const std::string& k : r.keys()) {
      const std::string reason = unknownKeyReason(k, {"type"});
      if (reason.find("did you mean") != std::string::npos) r.fail(k, reason);
    }
  }
  s.type = r.getString("type");
  ConfigSchema keys;
  keys.string("type").numbers("origin_m", 3).number("yaw_deg");
  const std::vector<std::string> types = structureTypeNames();
  if (std::find(types.begin(), types.end(), s.type) == types.end()) {
    std::string valid;
    for (const auto& t : types) valid += (valid.empty() ? "" : ", ") + t;
    r.fail("type", "unknown structure type '" + s.type + "'; valid types: " + valid);
  }
  addStructureKeys(s.type, &keys);
  keys.check(r);
  s.origin_m = r.getVector3("origin_m", s.origin_m);
  s.yaw_deg = r.getDouble("yaw_deg", s.yaw_deg);
  if (s.type == "greenhouse_frame") s.greenhouse_frame = loadGreenhouseFrameParams(r);
  if (s.type == "bench") s.bench = loadBenchParams(r);
  if (s.type == "strawberry_table") s.strawberry_table = loadStrawberryTableParams(r);
  if (s.type == "vertical_farm_rack") s.vertical_farm_rack = loadVerticalFarmRackParams(r);
  if (s.type == "trellis") s.trellis = loadTrellisParams(r);
  return s;
}

}  // namespace

std::string RowTrellisParams::validate() const {
  if (!enabled) return "";
  if (!(end_overhang_m >= 0.0) || !std::isfinite(end_overhang_m)) return "end_overhang_m must be >= 0";
  return trellis.validate();
}

std::string PlantBlockParams::validate() const {
  if (species.empty()) return "species: at least one species is needed";
  for (const auto& s : species) {
    if (s.species.empty()) return "species: empty species name";
    if (!finitePositive(s.weight)) return "species: weights must be > 0";
  }
  if (rows < 1) return "rows: must be >= 1";
  if (plants_per_row < 1) return "plants_per_row: must be >= 1";
  if (!finitePositive(row_spacing_m)) return "row_spacing_m: must be > 0";
  if (!finitePositive(plant_spacing_m)) return "plant_spacing_m: must be > 0";
  if (!origin_m.allFinite()) return "origin_m: must be finite";
  if (!std::isfinite(row_direction_deg)) return "row_direction_deg: must be finite";
  for (double h : tier_heights_m)
    if (!std::isfinite(h)) return "tier_heights_m: must be finite";
  if (!finitePositive(scale_mean)) return "scale_mean: must be > 0";
  if (!(scale_sigma >= 0.0) || !std::isfinite(scale_sigma)) return "scale_sigma: must be >= 0";
  if (scale_mean - 3.0 * scale_sigma <= 0.0) return "scale_sigma: scale_mean - 3 scale_sigma must stay > 0";
  if (!(yaw_jitter_deg >= 0.0 && yaw_jitter_deg <= 180.0)) return "yaw_jitter_deg: must be in [0, 180]";
  if (!(position_jitter_m >= 0.0) || !std::isfinite(position_jitter_m)) return "position_jitter_m: must be >= 0";
  if (!(missing_probability >= 0.0 && missing_probability < 1.0)) return "missing_probability: must be in [0, 1)";
  for (std::size_t i = 0; i < lods.size(); ++i) {
    const std::string reason = lods[i].detail.validate();
    if (!reason.empty()) return "lods[" + std::to_string(i) + "]: " + reason;
    if (!(lods[i].max_distance_m > 0.0f)) return "lods[" + std::to_string(i) + "]: max_distance_m must be > 0";
    if (i > 0 && !(lods[i].max_distance_m > lods[i - 1].max_distance_m))
      return "lods[" + std::to_string(i) + "]: max_distance_m must increase from one LOD to the next";
  }
  const std::string t = trellis.validate();
  if (!t.empty()) return "trellis: " + t;
  return "";
}

std::string StructureParams::validate() const {
  const std::vector<std::string> types = structureTypeNames();
  if (std::find(types.begin(), types.end(), type) == types.end()) return "type: unknown structure type '" + type + "'";
  if (!origin_m.allFinite()) return "origin_m: must be finite";
  if (!std::isfinite(yaw_deg)) return "yaw_deg: must be finite";
  std::string reason;
  if (type == "greenhouse_frame") reason = greenhouse_frame.validate();
  if (type == "bench") reason = bench.validate();
  if (type == "strawberry_table") reason = strawberry_table.validate();
  if (type == "vertical_farm_rack") reason = vertical_farm_rack.validate();
  if (type == "trellis") reason = trellis.validate();
  return reason.empty() ? "" : type + ": " + reason;
}

std::string ImportedMeshParams::validate() const {
  if (file.empty()) return "file: must not be empty";
  if (!origin_m.allFinite()) return "origin_m: must be finite";
  if (!std::isfinite(yaw_deg)) return "yaw_deg: must be finite";
  if (!finitePositive(scale)) return "scale: must be > 0";
  return "";
}

std::string GroundParams::validate() const {
  if (!enabled) return "";
  if (!center_m.allFinite()) return "center_m: must be finite";
  if (!(size_m.x() > 0.0 && size_m.y() > 0.0 && size_m.allFinite())) return "size_m: both extents must be > 0";
  return "";
}

std::string SceneParams::validate() const {
  if (name.empty()) return "name: must not be empty";
  const std::string g = ground.validate();
  if (!g.empty()) return "ground." + g;
  if (blocks.empty() && structures.empty() && imports.empty())
    return "blocks: a scene needs at least one block, structure or imported mesh";
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const std::string r = blocks[i].validate();
    if (!r.empty()) return "blocks[" + std::to_string(i) + "]." + r;
  }
  for (std::size_t i = 0; i < structures.size(); ++i) {
    const std::string r = structures[i].validate();
    if (!r.empty()) return "structures[" + std::to_string(i) + "]." + r;
  }
  for (std::size_t i = 0; i < imports.size(); ++i) {
    const std::string r = imports[i].validate();
    if (!r.empty()) return "imports[" + std::to_string(i) + "]." + r;
  }
  if (build_threads < 1) return "build_threads: must be >= 1";
  return "";
}

SceneParams loadSceneParams(const YamlReader& r) {
  sceneSchema().check(r);
  SceneParams p;
  p.name = r.getString("name");
  const double seed = r.getDouble("seed", 1.0);
  if (seed < 0.0 || seed != std::floor(seed) || seed > 9.0e15) r.fail("seed", "must be a non-negative integer");
  p.seed = static_cast<std::uint64_t>(seed);
  p.build_threads = r.getInt("build_threads", p.build_threads);
  if (r.has("ground")) {
    const YamlReader g = r.child("ground");
    p.ground.enabled = g.getBool("enabled", true);
    if (g.has("center_m")) {
      const std::vector<double> c = g.getDoubleList("center_m");
      if (c.size() != 2) g.fail("center_m", "must be [x, y]");
      p.ground.center_m = {c[0], c[1]};
    }
    if (g.has("size_m")) {
      const std::vector<double> s = g.getDoubleList("size_m");
      if (s.size() != 2) g.fail("size_m", "must be [x, y]");
      p.ground.size_m = {s[0], s[1]};
    }
    p.ground.color = readColor(g, "color", p.ground.color);
  }
  if (r.has("blocks")) {
    const std::vector<YamlReader> blocks = r.sequence("blocks");
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      PlantBlockParams b = readBlock(blocks[i], static_cast<int>(i));
      // Report a block's error under its own key prefix (e.g. blocks[0].row_spacing_m).
      blocks[i].throwIfInvalid(b.validate());
      p.blocks.push_back(std::move(b));
    }
  }
  if (r.has("structures")) {
    for (const YamlReader& sr : r.sequence("structures")) {
      StructureParams s = readStructure(sr);
      sr.throwIfInvalid(s.validate());
      p.structures.push_back(std::move(s));
    }
  }
  if (r.has("imports")) {
    const std::filesystem::path scene_dir = std::filesystem::path(r.file()).parent_path();
    for (const YamlReader& ir : r.sequence("imports")) {
      ImportedMeshParams m;
      m.file = ir.getString("file");
      m.species = ir.getString("species", m.species);
      m.origin_m = ir.getVector3("origin_m", m.origin_m);
      m.yaw_deg = ir.getDouble("yaw_deg", m.yaw_deg);
      m.scale = ir.getDouble("scale", m.scale);
      m.z_up = ir.getBool("z_up", m.z_up);
      std::filesystem::path path(m.file);
      if (path.is_relative()) path = scene_dir / path;
      m.file = path.string();
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) ir.fail("file", "mesh file not found: " + m.file);
      ir.throwIfInvalid(m.validate());
      p.imports.push_back(std::move(m));
    }
  }
  throwIfInvalid(p.validate(), r.file());
  return p;
}

std::vector<std::string> sceneNames(const std::string& scenes_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!std::filesystem::is_directory(scenes_dir, ec)) return names;
  for (const auto& e : std::filesystem::directory_iterator(scenes_dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string sceneFileDigest(const std::string& path) {
  ContentDigest digest;
  if (!digest.addFile(path)) throw ConfigError(path, "", "cannot read the scene file");
  return "fnv1a64:" + digest.hex();
}

std::string resolveScenePath(const std::string& name_or_path, const std::string& scenes_dir) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 && name_or_path.substr(name_or_path.size() - 5) == ".yaml");
  const std::string path = is_path ? name_or_path : scenes_dir + "/" + name_or_path + ".yaml";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    std::string known;
    for (const auto& n : sceneNames(scenes_dir)) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError(path, "", "scene file not found; pre-built scenes in " + scenes_dir + ": " +
                                    (known.empty() ? "(none)" : known));
  }
  return path;
}

}  // namespace agri_fly
