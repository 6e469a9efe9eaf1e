#pragma once
// Private helpers of the plant generators (the structural plants, structures.cpp,
// structure_geometry.cpp, weber_penn_params.cpp): a part-table builder, frames from axes, and
// table-driven YAML loading (optional fields with defaults; species files whose validate()
// failure is mapped back to the YAML key it came from). Not installed; not part of the public API.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/triangle_mesh.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/plant_geometry.h"

namespace agri_fly {
namespace structural {

/// Throws std::invalid_argument("<what>: <reason>") unless reason is empty (a generator given
/// params that fail validate(): a programming error, since loaders validate first).
inline void requireValid(const std::string& reason, const char* what) {
  if (!reason.empty()) throw std::invalid_argument(std::string(what) + ": " + reason);
}

/// Appends parts and capsules with dense ids starting at 1.
class PartTableBuilder {
 public:
  explicit PartTableBuilder(PlantGeometry* geometry) : geometry_(geometry) {}

  PartId add(PartType type, int level, PartId parent, const Eigen::Vector3f& position_m,
             const Eigen::Quaternionf& orientation, const Eigen::Vector3f& size_m) {
    Part part;
    part.id = static_cast<PartId>(geometry_->parts.size() + 1);
    part.type = type;
    part.level = static_cast<std::uint8_t>(level);
    part.parent_id = parent;
    part.position_m = position_m;
    part.orientation = orientation.normalized();
    part.size_m = size_m;
    geometry_->parts.push_back(part);
    return part.id;
  }

  void capsule(const Eigen::Vector3f& a_m, const Eigen::Vector3f& b_m, float radius_m, PartId part) {
    geometry_->capsules.push_back(Capsule{a_m, b_m, radius_m, part});
  }

  /// One capsule per polyline segment with the larger of its end radii (never thinner than the mesh).
  void capsulePolyline(const std::vector<Eigen::Vector3f>& points_m, const std::vector<float>& radii_m, PartId part) {
    for (std::size_t i = 0; i + 1 < points_m.size(); ++i)
      capsule(points_m[i], points_m[i + 1], std::max(radii_m[i], radii_m[i + 1]), part);
  }

  /// A box-shaped slab of extents (length along `along`, width along `across`, thickness along
  /// along x across): capsules of radius thickness/2 along its length, spaced one thickness apart
  /// across its width.
  void capsuleSlab(const Eigen::Vector3f& center_m, const Eigen::Vector3f& along, const Eigen::Vector3f& across,
                   float length_m, float width_m, float thickness_m, PartId part) {
    const float r = 0.5f * thickness_m;
    const float usable = std::max(0.0f, width_m - thickness_m);
    const int rows = std::max(1, static_cast<int>(std::ceil(usable / thickness_m)) + 1);
    const float half_len = std::max(0.0f, 0.5f * length_m - r);
    for (int i = 0; i < rows; ++i) {
      const float offset = rows == 1 ? 0.0f : -0.5f * usable + usable * static_cast<float>(i) / (rows - 1);
      const Eigen::Vector3f c = center_m + offset * across;
      capsule(c - half_len * along, c + half_len * along, r, part);
    }
  }

 private:
  PlantGeometry* geometry_;
};

/// A PlantGeometry under construction: the geometry and the part table that appends to it.
/// Not copyable or movable (the table points into the geometry); take() hands the result out.
class GeometryBuild {
 public:
  explicit GeometryBuild(const std::string& species) { geometry_.species = species; }
  GeometryBuild(const GeometryBuild&) = delete;
  GeometryBuild& operator=(const GeometryBuild&) = delete;

  PartTableBuilder* table() { return &table_; }
  TriangleMesh* mesh() { return &geometry_.mesh; }
  PlantGeometry take() { return std::move(geometry_); }

