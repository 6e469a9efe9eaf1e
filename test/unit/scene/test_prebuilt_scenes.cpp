// The pre-built scenes with the real generators and the shipped species files (a missing one is a
// failure: Scene names it): layout invariants and a flyable corridor between orchard rows.
#include <gtest/gtest.h>

#include <filesystem>

#include "agri_fly/common/random.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/plant_factory.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/sensors/gps_model.h"

namespace agri_fly {
namespace {

const std::string kRoot = AGRI_FLY_SOURCE_DIR;

/// The scene file, shrunk to at most rows x plants per block so that the test stays fast.
Scene buildShrunk(const std::string& name, int rows, int plants, const PlantFactory& factory) {
  SceneParams p = loadSceneParams(YamlReader::fromFile(kRoot + "/scenes/" + name + ".yaml"));
  for (PlantBlockParams& b : p.blocks) {
    b.rows = std::min(b.rows, rows);
    b.plants_per_row = std::min(b.plants_per_row, plants);
  }
  return Scene(p, factory);
}

void checkInvariants(const Scene& scene) {
  for (std::size_t i = 0; i < scene.parts().size(); ++i) ASSERT_EQ(scene.parts()[i].id, i + 1);
  for (const SceneChunk& c : scene.chunks()) {
    ASSERT_EQ(c.lods[0].validate(), "");
    for (const TriangleMesh& m : c.lods)
      for (PartId id : m.triangle_part_ids) ASSERT_EQ(scene.part(id).plant_id, c.plant_id);
  }
}

TEST(PrebuiltScenes, OrchardCorridorsAreFlyable) {
  const PlantFactory factory(kRoot + "/models");
  for (const std::string name : {"almond_orchard", "walnut_orchard"}) {
    SCOPED_TRACE(name);
    const Scene scene = buildShrunk(name, 2, 4, factory);
    checkInvariants(scene);
    const PlantBlockParams& b = scene.params().blocks[0];
    // Mid-corridor line between rows 0 and 1, 1.5-2.5 m up, along the planted length: no woody
    // part within 0.5 m (the drone's radius plus margin).
    const float y = static_cast<float>(b.origin_m.y() + 0.5 * b.row_spacing_m);
    const float x1 = static_cast<float>(b.origin_m.x() + (b.plants_per_row - 1) * b.plant_spacing_m);
    for (float x = static_cast<float>(b.origin_m.x()); x <= x1; x += 0.25f)
      for (float z : {1.5f, 2.0f, 2.5f}) EXPECT_GT(scene.distanceToWoody({x, y, z}), 0.5f) << x << " " << z;
  }
}

/// Canopy GPS hovering at `at` in `scene`: satellites in view, fixes of n, error and normalised
/// error (error / reported std) statistics per axis.
struct CanopyFixes {
  int visible = 0, fixes = 0;
  Eigen::Vector3d error_rms = Eigen::Vector3d::Zero(), normalised_rms = Eigen::Vector3d::Zero();
};
CanopyFixes hoverCanopyGps(const Scene& scene, const Eigen::Vector3d& at, int n) {
  GpsParams p;
  p.canopy.enabled = true;
  p.canopy.multipath_time_s = 0.5;  // many independent biases in n / 10 s
  GpsModel gps(p, 12);
  gps.setSkyOcclusion([&](const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
    return scene.raycast(o.cast<float>(), d.cast<float>(), static_cast<float>(p.canopy.max_ray_m)).has_value();
  });
  CanopyFixes r;
  for (int i = 0; i < n; ++i) {
    const auto fix = gps.measure(i * 0.1, at, Eigen::Vector3d::Zero());
    r.visible = gps.satellitesVisible();
    if (!fix) continue;
    ++r.fixes;
    const Eigen::Vector3d e = gps.tangentPlane().toEnu(fix->position) - at;
    r.error_rms += e.cwiseAbs2();
    r.normalised_rms += e.cwiseQuotient(Eigen::Vector3d(fix->horizontal_stddev_m, fix->horizontal_stddev_m,
                                                          fix->vertical_stddev_m)).cwiseAbs2();
  }
  if (r.fixes > 0) {
    r.error_rms = (r.error_rms / r.fixes).cwiseSqrt();
    r.normalised_rms = (r.normalised_rms / r.fixes).cwiseSqrt();
  }
  return r;
}

TEST(PrebuiltScenes, CanopyGpsKeepsTheSkyInTheOpenAndLosesItMidRowUnderWalnuts) {
  const PlantFactory factory(kRoot + "/models");
  const Scene scene = buildShrunk("walnut_orchard", 2, 4, factory);
  const PlantBlockParams& b = scene.params().blocks[0];
  // Open field: 2 m up, 35 m beyond the last tree of the first row.
  const Eigen::Vector3d open(b.origin_m.x() + 3 * b.plant_spacing_m + 35.0, b.origin_m.y(), 2.0);
  // Mid-row: between the rows, between the 2nd and 3rd tree, 2 m up (the walnut demo's corridor).
  const Eigen::Vector3d mid_row(b.origin_m.x() + 1.5 * b.plant_spacing_m, b.origin_m.y() + 0.5 * b.row_spacing_m, 2.0);
  // Under a crown: beside the 2nd tree's trunk at 3 m.
  const Eigen::Vector3d under(b.origin_m.x() + b.plant_spacing_m + 0.5, b.origin_m.y(), 3.0);
  const CanopyFixes o = hoverCanopyGps(scene, open, 3000), m = hoverCanopyGps(scene, mid_row, 3000),
                    u = hoverCanopyGps(scene, under, 300);
  std::printf("visible open %d mid-row %d under %d; fixes %d %d %d\n", o.visible, m.visible, u.visible, o.fixes, m.fixes,
              u.fixes);
  std::printf("rms open %.3f %.3f %.3f mid %.3f %.3f %.3f; normalised open %.3f mid %.3f %.3f %.3f\n", o.error_rms.x(),
              o.error_rms.y(), o.error_rms.z(), m.error_rms.x(), m.error_rms.y(), m.error_rms.z(), o.normalised_rms.x(),
              m.normalised_rms.x(), m.normalised_rms.y(), m.normalised_rms.z());
  // Open field: the whole grid, the open-sky noise, the reported std the errors have.
  EXPECT_EQ(o.visible, 12);
  EXPECT_EQ(o.fixes, 3000);
  // Mid-row: the crowns hide the low sky across the rows; still a fix, with noise and multipath
  // several times the open field's, and a covariance that says so (normalised RMS 1: 3000 fixes,
  // some 600 independent multipath biases, a few % of spread).
  EXPECT_GE(m.visible, 4);
  EXPECT_LT(m.visible, 12);
  EXPECT_EQ(m.fixes, 3000);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(o.error_rms[a], 0.25, 0.0125) << a;
    EXPECT_NEAR(o.normalised_rms[a], 1.0, 0.05) << a;
    EXPECT_GT(m.error_rms[a], 2.0 * o.error_rms[a]) << a;
    EXPECT_NEAR(m.normalised_rms[a], 1.0, 0.1) << a;
  }
  // Under the crown: too few satellites, no fix at all.
  EXPECT_LT(u.visible, 4);
  EXPECT_EQ(u.fixes, 0);
}

TEST(PrebuiltScenes, CropsSitOnTheirStructures) {
  const PlantFactory factory(kRoot + "/models");
  const Scene farm = buildShrunk("vertical_farm", 2, 6, factory);
  checkInvariants(farm);
  // Every lettuce stands on a tray top: a ray down from just above its base hits the tray (a
  // structure part) within 2 cm, i.e. the scene's tier heights match the racks'.
  for (const PlacedPlant& p : farm.plants()) {
    const Eigen::Vector3f base = p.pose.translation().cast<float>();
    bool on_tray = false;
    for (const Eigen::Vector2f& d : {Eigen::Vector2f(0.04f, 0.0f), Eigen::Vector2f(0.0f, 0.04f)}) {
      // Offset from the stem so the ray meets the tray, not the plant.
      const Eigen::Vector3f from(base.x() + d.x(), base.y() + d.y(), base.z() + 0.005f);
      const auto hit = farm.raycast(from, {0, 0, -1}, 0.03f);
      if (hit && farm.part(hit->part_id).type == PartType::kStructure) on_tray = true;
    }
    EXPECT_TRUE(on_tray) << p.species << " " << p.plant_id << " at " << base.transpose();
  }
  const Scene vineyard = buildShrunk("vineyard", 2, 6, factory);
  checkInvariants(vineyard);
  EXPECT_GT(vineyard.partCountsByType()[static_cast<int>(PartType::kStructure)], 0u);
}

TEST(PrebuiltScenes, LazyIndicesGiveTheSameAnswers) {
  const PlantFactory factory(kRoot + "/models");
  const Scene a = buildShrunk("vineyard", 2, 3, factory);
  const Scene b = buildShrunk("vineyard", 2, 3, factory);
  b.buildIndices(2);
  Random rng(3);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3f o(rng.uniform(-1, 12), rng.uniform(-1, 4), rng.uniform(0.1, 2.0));
    const Eigen::Vector3f d = rng.gaussian3(1.0).cast<float>();
    const auto ha = a.raycast(o, d, 5.0f), hb = b.raycast(o, d, 5.0f);
    ASSERT_EQ(ha.has_value(), hb.has_value());
    if (ha) {
      ASSERT_EQ(ha->part_id, hb->part_id);
      ASSERT_EQ(ha->distance_m, hb->distance_m);
    }
  }
}

}  // namespace
}  // namespace agri_fly
