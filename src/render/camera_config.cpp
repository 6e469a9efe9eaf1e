#include "agri_fly/render/camera_config.h"

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/random.h"
#include "agri_fly/common/solar_position.h"
#include "agri_fly/common/timing_contract.h"
#include "agri_fly/common/yaml_reader.h"

namespace agri_fly {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

std::string CameraConfig::validate() const {
  std::string why = intrinsics.validate();
  if (!why.empty()) return why;
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) return "rate_hz must be > 0";
  if (!position_m.allFinite() || !rpy_rad.allFinite()) return "mount position and rpy must be finite";
  if (!rgb && !depth && !instance) return "camera produces no output (rgb, depth and instance all false)";
  why = effects.validate();
  if (!why.empty()) return "effects: " + why;
  why = exposure.validate();
  if (!why.empty()) return "exposure: " + why;
  return "";
}

const CameraConfig* RendererConfig::find(const std::string& name) const {
  for (const auto& c : cameras) {
    if (c.intrinsics.name == name) return &c;
  }
  return nullptr;
}

std::string RendererConfig::validate() const {
  if (!(std::isfinite(tick_s) && tick_s > 0.0)) return "tick_s must be > 0";
  std::string why = renderer.validate();
  if (!why.empty()) return "renderer: " + why;
  if (cameras.empty()) return "no cameras";
  std::set<std::string> names;
  for (const auto& c : cameras) {
    why = c.validate();
    if (!why.empty()) return "camera '" + c.intrinsics.name + "': " + why;
    if (!names.insert(c.intrinsics.name).second) return "duplicate camera name '" + c.intrinsics.name + "'";
    if (c.rate_hz * tick_s > 1.0) return "camera '" + c.intrinsics.name + "': rate_hz exceeds the tick rate";
  }
  return "";
}