 private:
  PlantGeometry geometry_;
  PartTableBuilder table_{&geometry_};
};

/// Makes room for `vertices` / `triangles` more with geometric growth. The mesh builders reserve
/// exactly what each primitive needs, which reallocates on every append (quadratic for the
/// thousands of berries on a vine); with spare capacity their reserve is a no-op.
inline void growFor(TriangleMesh* mesh, std::size_t vertices, std::size_t triangles) {
  auto grow = [](auto& v, std::size_t extra) {
    if (v.size() + extra > v.capacity()) v.reserve(std::max(2 * v.capacity(), v.size() + extra));
  };
  grow(mesh->vertices_m, vertices);
  grow(mesh->normals, vertices);
  grow(mesh->colors, vertices);
  grow(mesh->triangles, triangles);
  grow(mesh->triangle_part_ids, triangles);
}

/// The lightest closed berry: an octahedron (6 vertices, 8 triangles, smooth radial normals),
/// counter-clockwise seen from outside. Used for berries at the lowest fruit detail.
inline std::size_t appendOctahedron(TriangleMesh* mesh, const Eigen::Vector3f& center_m, float radius_m, PartId part,
                                    Rgb8 color) {
  const int base = static_cast<int>(mesh->vertices_m.size());
  const Eigen::Vector3f dirs[6] = {Eigen::Vector3f::UnitX(),  -Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(),
                                   -Eigen::Vector3f::UnitY(), Eigen::Vector3f::UnitZ(),  -Eigen::Vector3f::UnitZ()};
  for (const auto& d : dirs) {
    mesh->vertices_m.push_back(center_m + radius_m * d);
    mesh->normals.push_back(d);
    mesh->colors.push_back(color);
  }
  // (+x,+y,+z) etc.: each face joins one x, one y and one z vertex, wound outward.
  const int faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (const auto& f : faces) {
    mesh->triangles.emplace_back(base + f[0], base + f[1], base + f[2]);
    mesh->triangle_part_ids.push_back(part);
  }
  return 8;
}

/// `hint` made orthogonal to the unit vector `axis` and normalized (any perpendicular of `axis`
/// when they are parallel).
inline Eigen::Vector3f orthogonalUnit(const Eigen::Vector3f& hint, const Eigen::Vector3f& axis) {
  Eigen::Vector3f v = hint - hint.dot(axis) * axis;
  if (v.norm() < 1e-6f) v = axis.unitOrthogonal();
  v.normalize();
  return v;
}

/// Rotation whose local +z is `z_axis` and whose local +x is `x_hint` made orthogonal to it (any
/// perpendicular when they are parallel). Columns: x, y = z cross x, z.
inline Eigen::Matrix3f frameZX(const Eigen::Vector3f& z_axis, const Eigen::Vector3f& x_hint) {
  const Eigen::Vector3f z = z_axis.normalized();
  const Eigen::Vector3f x = orthogonalUnit(x_hint, z);
  Eigen::Matrix3f m;
  m.col(0) = x;
  m.col(1) = z.cross(x);
  m.col(2) = z;
  return m;
}

/// Rotation whose local +z is `z_axis` (the minimal rotation from world +z).
inline Eigen::Quaternionf alongZ(const Eigen::Vector3f& z_axis) {
  return Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitZ(), z_axis.normalized());
}

/// Leaf frame: local +y = blade direction (base to tip), local +z = blade normal (made orthogonal).
inline Eigen::Matrix3f leafFrame(const Eigen::Vector3f& blade_dir, const Eigen::Vector3f& normal_hint) {
  const Eigen::Vector3f y = blade_dir.normalized();
  const Eigen::Vector3f z = orthogonalUnit(normal_hint, y);
  Eigen::Matrix3f m;
  m.col(0) = y.cross(z);
  m.col(1) = y;
  m.col(2) = z;
  return m;
}

inline float polylineLength(const std::vector<Eigen::Vector3f>& p) {
  float len = 0.0f;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) len += (p[i + 1] - p[i]).norm();
  return len;
}

