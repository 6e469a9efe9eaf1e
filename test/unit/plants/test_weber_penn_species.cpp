// Species presets and the species-file loader: every preset loads, validates and grows a tree whose
// height and crown width stay within its stated real-orchard range over 20 seeds; mesh invariants
// (no NaN, every triangle in exactly one part, poses on their meshes); determinism; detail levels
// that change only the mesh; and clear errors for bad species files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/weber_penn.h"

namespace agri_fly {
namespace {

const char* const kSpecies[] = {"almond", "walnut",    "olive",   "orange",       "lemon",
                                "apple",  "pistachio", "avocado", "quaking_aspen", "peach"};

std::string speciesPath(const std::string& name) {
  return std::string(AGRI_FLY_SOURCE_DIR) + "/models/species/" + name + ".yaml";
}

WeberPennParams loadSpecies(const std::string& name) {
  return loadWeberPennSpecies(YamlReader::fromFile(speciesPath(name)));
}

PlantDetailParams quickDetail() {  // every part meshed, cheap tubes and fruit: same bounds as full detail
  PlantDetailParams d;
  d.trunk_facets = 3;
  d.branch_facets = 3;
  d.fruit_subdivisions = 0;
  return d;
}

TEST(WeberPennSpecies, EveryPresetLoadsAndValidates) {
  for (const char* name : kSpecies) {
    SCOPED_TRACE(name);
    const WeberPennParams p = loadSpecies(name);
    EXPECT_EQ(p.validate(), "");
    EXPECT_EQ(p.species, name);
  }
}

TEST(WeberPennSpecies, HeightAndCrownWithinTheStatedRangeOver20Seeds) {
  for (const char* name : kSpecies) {
    SCOPED_TRACE(name);
    const YamlReader file = YamlReader::fromFile(speciesPath(name));
    const WeberPennParams p = loadWeberPennSpecies(file);
    const std::vector<double> h = file.getDoubleList("expected.height_m");
    const std::vector<double> w = file.getDoubleList("expected.crown_width_m");
    ASSERT_EQ(h.size(), 2u);
    ASSERT_EQ(w.size(), 2u);
    double h_min = 1e9, h_max = 0, w_min = 1e9, w_max = 0;
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      const PlantGeometry g = generateWeberPennTree(p, seed, quickDetail());
      const Eigen::AlignedBox3f b = g.mesh.bounds();
      const double height = b.max().z();
      const double crown = 0.5 * ((b.max().x() - b.min().x()) + (b.max().y() - b.min().y()));
      h_min = std::min(h_min, height);
      h_max = std::max(h_max, height);
      w_min = std::min(w_min, crown);
      w_max = std::max(w_max, crown);
      EXPECT_GE(b.min().z(), -0.05f);  // nothing grows far into the ground
    }
    EXPECT_GE(h_min, h[0]);
    EXPECT_LE(h_max, h[1]);
    EXPECT_GE(w_min, w[0]);
    EXPECT_LE(w_max, w[1]);
    std::printf("%-14s height %.2f-%.2f m (stated %.1f-%.1f), crown %.2f-%.2f m (stated %.1f-%.1f)\n", name, h_min,
                h_max, h[0], h[1], w_min, w_max, w[0], w[1]);
  }
}

// Invariants every tree must satisfy, on two seeds of every species.
TEST(WeberPennSpecies, MeshAndPartTableInvariants) {
  for (const char* name : kSpecies) {
    SCOPED_TRACE(name);
    const WeberPennParams p = loadSpecies(name);
    for (std::uint64_t seed : {3u, 4u}) {
      const PlantGeometry g = generateWeberPennTree(p, seed, PlantDetailParams{});
      ASSERT_EQ(g.mesh.validate(), "");
      EXPECT_EQ(g.species, name);
      ASSERT_FALSE(g.parts.empty());
      for (const auto& n : g.mesh.normals) ASSERT_NEAR(n.norm(), 1.0f, 1e-3f);
      // Ids dense from 1; parents exist and come first; the parent of a leaf or fruit is a last-level stem.
      std::map<PartType, int> count;
      for (std::size_t i = 0; i < g.parts.size(); ++i) {
        const Part& part = g.parts[i];
        ASSERT_EQ(part.id, i + 1);
        ++count[part.type];
        ASSERT_TRUE(part.position_m.allFinite());
        ASSERT_TRUE(part.size_m.allFinite());
        ASSERT_NEAR(part.orientation.norm(), 1.0f, 1e-4f);
        if (i == 0) {
          EXPECT_EQ(part.type, PartType::kTrunk);
          EXPECT_EQ(part.parent_id, kNoPart);
          continue;
        }
        ASSERT_GE(part.parent_id, 1u);
        ASSERT_LT(part.parent_id, part.id);
        const Part& parent = g.parts[part.parent_id - 1];
        if (part.type == PartType::kLeaf || part.type == PartType::kFruit) {
          EXPECT_EQ(parent.level, p.levels - 1);
        } else {
          EXPECT_TRUE(part.type == PartType::kTrunk || part.type == PartType::kBranch);
          EXPECT_TRUE(parent.type == PartType::kTrunk || parent.type == PartType::kBranch);
          EXPECT_TRUE(part.level == parent.level || part.level == parent.level + 1);
        }
      }
      EXPECT_GE(count[PartType::kTrunk], 1 + 0);
      EXPECT_GT(count[PartType::kBranch], 10);
      EXPECT_GT(count[PartType::kLeaf], 100);
      EXPECT_EQ(count[PartType::kFruit], p.fruit.type == "none" ? 0 : p.fruit.count);
      // Every triangle belongs to one part of the table; every part's pose lies on its own mesh.
      std::vector<Eigen::AlignedBox3f> boxes(g.parts.size() + 1);
      for (std::size_t t = 0; t < g.mesh.triangleCount(); ++t) {
        const PartId id = g.mesh.triangle_part_ids[t];
        ASSERT_GE(id, 1u);
        ASSERT_LE(id, g.parts.size());
        for (int k = 0; k < 3; ++k) boxes[id].extend(g.mesh.vertices_m[g.mesh.triangles[t][k]]);
      }
      for (const Part& part : g.parts) {
        ASSERT_FALSE(boxes[part.id].isEmpty()) << "part " << part.id << " has no triangles at full detail";
        const Eigen::AlignedBox3f grown(boxes[part.id].min() - Eigen::Vector3f::Constant(1e-3f),
                                        boxes[part.id].max() + Eigen::Vector3f::Constant(1e-3f));
        EXPECT_TRUE(grown.contains(part.position_m)) << "part " << part.id;
        EXPECT_LE(boxes[part.id].diagonal().norm(), part.size_m.norm() * 1.5f + 0.02f) << "part " << part.id;
      }
      // Capsules: woody parts only, positive radius.
      ASSERT_FALSE(g.capsules.empty());
      for (const Capsule& c : g.capsules) {
        const Part& part = g.parts.at(c.part_id - 1);
        ASSERT_TRUE(part.type == PartType::kTrunk || part.type == PartType::kBranch);
        ASSERT_GT(c.radius_m, 0.0f);
        ASSERT_TRUE(c.a_m.allFinite() && c.b_m.allFinite());
      }
    }
  }
}

bool sameParts(const std::vector<Part>& a, const std::vector<Part>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || a[i].type != b[i].type || a[i].level != b[i].level || a[i].parent_id != b[i].parent_id ||
        a[i].position_m != b[i].position_m || a[i].size_m != b[i].size_m ||
        a[i].orientation.coeffs() != b[i].orientation.coeffs())
      return false;
  }
  return true;
}

