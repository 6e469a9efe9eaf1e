#include <gtest/gtest.h>

#include "agri_fly/common/config_error.h"
#include "agri_fly/mission/mission_spec.h"

using namespace agri_fly;

namespace {
std::string keyOf(const std::string& json) {
  try {
    parseMissionJson(json, "m.json");
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "m.json");
    return e.key() + ": " + e.reason();
  }
  return "<accepted>";
}
}  // namespace

TEST(MissionSpec, ParsesJsonWithDefaultsAndShorthand) {
  const MissionSpec m = parseMissionJson(R"({"name": "row", "max_speed_mps": 1.5, "record_cameras": ["left"],
      "waypoints": [[1, 2, 3], {"position": [4, 5, 2], "yaw": 1.57, "hold_s": 2, "capture": true, "speed": 1}]})",
                                         "m.json");
  EXPECT_EQ(m.name, "row");
  EXPECT_DOUBLE_EQ(m.max_speed_mps, 1.5);
  EXPECT_DOUBLE_EQ(m.acceptance_radius_m, 1.0);  // default: Agri-fly's 1.0 m (docs/references.md)
  ASSERT_EQ(m.waypoints.size(), 2u);
  EXPECT_EQ(m.waypoints[0].position_m, Eigen::Vector3d(1, 2, 3));
  EXPECT_FALSE(m.waypoints[0].yaw_rad.has_value());
  EXPECT_DOUBLE_EQ(*m.waypoints[1].yaw_rad, 1.57);
  EXPECT_TRUE(m.waypoints[1].capture);
  EXPECT_EQ(m.record_cameras, std::vector<std::string>{"left"});
}

TEST(MissionSpec, ParsesTheOriginalCsv) {
  const MissionSpec m = parseMissionCsv("# x,y,z\n0,0,2\n\n10.5, -3, 2.5\n", "wp.csv");
  ASSERT_EQ(m.waypoints.size(), 2u);
  EXPECT_EQ(m.waypoints[1].position_m, Eigen::Vector3d(10.5, -3, 2.5));
  try {
    parseMissionCsv("0,0,2\n1,2\n", "wp.csv");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "line 2");
  }
}

TEST(MissionSpec, BadInputNamesTheKey) {
  EXPECT_NE(keyOf("{\"waypoints\": [[1,2,3]").find(": malformed JSON"), std::string::npos);
  EXPECT_EQ(keyOf("{}"), "waypoints: missing");
  EXPECT_EQ(keyOf(R"({"waypoints": []})"), "waypoints: at least one is needed");
  EXPECT_EQ(keyOf(R"({"waypoints": [[1, 2, "up"]]})"), "waypoints[0][2]: expected a number");
  EXPECT_EQ(keyOf(R"({"waypoints": [[1, 2, 3], [0, 0, -1]]})"),
            "waypoints[1].position: z must be at least 0.3 m above the ground");
  EXPECT_EQ(keyOf(R"({"waypoints": [{"position": [1, 2, 3], "spede": 2}]})"),
            "waypoints[0].spede: unknown key (position, yaw, speed, hold_s, capture)");
  EXPECT_EQ(keyOf(R"({"max_speed_mps": -2, "waypoints": [[1, 2, 3]]})"), "max_speed_mps: must be in (0, 10]");
  EXPECT_EQ(keyOf(R"({"waypionts": [[1, 2, 3]]})"), "waypionts: unknown key");
}

TEST(MissionSpec, StartPoseIsReadAndOverridable) {
  const MissionSpec m = parseMissionJson(
      R"({"start": {"position": [-4, 3.35, 0], "yaw_deg": 180}, "waypoints": [[1, 2, 1.5]]})", "m.json");
  ASSERT_TRUE(m.start);
  EXPECT_NEAR((m.start->position_m - Eigen::Vector3d(-4, 3.35, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.start->yaw_rad, M_PI, 1e-12);
  const MissionStart fallback{Eigen::Vector3d(9, 9, 0), 0.5};
  EXPECT_NEAR(resolveStartPose(&m, std::nullopt, std::nullopt, fallback).yaw_rad, M_PI, 1e-12);
  const MissionStart overridden = resolveStartPose(&m, Eigen::Vector3d(1, 1, 0), 0.25, fallback);
  EXPECT_NEAR(overridden.position_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(overridden.yaw_rad, 0.25, 1e-12);
  EXPECT_NEAR(resolveStartPose(nullptr, std::nullopt, std::nullopt, fallback).position_m.x(), 9.0, 1e-12);
  // Without a start: under the first waypoint, facing the second.
  const MissionSpec bare = parseMissionJson(R"({"waypoints": [[1, 2, 1.5], [1, 7, 1.5]]})", "bare.json");
  const MissionStart under = resolveStartPose(&bare, std::nullopt, std::nullopt, fallback);
  EXPECT_NEAR((under.position_m - Eigen::Vector3d(1, 2, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(under.yaw_rad, M_PI / 2, 1e-12);
  for (const char* bad : {R"({"start": [0, 0, 0], "waypoints": [[1, 2, 1.5]]})",
                          R"({"start": {"position": [0, 0]}, "waypoints": [[1, 2, 1.5]]})",
                          R"({"start": {"position": [0, 0, 0], "yaw": 1}, "waypoints": [[1, 2, 1.5]]})"}) {
    try {
      parseMissionJson(bad, "bad.json");
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.json: start"), std::string::npos) << e.what();
    }
  }
}

TEST(MissionSpec, EveryShippedMissionHasAStart) {
  for (const char* name : {"almond_orchard", "greenhouse_aisle", "vertical_farm_aisle", "vineyard_row", "walnut_demo"}) {
    const MissionSpec m = loadMissionFile(std::string(AGRI_FLY_SOURCE_DIR) + "/config/missions/" + name + ".json");
    EXPECT_TRUE(m.start) << name;
  }
}