/// Point at arc length s along a polyline (clamped to its ends).
inline Eigen::Vector3f pointAtArc(const std::vector<Eigen::Vector3f>& p, float s) {
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const float seg = (p[i + 1] - p[i]).norm();
    if (s <= seg || i + 2 == p.size()) {
      const float t = seg > 0.0f ? std::min(1.0f, std::max(0.0f, s / seg)) : 0.0f;
      return p[i] + t * (p[i + 1] - p[i]);
    }
    s -= seg;
  }
  return p.back();
}

/// Unit tangent of the segment containing arc length s.
inline Eigen::Vector3f tangentAtArc(const std::vector<Eigen::Vector3f>& p, float s) {
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const float seg = (p[i + 1] - p[i]).norm();
    if (s <= seg || i + 2 == p.size()) return (p[i + 1] - p[i]).normalized();
    s -= seg;
  }
  return Eigen::Vector3f::UnitZ();
}

/// Collects the first failed check as "<field> <reason> (got <value>)".
class Checker {
 public:
  Checker& positive(const char* field, double v) { return check(v > 0.0, field, "must be > 0", v); }
  Checker& nonNegative(const char* field, double v) { return check(v >= 0.0, field, "must be >= 0", v); }
  Checker& atLeast(const char* field, double v, double lo) {
    return check(v >= lo, field, "must be >= " + num(lo), v);
  }
  Checker& atMost(const char* field, double v, double hi) { return check(v <= hi, field, "must be <= " + num(hi), v); }
  Checker& fraction(const char* field, double v) {
    return check(v >= 0.0 && v <= 1.0, field, "must be in [0, 1]", v);
  }
  Checker& check(bool ok, const char* field, const std::string& reason, double v) {
    if (!ok && reason_.empty()) reason_ = std::string(field) + " " + reason + " (got " + num(v) + ")";
    return *this;
  }
  const std::string& reason() const { return reason_; }

 private:
  static std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  std::string reason_;
};

// ---- table-driven loading ------------------------------------------------------------------
struct DoubleField {
  const char* key;    ///< YAML key relative to the reader
  const char* field;  ///< struct field name as validate() reports it
  double* value;
};
struct IntField {
  const char* key;
  const char* field;
  int* value;
};
struct ColorField {
  const char* key;
  Rgb8* value;
};

/// Reads a colour [r, g, b] with components in 0..255 (the convention of every species file).
inline Rgb8 readColor(const YamlReader& reader, const std::string& key) {
  const std::vector<double> c = reader.getDoubleList(key);
  if (c.size() != 3) reader.fail(key, "expected [r, g, b] with three values in 0..255");
  for (double v : c)
    if (v < 0.0 || v > 255.0) reader.fail(key, "colour components must be in 0..255");
  auto to8 = [](double v) { return static_cast<std::uint8_t>(std::lround(v)); };
  return Rgb8{to8(c[0]), to8(c[1]), to8(c[2])};
}

/// An optional key and the field it sets (a number, an integer, a text or a colour [r, g, b]); an
/// absent key keeps the field's value, its default.
struct OptionalField {
  OptionalField(const char* k, double* v) : key(k), number(v) {}
  OptionalField(const char* k, int* v) : key(k), integer(v) {}
  OptionalField(const char* k, std::string* v) : key(k), text(v) {}
  OptionalField(const char* k, Rgb8* v) : key(k), color(v) {}
  const char* key;
  double* number = nullptr;
  int* integer = nullptr;
  std::string* text = nullptr;
  Rgb8* color = nullptr;
};

/// Reads the fields present in `reader`, in table order.
inline void readOptionalFields(const YamlReader& reader, const std::vector<OptionalField>& fields) {
  for (const OptionalField& f : fields) {
    if (f.number) *f.number = reader.getDouble(f.key, *f.number);
    if (f.integer) *f.integer = reader.getInt(f.key, *f.integer);
    if (f.text) *f.text = reader.getString(f.key, *f.text);
    if (f.color && reader.has(f.key)) *f.color = readColor(reader, f.key);
  }
}