namespace {

// The keys of an effects map over `e` (a preset's figures or the defaults).
SensorEffectsParams readEffects(const YamlReader& y, SensorEffectsParams e) {
  e.depth_noise_sigma_const_m = y.getDouble("depth_noise_sigma_const_m", e.depth_noise_sigma_const_m);
  e.depth_noise_sigma_at_1m_m = y.getDouble("depth_noise_sigma_at_1m_m", e.depth_noise_sigma_at_1m_m);
  e.depth_stereo_baseline_m = y.getDouble("depth_stereo_baseline_m", e.depth_stereo_baseline_m);
  e.depth_subpixel_rms_px = y.getDouble("depth_subpixel_rms_px", e.depth_subpixel_rms_px);
  e.depth_min_structure_px = y.getDouble("depth_min_structure_px", e.depth_min_structure_px);
  e.depth_min_range_m = y.getDouble("depth_min_range_m", e.depth_min_range_m);
  e.depth_max_range_m = y.getDouble("depth_max_range_m", e.depth_max_range_m);
  e.depth_edge_hole_probability = y.getDouble("depth_edge_hole_probability", e.depth_edge_hole_probability);
  e.depth_edge_relative_step = y.getDouble("depth_edge_relative_step", e.depth_edge_relative_step);
  e.depth_blur_sigma_px = y.getDouble("depth_blur_sigma_px", e.depth_blur_sigma_px);
  e.rgb_noise_sigma = y.getDouble("rgb_noise_sigma", e.rgb_noise_sigma);
  e.rgb_blur_sigma_px = y.getDouble("rgb_blur_sigma_px", e.rgb_blur_sigma_px);
  throwIfInvalid(e.validate(), y.file(), y.prefix());
  return e;
}

std::string presetNames(const std::map<std::string, SensorEffectsParams>& presets) {
  std::string names;
  for (const auto& kv : presets) names += (names.empty() ? "" : ", ") + kv.first;
  return names.empty() ? "none" : names;
}

// A camera's `effects`: the preset it names (if any), then its own keys over it.
SensorEffectsParams loadEffects(const YamlReader& y, const std::map<std::string, SensorEffectsParams>& presets,
                                std::string* preset_name) {
  SensorEffectsParams base;
  if (y.has("preset")) {
    *preset_name = y.getString("preset");
    const auto it = presets.find(*preset_name);
    if (it == presets.end())
      y.fail("preset", "unknown preset '" + *preset_name + "' (effects_presets has: " + presetNames(presets) + ")");
    base = it->second;
  }
  return readEffects(y, base);
}

CameraConfig loadCamera(const YamlReader& y, const std::map<std::string, SensorEffectsParams>& presets) {
  CameraConfig c;
  PinholeCameraParams& k = c.intrinsics;
  k.name = y.getString("name");
  if (k.name.empty()) y.fail("name", "must not be empty");
  k.width_px = y.getInt("width_px");
  k.height_px = y.getInt("height_px");
  if (k.width_px <= 0) y.fail("width_px", "must be > 0 (got " + std::to_string(k.width_px) + ")");
  if (k.height_px <= 0) y.fail("height_px", "must be > 0 (got " + std::to_string(k.height_px) + ")");
  if (y.has("hfov_deg")) {
    if (y.has("fx_px")) y.fail("fx_px", "give either hfov_deg or fx_px/fy_px/cx_px/cy_px, not both");
    const double hfov = y.getDouble("hfov_deg");
    if (!k.setHorizontalFov(hfov)) {
      std::ostringstream s;
      s << "must be in (0, 180) deg (got " << hfov << ")";
      y.fail("hfov_deg", s.str());
    }
  } else {
    k.fx_px = y.getDouble("fx_px");
    k.fy_px = y.getDouble("fy_px", k.fx_px);
    k.cx_px = y.getDouble("cx_px", 0.5 * k.width_px - 0.5);
    k.cy_px = y.getDouble("cy_px", 0.5 * k.height_px - 0.5);
    if (!(k.fx_px > 0.0)) y.fail("fx_px", "must be > 0");
    if (!(k.fy_px > 0.0)) y.fail("fy_px", "must be > 0");
  }
  k.near_m = y.getDouble("near_m", k.near_m);
  k.far_m = y.getDouble("far_m", k.far_m);
  k.clip_near_m = y.getDouble("clip_near_m", std::min(k.clip_near_m, k.near_m));
  k.view_distance_m = y.getDouble("view_distance_m", std::max(k.view_distance_m, k.far_m));
  c.rate_hz = y.getDouble("rate_hz");
  if (!(c.rate_hz > 0.0)) y.fail("rate_hz", "must be > 0");
  c.position_m = y.getVector3("position_m", c.position_m);
  if (y.has("rpy_deg")) {
    c.rpy_rad = y.getVector3("rpy_deg") * (kPi / 180.0);
  } else {
    c.rpy_rad = y.getVector3("rpy_rad", c.rpy_rad);
  }
  c.frame_id = y.getString("frame_id", "");
  c.rgb = y.getBool("rgb", c.rgb);
  c.depth = y.getBool("depth", c.depth);
  c.instance = y.getBool("instance", c.instance);
  c.dataset = y.getBool("dataset", c.dataset);
  c.full_detail = y.getBool("full_detail", c.dataset);
  if (y.has("effects")) c.effects = loadEffects(y.child("effects"), presets, &c.effects_preset);
  if (y.has("exposure")) {
    const YamlReader e = y.child("exposure");
    const std::string mode = e.getString("mode", "fixed");
    if (mode != "fixed" && mode != "auto") e.fail("mode", "must be fixed or auto (got '" + mode + "')");
    ExposureParams& x = c.exposure;
    x.automatic = mode == "auto";
    const std::pair<const char*, double*> fields[] = {{"ev", &x.ev},
                                                      {"target_luminance", &x.target_luminance},
                                                      {"adaptation_rate", &x.adaptation_rate},
                                                      {"min_ev", &x.min_ev},
                                                      {"max_ev", &x.max_ev}};
    for (const auto& [key, field] : fields) *field = e.getDouble(key, *field);
    throwIfInvalid(x.validate(), y.file(), e.prefix());
  }
  throwIfInvalid(c.validate(), y.file(), y.prefix());
  return c;
}

}  // namespace

