// Structure params (structures.h): validation, loading from a scene's structure map through one
// field table per type (which also gives the scene schema its keys), and the dispatch by type.
// The generators are in structure_geometry.cpp.
#include "agri_fly/plants/structures.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/yaml_reader.h"
#include "structural_builder.h"

namespace agri_fly {

using structural::Checker;
using structural::OptionalField;
using structural::readOptionalFields;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Evenly spaced count >= 2 stations over `length` no further apart than `max_spacing`.
int stationCount(double length, double max_spacing) {
  if (!(length > 0.0) || !(max_spacing > 0.0)) return 2;
  return std::max(2, static_cast<int>(std::ceil(length / max_spacing - 1e-9)) + 1);
}

/// The schema of the fields: numbers, then integers, then colours.
void addFieldKeys(const std::vector<OptionalField>& fields, ConfigSchema* schema) {
  for (const OptionalField& f : fields)
    if (f.number) schema->number(f.key);
  for (const OptionalField& f : fields)
    if (f.integer) schema->integer(f.key);
  for (const OptionalField& f : fields)
    if (f.color) schema->numbers(f.key, 3, ConfigRange::closed(0, 255));
}

/// validate() reasons start with the field name, which is also the YAML key here.
void throwIfBad(const YamlReader& r, const std::string& reason) {
  if (reason.empty()) return;
  r.fail(reason.substr(0, reason.find(' ')), reason);
}

}  // namespace

// ================================================================================================
// Trellis

std::string TrellisParams::validate() const {
  Checker c;
  c.positive("row_length_m", row_length_m)
      .positive("post_spacing_m", post_spacing_m)
      .positive("post_height_m", post_height_m)
      .positive("post_radius_m", post_radius_m)
      .positive("end_post_radius_m", end_post_radius_m)
      .positive("wire_radius_m", wire_radius_m)
      .positive("crossarm_width_m", crossarm_width_m)
      .check(row_length_m / std::max(post_spacing_m, 1e-9) <= 10000.0, "post_spacing_m",
             "gives more than 10000 posts", post_spacing_m);
  if (!c.reason().empty()) return c.reason();
  for (std::size_t i = 0; i < wires.size(); ++i) {
    const auto& w = wires[i];
    if (!(w.height_m > 0.0) || !(w.height_m <= post_height_m))
      return "wires[" + std::to_string(i) + "].height_m must be in (0, post_height_m]";
    if (!std::isfinite(w.lateral_offset_m) || std::abs(w.lateral_offset_m) > 2.0)
      return "wires[" + std::to_string(i) + "].lateral_offset_m must be finite and within +-2 m";
  }
  return "";
}

int TrellisParams::postCount() const { return stationCount(row_length_m, post_spacing_m); }

namespace {
/// The plain keys (wires and wire_heights_m are read apart).
std::vector<OptionalField> fieldsOf(TrellisParams* p) {
  return {{"row_length_m", &p->row_length_m},
          {"post_spacing_m", &p->post_spacing_m},
          {"post_height_m", &p->post_height_m},
          {"post_radius_m", &p->post_radius_m},
          {"end_post_radius_m", &p->end_post_radius_m},
          {"wire_radius_m", &p->wire_radius_m},
          {"crossarm_width_m", &p->crossarm_width_m},
          {"post_color", &p->post_color},
          {"wire_color", &p->wire_color}};
}
}  // namespace

TrellisParams loadTrellisParams(const YamlReader& r) {
  TrellisParams p;
  readOptionalFields(r, fieldsOf(&p));
  if (r.has("wire_heights_m")) {
    // Shorthand: centred wires at these heights (no catch-wire pairs).
    if (r.has("wires")) r.fail("wire_heights_m", "give either wires or wire_heights_m, not both");
    p.wires.clear();
    for (double h : r.getDoubleList("wire_heights_m")) p.wires.push_back(TrellisWire{h, 0.0});
    const std::string reason = p.validate();
    if (reason.rfind("wires[", 0) == 0) r.fail("wire_heights_m", reason);
  }
  if (r.has("wires")) {
    p.wires.clear();
    for (const YamlReader& w : r.sequence("wires")) {
      TrellisWire wire;
      wire.height_m = w.getDouble("height_m");
      wire.lateral_offset_m = w.getDouble("lateral_offset_m", 0.0);
      p.wires.push_back(wire);
    }
  }
  const std::string reason = p.validate();
  if (reason.rfind("wires[", 0) == 0 && !r.has("wires") && !r.has("wire_heights_m")) r.fail("post_height_m", reason);
  if (reason.rfind("wires[", 0) == 0) {
    const std::size_t close = reason.find(']');
    const std::size_t index = std::stoul(reason.substr(6, close - 6));
    const std::string sub = reason.substr(close + 2, reason.find(' ') - close - 2);
    r.sequence("wires")[index].fail(sub, reason);
  }
  throwIfBad(r, reason);
  return p;
}