/// Fails on any key of the file (top level or one map down) that no field reads, so a typo is
/// an error instead of a silent default. `dotted_keys` are the accepted keys ("a.b" is key b of map a).
inline void rejectUnknownKeys(const YamlReader& reader, const std::vector<std::string>& dotted_keys) {
  std::vector<std::string> top;
  auto add_unique = [](std::vector<std::string>* v, const std::string& k) {
    if (std::find(v->begin(), v->end(), k) == v->end()) v->push_back(k);
  };
  for (const auto& k : dotted_keys) add_unique(&top, k.substr(0, k.find('.')));
  for (const std::string& k : reader.keys()) {
    if (std::find(top.begin(), top.end(), k) == top.end()) reader.fail(k, unknownKeyReason(k, top));
    std::vector<std::string> sub;
    for (const auto& d : dotted_keys)
      if (d.size() > k.size() + 1 && d.compare(0, k.size() + 1, k + ".") == 0) add_unique(&sub, d.substr(k.size() + 1));
    if (sub.empty()) continue;
    for (const std::string& s : reader.keys(k))
      if (std::find(sub.begin(), sub.end(), s) == sub.end())
        reader.fail(k + "." + s, unknownKeyReason(s, sub));
  }
}

/// A species file's parameter keys: the fields a loader fills, and text fields that must not be
/// empty (read after the species name).
struct TextField {
  const char* key;
  std::string* value;
};
struct SpeciesFields {
  std::vector<DoubleField> doubles;
  std::vector<IntField> ints;
  std::vector<ColorField> colors;
  std::vector<TextField> texts;
};

/// The common head of a structural species file: checks `model`, rejects unknown keys (the
/// fields' keys plus model, species, description, source and expected), reads every field (all
/// required) and returns the species name (`species:` or the file name).
inline std::string readSpeciesFile(const YamlReader& reader, const std::string& model, const SpeciesFields& fields) {
  const std::string found = reader.getString("model");
  if (found != model) reader.fail("model", "expected '" + model + "', got '" + found + "'");
  std::vector<std::string> keys = {"model", "species", "description", "source", "expected"};
  for (const auto& f : fields.doubles) keys.push_back(f.key);
  for (const auto& f : fields.ints) keys.push_back(f.key);
  for (const auto& f : fields.colors) keys.push_back(f.key);
  for (const auto& f : fields.texts) keys.push_back(f.key);
  rejectUnknownKeys(reader, keys);
  for (const auto& f : fields.doubles) *f.value = reader.getDouble(f.key);
  for (const auto& f : fields.ints) *f.value = reader.getInt(f.key);
  for (const auto& f : fields.colors) *f.value = readColor(reader, f.key);
  std::string fallback = model;
  {
    const std::string& path = reader.file();
    const std::size_t slash = path.find_last_of('/');
    const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    const std::size_t dot = name.rfind(".yaml");
    if (dot != std::string::npos && dot > 0) fallback = name.substr(0, dot);
  }
  std::string species = reader.getString("species", fallback);
  for (const auto& f : fields.texts) {
    *f.value = reader.getString(f.key);
    if (f.value->empty()) reader.fail(f.key, "must not be empty");
  }
  return species;
}

/// Throws ConfigError for a validate() reason, naming the YAML key of the field it starts with.
inline void throwValidation(const YamlReader& reader, const std::string& reason, const SpeciesFields& fields) {
  if (reason.empty()) return;
  const std::string field = reason.substr(0, reason.find(' '));
  for (const auto& f : fields.doubles)
    if (field == f.field) reader.fail(f.key, reason);
  for (const auto& f : fields.ints)
    if (field == f.field) reader.fail(f.key, reason);
  reader.fail("", reason);
}

}  // namespace structural
}  // namespace agri_fly