namespace {
// An effects map without a preset of its own (a preset, or a camera's effects before `preset`).
ConfigSchema effectsPresetSchema() {
  ConfigSchema effects;
  effects.number("depth_noise_sigma_const_m").number("depth_noise_sigma_at_1m_m").number("depth_edge_hole_probability")
      .number("depth_edge_relative_step").number("depth_blur_sigma_px").number("rgb_noise_sigma")
      .number("rgb_blur_sigma_px").number("depth_stereo_baseline_m").number("depth_subpixel_rms_px")
      .number("depth_min_structure_px").number("depth_min_range_m").number("depth_max_range_m");
  return effects;
}

// Names and types (and the ranges no validate() covers); cross-key rules stay in the loaders.
ConfigSchema camerasSchema() {
  ConfigSchema effects = effectsPresetSchema();
  effects.string("preset");
  ConfigSchema presets;  // names are data; each is checked against effectsPresetSchema by the loader
  presets.openKeys();
  ConfigSchema exposure;
  exposure.string("mode").number("ev").number("target_luminance").number("adaptation_rate").number("min_ev").number("max_ev");
  ConfigSchema camera;
  camera.string("name").required().number("rate_hz", ConfigRange::positive()).required()
      .integer("width_px", ConfigRange::positive()).required().integer("height_px", ConfigRange::positive()).required()
      .number("hfov_deg").number("fx_px").number("fy_px").number("cx_px").number("cy_px").number("near_m")
      .number("far_m").number("clip_near_m").number("view_distance_m").numbers("position_m", 3)
      .numbers("rpy_deg", 3).numbers("rpy_rad", 3).string("frame_id").boolean("rgb").boolean("depth")
      .boolean("instance").boolean("dataset").boolean("full_detail").map("effects", effects).map("exposure", exposure);
  ConfigSchema thinned;
  thinned.number("from_distance_m").required().number("leaf_keep_fraction", {0.0, 1.0, true, false}).required()
      .boolean("octahedral_fruit");
  ConfigSchema sun;
  sun.number("latitude_deg", ConfigRange::closed(-90, 90)).required().number("longitude_deg", ConfigRange::closed(-180, 180)).required()
      .string("time").required();
  ConfigSchema sky;
  sky.numbers("zenith_color", 3, ConfigRange::closed(0, 255)).numbers("horizon_color", 3, ConfigRange::closed(0, 255))
      .number("zenith_luminance", ConfigRange::positive()).number("visibility_m", ConfigRange::positive())
      .number("rayleigh_optical_depth", ConfigRange::nonNegative());
  ConfigSchema renderer;
  renderer.numbers("sun_direction", 3).map("sun", sun).boolean("sky_model").map("sky", sky).number("ambient").number("diffuse").number("leaf_transmittance", ConfigRange::closed(0, 1)).numbers("sky_color", 3, ConfigRange::closed(0, 255))
      .boolean("frustum_culling").boolean("level_of_detail").integer("llvmpipe_threads").number("lod_distance_scale")
      .number("cull_cell_size_m").integer("raster_flush_triangles").integer("shadow_map_size_px", ConfigRange::nonNegative()).boolean("ambient_occlusion")
      .mapList("thinned_lods", thinned);
  ConfigSchema s;
  ConfigSchema dataset;
  dataset.strings("annotate");
  s.number("tick_s", ConfigRange::positive()).integer("seed", ConfigRange::nonNegative()).map("renderer", renderer)
      .map("dataset", dataset).mapList("cameras", camera).required().map("effects_presets", presets);
  return s;
}

// The [r, g, b] colour at `key` (components 0..255), or `fallback` when the key is absent.
Rgb8 rgbOr(const YamlReader& r, const char* key, Rgb8 fallback) {
  if (!r.has(key)) return fallback;
  const std::vector<double> c = r.getDoubleList(key);
  if (c.size() != 3) r.fail(key, "must be [r, g, b] in 0..255");
  for (double v : c) {
    if (!(v >= 0.0 && v <= 255.0)) r.fail(key, "components must be in 0..255");
  }
  return Rgb8{static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]), static_cast<std::uint8_t>(c[2])};
}

}  // namespace