// ================================================================================================
// Greenhouse frame

std::string GreenhouseFrameParams::validate() const {
  Checker c;
  c.positive("length_m", length_m)
      .atLeast("spans", spans, 1)
      .atMost("spans", spans, 1000)
      .positive("span_width_m", span_width_m)
      .positive("post_spacing_m", post_spacing_m)
      .check(length_m / std::max(post_spacing_m, 1e-9) <= 10000.0, "post_spacing_m", "gives more than 10000 post lines",
             post_spacing_m)
      .positive("gutter_height_m", gutter_height_m)
      .check(ridge_height_m >= gutter_height_m, "ridge_height_m", "must be >= gutter_height_m", ridge_height_m)
      .atLeast("roof_segments", roof_segments, 2)
      .atMost("roof_segments", roof_segments, 64)
      .positive("post_width_m", post_width_m)
      .positive("gutter_width_m", gutter_width_m)
      .positive("gutter_depth_m", gutter_depth_m)
      .check(gutter_depth_m < gutter_height_m, "gutter_depth_m", "must be < gutter_height_m", gutter_depth_m)
      .positive("member_width_m", member_width_m);
  return c.reason();
}

int GreenhouseFrameParams::postLineCount() const { return stationCount(length_m, post_spacing_m); }

double GreenhouseFrameParams::roofHeightAt(double y_m) const {
  const double w = widthM();
  const double local = y_m + 0.5 * w;
  if (local <= 0.0 || local >= w) return gutter_height_m;
  const double t = std::fmod(local, span_width_m) / span_width_m;
  // Piecewise linear between the arch samples, exactly as meshed.
  const double seg = t * roof_segments;
  const int k = std::min(roof_segments - 1, static_cast<int>(std::floor(seg)));
  const double f = seg - k;
  const double z0 = std::sin(kPi * k / roof_segments), z1 = std::sin(kPi * (k + 1) / roof_segments);
  return gutter_height_m + (ridge_height_m - gutter_height_m) * (z0 + f * (z1 - z0));
}

namespace {
std::vector<OptionalField> fieldsOf(GreenhouseFrameParams* p) {
  return {{"length_m", &p->length_m},
          {"spans", &p->spans},
          {"span_width_m", &p->span_width_m},
          {"post_spacing_m", &p->post_spacing_m},
          {"gutter_height_m", &p->gutter_height_m},
          {"ridge_height_m", &p->ridge_height_m},
          {"roof_segments", &p->roof_segments},
          {"post_width_m", &p->post_width_m},
          {"gutter_width_m", &p->gutter_width_m},
          {"gutter_depth_m", &p->gutter_depth_m},
          {"member_width_m", &p->member_width_m},
          {"color", &p->color}};
}
}  // namespace

GreenhouseFrameParams loadGreenhouseFrameParams(const YamlReader& r) {
  GreenhouseFrameParams p;
  readOptionalFields(r, fieldsOf(&p));
  throwIfBad(r, p.validate());
  return p;
}

// ================================================================================================
// Bench

std::string BenchParams::validate() const {
  Checker c;
  c.positive("length_m", length_m)
      .positive("width_m", width_m)
      .positive("top_thickness_m", top_thickness_m)
      .check(top_height_m > top_thickness_m, "top_height_m", "must be > top_thickness_m", top_height_m)
      .positive("leg_spacing_m", leg_spacing_m)
      .check(length_m / std::max(leg_spacing_m, 1e-9) <= 10000.0, "leg_spacing_m", "gives more than 10000 legs",
             leg_spacing_m)
      .positive("leg_width_m", leg_width_m)
      .check(2.0 * leg_width_m <= std::min(length_m, width_m), "leg_width_m", "must fit twice under the top",
             leg_width_m);
  return c.reason();
}

int BenchParams::legPairCount() const { return stationCount(length_m - leg_width_m, leg_spacing_m); }