template <typename T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

TEST(WeberPennSpecies, SameSeedSameTreeBitForBit) {
  const WeberPennParams p = loadSpecies("walnut");
  const PlantGeometry a = generateWeberPennTree(p, 42, PlantDetailParams{});
  const PlantGeometry b = generateWeberPennTree(p, 42, PlantDetailParams{});
  EXPECT_TRUE(sameBytes(a.mesh.vertices_m, b.mesh.vertices_m));
  EXPECT_TRUE(sameBytes(a.mesh.normals, b.mesh.normals));
  EXPECT_TRUE(sameBytes(a.mesh.triangles, b.mesh.triangles));
  EXPECT_TRUE(sameBytes(a.mesh.triangle_part_ids, b.mesh.triangle_part_ids));
  ASSERT_EQ(a.mesh.colors.size(), b.mesh.colors.size());
  for (std::size_t i = 0; i < a.mesh.colors.size(); ++i) ASSERT_EQ(a.mesh.colors[i].g, b.mesh.colors[i].g);
  EXPECT_TRUE(sameParts(a.parts, b.parts));
  const PlantGeometry c = generateWeberPennTree(p, 43, PlantDetailParams{});
  EXPECT_FALSE(sameParts(a.parts, c.parts));
}

TEST(WeberPennSpecies, DetailChangesOnlyTheMesh) {
  const WeberPennParams p = loadSpecies("almond");
  PlantDetailParams full;
  full.leaf_single_quad = false;
  PlantDetailParams light;
  light.trunk_facets = 6;
  light.branch_facets = 3;
  light.max_meshed_level = 1;
  light.fruit_subdivisions = 0;
  PlantDetailParams bare = light;
  bare.leaves = false;
  const PlantGeometry f = generateWeberPennTree(p, 5, full);
  const PlantGeometry s = generateWeberPennTree(p, 5, PlantDetailParams{});
  const PlantGeometry l = generateWeberPennTree(p, 5, light);
  const PlantGeometry b = generateWeberPennTree(p, 5, bare);
  for (const PlantGeometry* g : {&s, &l, &b}) {
    EXPECT_TRUE(sameParts(f.parts, g->parts));
    ASSERT_EQ(f.capsules.size(), g->capsules.size());
    for (std::size_t i = 0; i < f.capsules.size(); ++i) {
      EXPECT_EQ(f.capsules[i].a_m, g->capsules[i].a_m);
      EXPECT_EQ(f.capsules[i].radius_m, g->capsules[i].radius_m);
    }
  }
  EXPECT_GT(f.mesh.triangleCount(), s.mesh.triangleCount());
  EXPECT_GT(s.mesh.triangleCount(), l.mesh.triangleCount());
  EXPECT_GT(l.mesh.triangleCount(), b.mesh.triangleCount());
  EXPECT_GT(f.mesh.triangleCount(), 5 * l.mesh.triangleCount());
  std::printf("almond triangles: full %zu, default %zu, light %zu, light without leaves %zu\n", f.mesh.triangleCount(),
              s.mesh.triangleCount(), l.mesh.triangleCount(), b.mesh.triangleCount());
  // Light: no triangles on levels above 1; without leaves: no leaf triangles at all.
  for (std::size_t t = 0; t < l.mesh.triangleCount(); ++t) {
    const Part& part = l.parts[l.mesh.triangle_part_ids[t] - 1];
    if (part.type == PartType::kBranch) {
      ASSERT_LE(part.level, 1);
    }
  }
  for (PartId id : b.mesh.triangle_part_ids) ASSERT_NE(b.parts[id - 1].type, PartType::kLeaf);
  // A quad leaf's normal is its part's +z.
  for (std::size_t t = 0; t < s.mesh.triangleCount(); ++t) {
    const Part& part = s.parts[s.mesh.triangle_part_ids[t] - 1];
    if (part.type != PartType::kLeaf) continue;
    const Eigen::Vector3f n = s.mesh.normals[s.mesh.triangles[t][0]];
    ASSERT_NEAR(n.dot(part.orientation * Eigen::Vector3f::UnitZ()), 1.0f, 1e-4f);
  }
}

