// Weber-Penn species parameters: validation and the species-file loader.
#include <cmath>
#include <set>
#include <sstream>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/weber_penn.h"
#include "structural_builder.h"

namespace agri_fly {
namespace {

using structural::OptionalField;
using structural::readOptionalFields;

const char* const kLeafShapeNames[] = {"elliptic", "lanceolate", "ovate", "obovate", "linear", "round"};
constexpr int kLeafShapeCount = 6;

bool finite(double v) { return std::isfinite(v); }

std::string levelReason(int i, const WeberPennLevelParams& l) {
  const std::string k = "level[" + std::to_string(i) + "].";
  const double values[] = {l.length, l.length_v, l.taper, l.seg_splits, l.split_angle_deg, l.split_angle_v_deg,
                           l.curve_deg, l.curve_back_deg, l.curve_v_deg, l.down_angle_deg, l.down_angle_v_deg,
                           l.rotate_deg, l.rotate_v_deg, l.branches};
  for (double v : values)
    if (!finite(v)) return k + "*: values must be finite";
  if (l.length < 0.0) return k + "length: must be >= 0";
  if (l.length_v < 0.0) return k + "length_v: must be >= 0";
  if (l.taper < 0.0 || l.taper > 3.0) return k + "taper: must be in [0, 3]";
  if (l.seg_splits < 0.0 || l.seg_splits > 10.0) return k + "seg_splits: must be in [0, 10]";
  if (l.split_angle_v_deg < 0.0) return k + "split_angle_v_deg: must be >= 0";
  if (l.curve_res < 1 || l.curve_res > 200) return k + "curve_res: must be in [1, 200]";
  if (l.rotate_v_deg < 0.0) return k + "rotate_v_deg: must be >= 0";
  if (l.branches < 0.0 || l.branches > 5000.0) return k + "branches: must be in [0, 5000]";
  return "";
}

// Typos in a species file would otherwise silently fall back to defaults.
void rejectUnknownKeys(const YamlReader& r, const std::string& map_key, const std::set<std::string>& known) {
  for (const std::string& k : r.keys(map_key)) {
    if (known.count(k)) continue;
    r.fail(map_key.empty() ? k : map_key + "." + k, unknownKeyReason(k, {known.begin(), known.end()}));
  }
}

/// The keys of `fields` and `extra`.
std::set<std::string> keysOf(const std::vector<OptionalField>& fields, std::set<std::string> extra = {}) {
  for (const OptionalField& f : fields) extra.insert(f.key);
  return extra;
}

/// The map `map_key` of `f` (when present): no unknown keys, then its fields.
void readOptionalMap(const YamlReader& f, const std::string& map_key, const std::vector<OptionalField>& fields) {
  if (!f.has(map_key)) return;
  rejectUnknownKeys(f, map_key, keysOf(fields));
  readOptionalFields(f.child(map_key), fields);
}

}  // namespace

std::string WeberPennParams::validate() const {
  if (shape < 0 || shape > 8) return "shape: must be 0..8";
  if (!finite(base_size) || base_size < 0.0 || base_size >= 1.0) return "base_size: must be in [0, 1)";
  if (base_splits < 0 || base_splits > 64) return "base_splits: must be in [0, 64]";
  if (!finite(base_split_size) || base_split_size < 0.0 || base_split_size >= 1.0)
    return "base_split_size: must be in [0, 1)";
  if (!finite(scale_m) || scale_m <= 0.0) return "scale_m: must be > 0";
  if (!finite(scale_v_m) || scale_v_m < 0.0 || scale_v_m >= scale_m) return "scale_v_m: must be in [0, scale_m)";
  if (!finite(ratio) || ratio <= 0.0) return "ratio: must be > 0";
  if (!finite(ratio_power)) return "ratio_power: must be finite";
  if (lobes < 0 || lobes > 64) return "lobes: must be in [0, 64]";
  if (!finite(lobe_depth) || lobe_depth < 0.0 || lobe_depth >= 1.0) return "lobe_depth: must be in [0, 1)";
  if (!finite(flare) || flare < 0.0) return "flare: must be >= 0";
  if (levels < 1 || levels > 8) return "levels: must be in [1, 8]";
  if (!finite(trunk_scale) || trunk_scale <= 0.0) return "trunk_scale: must be > 0";
  if (!finite(trunk_scale_v) || trunk_scale_v < 0.0 || trunk_scale_v >= trunk_scale)
    return "trunk_scale_v: must be in [0, trunk_scale)";
  if (!finite(attraction_up)) return "attraction_up: must be finite";
  if (!finite(prune_ratio) || prune_ratio < 0.0 || prune_ratio > 1.0) return "prune.ratio: must be in [0, 1]";
  if (!finite(prune_width) || prune_width <= 0.0) return "prune.width: must be > 0";
  if (!finite(prune_width_peak) || prune_width_peak <= 0.0 || prune_width_peak >= 1.0)
    return "prune.width_peak: must be in (0, 1)";
  if (!finite(prune_power_low) || prune_power_low < 0.0) return "prune.power_low: must be >= 0";
  if (!finite(prune_power_high) || prune_power_high < 0.0) return "prune.power_high: must be >= 0";
  for (int i = 0; i < 4; ++i) {
    const std::string reason = levelReason(i, level[i]);
    if (!reason.empty()) return reason;
  }
  if (level[0].length <= 0.0) return "level[0].length: the trunk length fraction must be > 0";
  if (level[0].length_v >= level[0].length) return "level[0].length_v: must be < level[0].length";
  if (!finite(leaves) || std::abs(leaves) > 10000.0) return "leaves.count: must be finite, |count| <= 10000";
  if (leaf_shape < 0 || leaf_shape >= kLeafShapeCount) return "leaves.shape: unknown leaf shape";
  if (!finite(leaf_scale_m) || leaf_scale_m <= 0.0) return "leaves.scale_m: must be > 0";
  if (!finite(leaf_scale_x) || leaf_scale_x <= 0.0) return "leaves.scale_x: must be > 0";
  if (!finite(leaf_bend) || leaf_bend < 0.0 || leaf_bend > 1.0) return "leaves.bend: must be in [0, 1]";
  if (!finite(leaf_quality) || leaf_quality <= 0.0) return "leaves.quality: must be > 0";
  if (!finite(leaf_droop) || leaf_droop < 0.0 || leaf_droop > 1.0) return "leaves.droop: must be in [0, 1]";
  if (fruit.count < 0 || fruit.count > 100000) return "fruit.count: must be in [0, 100000]";
  if (!finite(fruit.per_stem) || fruit.per_stem < 0.0 || fruit.per_stem > 100.0)
    return "fruit.per_stem: must be in [0, 100]";
  if (!finite(fruit.radius_m) || fruit.radius_m <= 0.0) return "fruit.radius_m: must be > 0";
  if (!finite(fruit.elongation) || fruit.elongation <= 0.0) return "fruit.elongation: must be > 0";
  if (!finite(fruit.stalk_m) || fruit.stalk_m < 0.0) return "fruit.stalk_m: must be >= 0";
  return "";
}

WeberPennParams loadWeberPennSpecies(const YamlReader& f) {
  WeberPennParams p;
  const std::string model = f.getString("model");
  if (model != "weber_penn") f.fail("model", "expected 'weber_penn' for a Weber-Penn tree, got '" + model + "'");
  // The top-level keys read in order after `species` (prune, level, leaves, fruit, wood_color follow).
  const std::vector<OptionalField> tree = {{"shape", &p.shape},
                                           {"base_size", &p.base_size},
                                           {"base_splits", &p.base_splits},
                                           {"base_split_size", &p.base_split_size},
                                           {"scale_m", &p.scale_m},
                                           {"scale_v_m", &p.scale_v_m},
                                           {"ratio", &p.ratio},
                                           {"ratio_power", &p.ratio_power},
                                           {"lobes", &p.lobes},
                                           {"lobe_depth", &p.lobe_depth},
                                           {"flare", &p.flare},
                                           {"levels", &p.levels},
                                           {"trunk_scale", &p.trunk_scale},
                                           {"trunk_scale_v", &p.trunk_scale_v},
                                           {"attraction_up", &p.attraction_up}};
  rejectUnknownKeys(f, "",
                    keysOf(tree, {"model", "species", "description", "source", "expected", "prune", "level", "leaves",
                                  "fruit", "wood_color"}));
  p.species = f.getString("species", p.species);
  readOptionalFields(f, tree);
  readOptionalMap(f, "prune",
                  {{"ratio", &p.prune_ratio},
                   {"width", &p.prune_width},
                   {"width_peak", &p.prune_width_peak},
                   {"power_low", &p.prune_power_low},
                   {"power_high", &p.prune_power_high}});
  const std::vector<YamlReader> levels = f.sequence("level");
  if (levels.size() != 4) f.fail("level", "expected 4 entries (levels 0..3, the paper's n = 0..3), got " +
                                              std::to_string(levels.size()));
  for (int i = 0; i < 4; ++i) {
    WeberPennLevelParams& q = p.level[i];
    const std::vector<OptionalField> level = {{"length", &q.length},
                                              {"length_v", &q.length_v},
                                              {"taper", &q.taper},
                                              {"seg_splits", &q.seg_splits},
                                              {"split_angle_deg", &q.split_angle_deg},
                                              {"split_angle_v_deg", &q.split_angle_v_deg},
                                              {"curve_res", &q.curve_res},
                                              {"curve_deg", &q.curve_deg},
                                              {"curve_back_deg", &q.curve_back_deg},
                                              {"curve_v_deg", &q.curve_v_deg},
                                              {"down_angle_deg", &q.down_angle_deg},
                                              {"down_angle_v_deg", &q.down_angle_v_deg},
                                              {"rotate_deg", &q.rotate_deg},
                                              {"rotate_v_deg", &q.rotate_v_deg},
                                              {"branches", &q.branches}};
    rejectUnknownKeys(levels[i], "", keysOf(level));
    readOptionalFields(levels[i], level);
  }
  if (f.has("leaves")) {
    rejectUnknownKeys(f, "leaves", {"count", "shape", "scale_m", "scale_x", "bend", "quality", "droop", "color"});
    const YamlReader lv = f.child("leaves");
    p.leaves = lv.getDouble("count", p.leaves);
    if (lv.has("shape")) {
      const std::string shape = lv.getString("shape");
      p.leaf_shape = -1;
      std::string valid;
      for (int i = 0; i < kLeafShapeCount; ++i) {
        if (shape == kLeafShapeNames[i]) p.leaf_shape = i;
        valid += (i ? ", " : "") + std::string(kLeafShapeNames[i]);
      }
      if (p.leaf_shape < 0) lv.fail("shape", "unknown leaf shape '" + shape + "' (valid: " + valid + ")");
    }
    p.leaf_scale_m = lv.getDouble("scale_m", p.leaf_scale_m);
    p.leaf_scale_x = lv.getDouble("scale_x", p.leaf_scale_x);
    p.leaf_bend = lv.getDouble("bend", p.leaf_bend);
    p.leaf_quality = lv.getDouble("quality", p.leaf_quality);
    p.leaf_droop = lv.getDouble("droop", p.leaf_droop);
    readOptionalFields(lv, {{"color", &p.leaf_color}});
  }
  readOptionalMap(f, "fruit",
                  {{"type", &p.fruit.type},
                   {"count", &p.fruit.count},
                   {"per_stem", &p.fruit.per_stem},
                   {"radius_m", &p.fruit.radius_m},
                   {"elongation", &p.fruit.elongation},
                   {"stalk_m", &p.fruit.stalk_m},
                   {"color", &p.fruit.color}});
  readOptionalFields(f, {{"wood_color", &p.wood_color}});
  return p;
}

}  // namespace agri_fly