namespace {
std::vector<OptionalField> fieldsOf(BenchParams* p) {
  return {{"length_m", &p->length_m},
          {"width_m", &p->width_m},
          {"top_height_m", &p->top_height_m},
          {"top_thickness_m", &p->top_thickness_m},
          {"leg_spacing_m", &p->leg_spacing_m},
          {"leg_width_m", &p->leg_width_m},
          {"color", &p->color}};
}
}  // namespace

BenchParams loadBenchParams(const YamlReader& r) {
  BenchParams p;
  readOptionalFields(r, fieldsOf(&p));
  throwIfBad(r, p.validate());
  return p;
}

// ================================================================================================
// Strawberry table

std::string StrawberryTableParams::validate() const {
  Checker c;
  c.positive("length_m", length_m)
      .atLeast("troughs", troughs, 1)
      .atMost("troughs", troughs, 100)
      .positive("trough_width_m", trough_width_m)
      .check(troughs == 1 || trough_spacing_m >= trough_width_m, "trough_spacing_m", "must be >= trough_width_m",
             trough_spacing_m)
      .positive("trough_depth_m", trough_depth_m)
      .check(rim_height_m > trough_depth_m, "rim_height_m", "must be > trough_depth_m", rim_height_m)
      .positive("wall_thickness_m", wall_thickness_m)
      .check(2.0 * wall_thickness_m < trough_width_m && wall_thickness_m < trough_depth_m, "wall_thickness_m",
             "must leave room inside the trough", wall_thickness_m)
      .nonNegative("substrate_below_rim_m", substrate_below_rim_m)
      .check(substrate_below_rim_m < trough_depth_m - wall_thickness_m, "substrate_below_rim_m",
             "must be < trough_depth_m - wall_thickness_m", substrate_below_rim_m)
      .positive("leg_spacing_m", leg_spacing_m)
      .check(length_m / std::max(leg_spacing_m, 1e-9) <= 10000.0, "leg_spacing_m", "gives more than 10000 legs",
             leg_spacing_m)
      .positive("leg_width_m", leg_width_m)
      .check(leg_width_m <= 0.5 * trough_width_m, "leg_width_m", "must be <= trough_width_m / 2", leg_width_m);
  return c.reason();
}

int StrawberryTableParams::legPairCount() const { return stationCount(length_m - leg_width_m, leg_spacing_m); }

namespace {
std::vector<OptionalField> fieldsOf(StrawberryTableParams* p) {
  return {{"length_m", &p->length_m},
          {"troughs", &p->troughs},
          {"trough_spacing_m", &p->trough_spacing_m},
          {"trough_width_m", &p->trough_width_m},
          {"trough_depth_m", &p->trough_depth_m},
          {"rim_height_m", &p->rim_height_m},
          {"wall_thickness_m", &p->wall_thickness_m},
          {"substrate_below_rim_m", &p->substrate_below_rim_m},
          {"leg_spacing_m", &p->leg_spacing_m},
          {"leg_width_m", &p->leg_width_m},
          {"color", &p->color},
          {"substrate_color", &p->substrate_color}};
}
}  // namespace

StrawberryTableParams loadStrawberryTableParams(const YamlReader& r) {
  StrawberryTableParams p;
  readOptionalFields(r, fieldsOf(&p));
  throwIfBad(r, p.validate());
  return p;
}

// ================================================================================================
// Vertical-farm rack

std::string VerticalFarmRackParams::validate() const {
  Checker c;
  c.positive("length_m", length_m)
      .positive("depth_m", depth_m)
      .atLeast("tiers", tiers, 1)
      .atMost("tiers", tiers, 100)
      .positive("first_tier_height_m", first_tier_height_m)
      .positive("tray_thickness_m", tray_thickness_m)
      .check(first_tier_height_m > tray_thickness_m, "first_tier_height_m", "must be > tray_thickness_m",
             first_tier_height_m)
      .positive("light_thickness_m", light_thickness_m)
      .check(tiers == 1 || tier_spacing_m > tray_thickness_m + light_thickness_m + 0.05, "tier_spacing_m",
             "must leave >= 5 cm of growing room under the lights", tier_spacing_m)
      .positive("upright_width_m", upright_width_m)
      .check(2.0 * upright_width_m < std::min(length_m, depth_m), "upright_width_m", "must fit twice in the rack",
             upright_width_m)
      .positive("upright_spacing_m", upright_spacing_m)
      .check(length_m / std::max(upright_spacing_m, 1e-9) <= 10000.0, "upright_spacing_m", "gives more than 10000 uprights",
             upright_spacing_m)
      .check(top_light_gap_m > 0.05, "top_light_gap_m", "must be > 0.05", top_light_gap_m)
      .positive("light_width_m", light_width_m)
      .atLeast("lights_per_tier", lights_per_tier, 0)
      .check(lights_per_tier * light_width_m <= depth_m, "lights_per_tier", "bars do not fit across depth_m",
             lights_per_tier);
  return c.reason();
}