// --- Bad species files -------------------------------------------------------------------------

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Loads a modified copy of the almond file and returns the error, "" if none.
std::string errorFor(const std::string& from, const std::string& to) {
  std::string text = readFile(speciesPath("almond"));
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string path = writeTemp("bad_almond.yaml", text);
  try {
    const WeberPennParams p = loadWeberPennSpecies(YamlReader::fromFile(path));
    throwIfInvalid(p.validate(), path);
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_almond.yaml"), std::string::npos) << e.what();
    return e.what();
  }
  return "";
}

TEST(WeberPennSpecies, BadSpeciesFilesNameTheFileAndKey) {
  EXPECT_EQ(errorFor("shape: 6", "shape: 6"), "");
  EXPECT_NE(errorFor("shape: 6", "shape: 12").find("shape"), std::string::npos);
  EXPECT_NE(errorFor("ratio: 0.0225", "ratio: -1").find("ratio"), std::string::npos);
  EXPECT_NE(errorFor("ratio: 0.0225", "ratio: .nan").find("ratio"), std::string::npos);
  EXPECT_NE(errorFor("ratio: 0.0225", "ratio: thick").find("ratio"), std::string::npos);
  EXPECT_NE(errorFor("ratio_power:", "ratio_powr:").find("ratio_powr: unknown key"), std::string::npos);
  EXPECT_NE(errorFor("model: weber_penn", "model: lettuce").find("model"), std::string::npos);
  EXPECT_NE(errorFor("shape: lanceolate", "shape: spiky").find("leaves.shape: unknown leaf shape 'spiky' (valid: "
                                                               "elliptic, lanceolate"),
            std::string::npos);
  EXPECT_NE(errorFor("curve_res: 6,", "curve_res: 0,").find("level[1].curve_res"), std::string::npos);
  EXPECT_NE(errorFor("curve_res: 6,", "curve_rez: 6,").find("level[1].curve_rez: unknown key"), std::string::npos);
  EXPECT_NE(errorFor("count: 250", "count: -3").find("fruit.count"), std::string::npos);
  EXPECT_NE(errorFor("wood_color: [120, 95, 75]", "wood_color: [120, 95]").find("wood_color"), std::string::npos);
  EXPECT_NE(errorFor("level:", "levelz:").find("level"), std::string::npos);
  // Malformed YAML and a missing file.
  const std::string broken = writeTemp("broken.yaml", "model: weber_penn\nshape: [1, 2\n");
  EXPECT_THROW(loadWeberPennSpecies(YamlReader::fromFile(broken)), ConfigError);
  try {
    loadWeberPennSpecies(YamlReader::fromFile("/nonexistent/species.yaml"));
    ADD_FAILURE() << "no error for a missing file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/species.yaml"), std::string::npos);
  }
  // Three levels instead of the paper's four.
  const std::string short_levels = writeTemp("short.yaml", "model: weber_penn\nlevel:\n  - {}\n  - {}\n  - {}\n");
  try {
    loadWeberPennSpecies(YamlReader::fromFile(short_levels));
    ADD_FAILURE() << "no error for 3 levels";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "level");
  }
}

}  // namespace
}  // namespace agri_fly