Eigen::Vector3f sunDirection(const SunPlaceAndTime& sun) {
  const SolarPosition at = solarPosition(sun.latitude_deg, sun.longitude_deg, parseIso8601Utc(sun.time));
  if (!(at.elevation_deg > 0.0)) {
    std::ostringstream why;
    why << "the sun is below the horizon at " << sun.time << " (elevation " << at.elevation_deg
        << " deg at latitude " << sun.latitude_deg << ", longitude " << sun.longitude_deg << "): give a daytime";
    throw std::invalid_argument(why.str());
  }
  // The world frame's axes are east, north, up (REP 103), as the GPS model's origin has them.
  return at.towardsSunEnu().cast<float>();
}

RendererConfig loadRendererConfig(const YamlReader& y) {
  camerasSchema().check(y);
  RendererConfig cfg;
  cfg.tick_s = y.getDouble("tick_s", cfg.tick_s);
  if (!(cfg.tick_s > 0.0)) y.fail("tick_s", "must be > 0");
  const int seed = y.getInt("seed", static_cast<int>(cfg.seed));
  if (seed < 0) y.fail("seed", "must be >= 0");
  cfg.seed = static_cast<std::uint64_t>(seed);
  if (y.has("renderer")) {
    const YamlReader r = y.child("renderer");
    RendererParams& p = cfg.renderer;
    p.sun_direction = r.getVector3("sun_direction", p.sun_direction.cast<double>()).cast<float>();
    if (r.has("sun")) {
      if (r.has("sun_direction")) r.fail("sun", "give either sun (a place and a time) or sun_direction, not both");
      const YamlReader sun = r.child("sun");
      SunPlaceAndTime place{sun.getDouble("latitude_deg"), sun.getDouble("longitude_deg"), sun.getString("time")};
      try {
        p.sun_direction = sunDirection(place);
      } catch (const std::invalid_argument& e) {
        sun.fail("time", e.what());
      }
      cfg.sun = place;
    }
    p.ambient = static_cast<float>(r.getDouble("ambient", p.ambient));
    p.diffuse = static_cast<float>(r.getDouble("diffuse", p.diffuse));
    p.leaf_transmittance = static_cast<float>(r.getDouble("leaf_transmittance", p.leaf_transmittance));
    p.sky_color = rgbOr(r, "sky_color", p.sky_color);
    p.sky_model = r.getBool("sky_model", p.sky_model);
    if (r.has("sky")) {
      const YamlReader sky = r.child("sky");
      p.sky.zenith_color = rgbOr(sky, "zenith_color", p.sky.zenith_color);
      p.sky.horizon_color = rgbOr(sky, "horizon_color", p.sky.horizon_color);
      p.sky.zenith_luminance = static_cast<float>(sky.getDouble("zenith_luminance", p.sky.zenith_luminance));
      p.sky.visibility_m = static_cast<float>(sky.getDouble("visibility_m", p.sky.visibility_m));
      p.sky.rayleigh_optical_depth = static_cast<float>(sky.getDouble("rayleigh_optical_depth", p.sky.rayleigh_optical_depth));
    }
    p.frustum_culling = r.getBool("frustum_culling", p.frustum_culling);
    p.level_of_detail = r.getBool("level_of_detail", p.level_of_detail);
    p.llvmpipe_threads = r.getInt("llvmpipe_threads", p.llvmpipe_threads);
    p.lod_distance_scale = static_cast<float>(r.getDouble("lod_distance_scale", p.lod_distance_scale));
    p.cull_cell_size_m = static_cast<float>(r.getDouble("cull_cell_size_m", p.cull_cell_size_m));
    p.raster_flush_triangles = r.getInt("raster_flush_triangles", p.raster_flush_triangles);
    p.shadow_map_size_px = r.getInt("shadow_map_size_px", p.shadow_map_size_px);
    p.ambient_occlusion = r.getBool("ambient_occlusion", p.ambient_occlusion);
    if (p.shadow_map_size_px != 0 && (p.shadow_map_size_px < 64 || p.shadow_map_size_px > 16384))
      r.fail("shadow_map_size_px", "must be 0 (no shadows) or in [64, 16384]");
    if (r.has("thinned_lods")) {
      p.thinned_lods.clear();
      for (const YamlReader& t : r.sequence("thinned_lods")) {
        ThinnedLodParams level;
        level.from_distance_m = static_cast<float>(t.getDouble("from_distance_m"));
        level.leaf_keep_fraction = static_cast<float>(t.getDouble("leaf_keep_fraction"));
        level.octahedral_fruit = t.getBool("octahedral_fruit", level.octahedral_fruit);
        if (!(level.leaf_keep_fraction > 0.0f && level.leaf_keep_fraction <= 1.0f)) {
          t.fail("leaf_keep_fraction", "must be in (0, 1]");
        }
        p.thinned_lods.push_back(level);
      }
    }
    throwIfInvalid(p.validate(), y.file(), r.prefix());
  }
  if (y.has("dataset.annotate")) {
    cfg.dataset_annotate.clear();
    for (const YamlReader& a : y.sequence("dataset.annotate")) {
      const std::string what = a.getString("");
      if (what != "fruit" && what != "trunk" && what != "branch" && what != "leaf") {
        y.fail("dataset.annotate", "unknown '" + what + "' (fruit, trunk, branch, leaf)");
      }
      cfg.dataset_annotate.push_back(what);
    }
  }
  if (y.has("effects_presets")) {
    for (const std::string& name : y.keys("effects_presets")) {
      const YamlReader preset = y.child("effects_presets").child(name);
      effectsPresetSchema().check(preset);
      cfg.effects_presets[name] = readEffects(preset, SensorEffectsParams());
    }
  }
  const std::vector<YamlReader> cams = y.sequence("cameras");
  if (cams.empty()) y.fail("cameras", "needs at least one camera");
  for (const auto& c : cams) {
    cfg.cameras.push_back(loadCamera(c, cfg.effects_presets));
    for (std::size_t i = 0; i + 1 < cfg.cameras.size(); ++i) {
      if (cfg.cameras[i].intrinsics.name == cfg.cameras.back().intrinsics.name) {
        c.fail("name", "duplicate camera name '" + cfg.cameras.back().intrinsics.name + "'");
      }
    }
  }
  throwIfInvalid(cfg.validate(), y.file());
  return cfg;
}

std::string selectEffectsPreset(RendererConfig* config, const std::string& camera, const std::string& preset) {
  const auto it = config->effects_presets.find(preset);
  if (it == config->effects_presets.end())
    return "unknown preset '" + preset + "' (effects_presets has: " + presetNames(config->effects_presets) + ")";
  for (CameraConfig& c : config->cameras) {
    if (c.intrinsics.name != camera) continue;
    c.effects = it->second;
    c.effects_preset = preset;
    return "";
  }
  return "no camera '" + camera + "'";
}

std::uint64_t frameNoiseSeed(std::uint64_t config_seed, std::size_t camera_index, std::int64_t tick) {
  return Random::deriveSeed(Random::deriveSeed(config_seed, camera_index), static_cast<std::uint64_t>(tick));
}

void checkRendererTiming(const RendererConfig& config, const TimingContract& timing, const std::string& file) {
  timing.require("tick_s", config.tick_s, file, "tick_s");
  for (std::size_t i = 0; i < config.cameras.size(); ++i)
    if (config.cameras[i].intrinsics.name == timing.depth_camera)
      timing.require("depth_rate_hz", config.cameras[i].rate_hz, file, "cameras[" + std::to_string(i) + "].rate_hz");
}

}  // namespace agri_fly