int VerticalFarmRackParams::uprightsPerSide() const { return stationCount(length_m - upright_width_m, upright_spacing_m); }

namespace {
std::vector<OptionalField> fieldsOf(VerticalFarmRackParams* p) {
  return {{"length_m", &p->length_m},
          {"depth_m", &p->depth_m},
          {"tiers", &p->tiers},
          {"first_tier_height_m", &p->first_tier_height_m},
          {"tier_spacing_m", &p->tier_spacing_m},
          {"tray_thickness_m", &p->tray_thickness_m},
          {"upright_width_m", &p->upright_width_m},
          {"upright_spacing_m", &p->upright_spacing_m},
          {"top_light_gap_m", &p->top_light_gap_m},
          {"light_thickness_m", &p->light_thickness_m},
          {"light_width_m", &p->light_width_m},
          {"lights_per_tier", &p->lights_per_tier},
          {"frame_color", &p->frame_color},
          {"tray_color", &p->tray_color},
          {"light_color", &p->light_color}};
}
}  // namespace

VerticalFarmRackParams loadVerticalFarmRackParams(const YamlReader& r) {
  VerticalFarmRackParams p;
  readOptionalFields(r, fieldsOf(&p));
  throwIfBad(r, p.validate());
  return p;
}

// ================================================================================================

namespace {

/// A structure type: its name, the keys of its map and its generator.
struct StructureType {
  const char* name;
  void (*add_keys)(ConfigSchema* schema);
  PlantGeometry (*generate)(const YamlReader& reader, const PlantDetailParams& detail);
};

template <class P>
void addKeysOf(ConfigSchema* schema) {
  P defaults;
  addFieldKeys(fieldsOf(&defaults), schema);
}

void addTrellisKeys(ConfigSchema* schema) {
  ConfigSchema wire;
  wire.number("height_m").required().number("lateral_offset_m");
  schema->numbers("wire_heights_m").mapList("wires", wire);
  addKeysOf<TrellisParams>(schema);
}

template <class P, P (*load)(const YamlReader&), PlantGeometry (*generate)(const P&, const PlantDetailParams&)>
PlantGeometry loadAndGenerate(const YamlReader& reader, const PlantDetailParams& detail) {
  return generate(load(reader), detail);
}

// In name order (structureTypeNames).
const StructureType kStructureTypes[] = {
    {"bench", addKeysOf<BenchParams>, loadAndGenerate<BenchParams, loadBenchParams, generateBench>},
    {"greenhouse_frame", addKeysOf<GreenhouseFrameParams>,
     loadAndGenerate<GreenhouseFrameParams, loadGreenhouseFrameParams, generateGreenhouseFrame>},
    {"strawberry_table", addKeysOf<StrawberryTableParams>,
     loadAndGenerate<StrawberryTableParams, loadStrawberryTableParams, generateStrawberryTable>},
    {"trellis", addTrellisKeys, loadAndGenerate<TrellisParams, loadTrellisParams, generateTrellis>},
    {"vertical_farm_rack", addKeysOf<VerticalFarmRackParams>,
     loadAndGenerate<VerticalFarmRackParams, loadVerticalFarmRackParams, generateVerticalFarmRack>},
};

const StructureType* findStructureType(const std::string& name) {
  for (const StructureType& t : kStructureTypes)
    if (name == t.name) return &t;
  return nullptr;
}

}  // namespace

std::vector<std::string> structureTypeNames() {
  std::vector<std::string> names;
  for (const StructureType& t : kStructureTypes) names.push_back(t.name);
  return names;
}

void addStructureKeys(const std::string& type, ConfigSchema* schema) {
  // The keys each load*Params reads: numbers, integers, colours ([r, g, b]).
  if (const StructureType* t = findStructureType(type)) t->add_keys(schema);
}

PlantGeometry generateStructure(const std::string& type, const YamlReader& reader, const PlantDetailParams& detail) {
  if (const StructureType* t = findStructureType(type)) return t->generate(reader, detail);
  std::string valid;
  for (const auto& n : structureTypeNames()) valid += (valid.empty() ? "" : ", ") + n;
  reader.fail("type", "unknown structure type '" + type + "'; valid types: " + valid);
}

}  // namespace agri_fly
