#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "agri_fly/common/config_error.h"
#include "agri_fly/mission/mission_spec.h"
#include "../common/temp_dir.h"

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
  EXPECT_EQ(keyOf(R"({"waypionts": [[1, 2, 3]]})"), "waypionts: unknown key; did you mean 'waypoints'?");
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

// Syntax is not enough: values a flight cannot mean are refused, naming the key (the cases a careful
// user tried: each was accepted before, or failed without the file and key).
TEST(MissionSpec, ImplausibleValuesAreRefused) {
  const std::string wps = R"("waypoints": [[0, 0, 1], [10, 0, 1], [10, 5, 1]])";
  auto with = [&](const std::string& field) { return keyOf("{" + field + ", " + wps + "}"); };
  EXPECT_EQ(keyOf("{" + wps + "}"), "<accepted>");
  EXPECT_EQ(with(R"("acceptance_radius_m": 1e9)"), "acceptance_radius_m: must be in (0, 5] m");
  // Within the radius of the waypoint before it, a waypoint is reached at once.
  EXPECT_EQ(with(R"("acceptance_radius_m": 5)"),
            "waypoints[2].position: 5 m from waypoints[1], within acceptance_radius_m 5 m: it would count as reached at once");
  EXPECT_EQ(with(R"("landing_speed_mps": 1e-9)"), "landing_speed_mps: must be in [0.1, 3] m/s");
  EXPECT_EQ(with(R"("takeoff_altitude_m": 1e308)"), "takeoff_altitude_m: must be in (0, 120] m");
  EXPECT_EQ(keyOf(R"({"waypoints": [[0, 0, 1], [0, 0, 80], [0, 0, 200]]})"),
            "waypoints[2].position: z 200 m is above the 120 m ceiling");
  EXPECT_EQ(with(R"("time_limit_s": 1e9)"), "time_limit_s: must be in (0, 86400] s");
  // 2 m up, 10 m and 5 m across at 2 m/s: 8.5 s at the least.
  EXPECT_EQ(with(R"("time_limit_s": 5)"),
            "time_limit_s: 5 s is shorter than the 17 m path (take-off and waypoints) takes at max_speed_mps 2 with its "
            "holds (8.5 s)");
  EXPECT_EQ(with(R"("time_limit_s": 9)"), "<accepted>");
  EXPECT_EQ(keyOf(R"({"max_speed_mps": 1, "max_speed_mps": 2, )" + wps + "}"),
            "max_speed_mps: duplicate key (each key may appear once)");
  EXPECT_EQ(keyOf(R"({"waypoints": [[0, 0, 1], [1e309, 0, 1]]})"),
            "waypoints[1][0]: number 1e309 is out of the range of a double");
  EXPECT_EQ(with("\"name\": \"" + std::string(300, 'x') + "\""), "name: longer than 256 characters");
  EXPECT_EQ(keyOf(R"({"waypoints": [{"position": [0, 0, 1], "hold_s": 1e6}]})"),
            "waypoints[0].hold_s: must be in [0, 3600] s");
  std::string many = R"({"time_limit_s": 86400, "max_speed_mps": 10, "waypoints": [)";
  for (int i = 0; i < 10001; ++i) many += (i ? ", [" : "[") + std::to_string(i * 2) + ", 0, 1]";
  EXPECT_EQ(keyOf(many + "]}"), "waypoints: at most 10000 waypoints");
}

class MissionFiles : public agri_fly::test::TempDirTest {
 protected:
  std::string errorOf(const std::string& path) {
    try {
      loadMissionFile(path);
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), path);
      return e.reason();
    }
    return "<accepted>";
  }
};

TEST_F(MissionFiles, OnlyRegularJsonOrCsvFilesAreRead) {
  std::ofstream(dir_ + "/upper.CSV") << "0,0,1\n5,0,1\n";
  EXPECT_EQ(loadMissionFile(dir_ + "/upper.CSV").waypoints.size(), 2u);
  std::ofstream(dir_ + "/mission.txt") << "0,0,1\n";
  EXPECT_EQ(errorOf(dir_ + "/mission.txt"), "unknown extension '.txt': a mission file is .json or .csv");
  std::filesystem::create_directory(dir_ + "/folder.json");
  EXPECT_EQ(errorOf(dir_ + "/folder.json"), "is a directory, not a file");
  ASSERT_EQ(mkfifo((dir_ + "/pipe.json").c_str(), 0600), 0);
  EXPECT_NE(errorOf(dir_ + "/pipe.json").find("not a regular file"), std::string::npos);
  // A name of 9 MB: the file is refused by its size before anything is parsed.
  std::ofstream(dir_ + "/huge.json") << "{\"name\": \"" << std::string(9u << 20, 'x') << "\", \"waypoints\": [[0, 0, 1]]}";
  EXPECT_NE(errorOf(dir_ + "/huge.json").find("at most 8388608 are read"), std::string::npos);
}
