// Missions against real scenes: every shipped mission fits its scene; waypoints in a trunk, near
// one, or off the ground are refused with the key and the part named.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/mission/mission_scene_check.h"
#include "agri_fly/plants/plant_factory.h"
#include "agri_fly/scene/scene.h"

namespace agri_fly {
namespace {

const std::string kRoot = AGRI_FLY_SOURCE_DIR;

Scene shrunkAlmondOrchard(const PlantFactory& factory) {
  SceneParams p = loadSceneParams(YamlReader::fromFile(kRoot + "/scenes/almond_orchard.yaml"));
  for (PlantBlockParams& b : p.blocks) {
    b.rows = std::min(b.rows, 2);
    b.plants_per_row = std::min(b.plants_per_row, 3);
  }
  return Scene(p, factory);
}

TEST(MissionSceneCheck, RefusesWaypointsInOrNearWoodAndOffTheGround) {
  const PlantFactory factory(kRoot + "/models");
  const Scene scene = shrunkAlmondOrchard(factory);
  ASSERT_FALSE(scene.plants().empty());
  const PlacedPlant& tree = scene.plants().front();
  const Eigen::Vector3d trunk = tree.pose.translation() + Eigen::Vector3d(0, 0, 0.5);

  MissionSpec m;
  m.scene = "almond_orchard";
  m.waypoints.resize(2);
  m.waypoints[0].position_m = trunk + Eigen::Vector3d(0, 1.6, 1.5);  // between the rows, over the ground
  m.waypoints[1].position_m = trunk;                                  // inside the first trunk
  const std::string inside = checkMissionInScene(m, scene);
  EXPECT_NE(inside.find("waypoints[1].position"), std::string::npos) << inside;
  EXPECT_NE(inside.find("inside trunk"), std::string::npos) << inside;
  EXPECT_NE(inside.find("of plant " + std::to_string(tree.plant_id)), std::string::npos) << inside;

  // 0.3 m from the trunk's axis is outside its bark but within the 0.5 m clearance.
  m.waypoints[1].position_m = trunk + Eigen::Vector3d(0.3, 0, 0);
  const std::string near = checkMissionInScene(m, scene);
  EXPECT_NE(near.find("waypoints[1].position"), std::string::npos) << near;
  EXPECT_NE(near.find(" m from "), std::string::npos) << near;

  // Independent truth: a brute-force nearest capsule gives the same verdict at the threshold.
  float brute = std::numeric_limits<float>::infinity();
  const Eigen::Vector3f q = m.waypoints[1].position_m.cast<float>();
  for (const Capsule& c : scene.capsules()) {
    const Eigen::Vector3f ab = c.b_m - c.a_m;
    const float t = std::clamp((q - c.a_m).dot(ab) / std::max(ab.squaredNorm(), 1e-12f), 0.0f, 1.0f);
    brute = std::min(brute, (c.a_m + t * ab - q).norm() - c.radius_m);
  }
  EXPECT_LT(brute, 0.5f);

  m.waypoints[1].position_m = Eigen::Vector3d(1000.0, 0.0, 2.0);
  const std::string outside = checkMissionInScene(m, scene);
  EXPECT_NE(outside.find("waypoints[1].position"), std::string::npos) << outside;
  EXPECT_NE(outside.find("outside the scene"), std::string::npos) << outside;

  // 80 m for 8 m: far above the trees (~6 m), refused with the scene's height named.
  m.waypoints[1].position_m = trunk + Eigen::Vector3d(0, 1.6, 79.5);
  const std::string high = checkMissionInScene(m, scene);
  EXPECT_NE(high.find("waypoints[1].position: z 80.00 m is"), std::string::npos) << high;
  EXPECT_NE(high.find("above the top of scene 'almond_orchard'"), std::string::npos) << high;
  MissionSceneCheckParams tall;
  tall.max_height_above_scene_m = 100.0;
  EXPECT_EQ(checkMissionInScene(m, scene, tall), "");

  m.waypoints.resize(1);
  EXPECT_EQ(checkMissionInScene(m, scene), "");
  m.scene = "vineyard";
  EXPECT_NE(checkMissionInScene(m, scene).find("made for scene 'vineyard'"), std::string::npos);
}

// Every mission in config/missions fits the full scene it names.
TEST(MissionSceneCheck, ShippedMissionsFitTheirScenes) {
  const PlantFactory factory(kRoot + "/models");
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kRoot + "/config/missions")) {
    if (entry.path().extension() != ".json") continue;
    const MissionSpec m = loadMissionFile(entry.path().string());
    ASSERT_FALSE(m.scene.empty()) << entry.path();
    const Scene scene = Scene::load(m.scene, kRoot + "/scenes", factory);
    EXPECT_EQ(checkMissionInScene(m, scene), "") << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

}  // namespace
}  // namespace agri_fly
