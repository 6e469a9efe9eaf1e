// config/mission_manager.yaml read in the core: the shipped file, the timing contract and typos.
#include <gtest/gtest.h>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/mission/mission_manager_config.h"

namespace agri_fly {
namespace {

const std::string kRoot = AGRI_FLY_SOURCE_DIR;

TEST(MissionManagerConfig, ShippedFileAgreesWithTheTimingContract) {
  const TimingContract timing = loadTimingContract(YamlReader::fromFile(kRoot + "/config/timing.yaml"));
  const MissionManagerConfig c = loadMissionManagerConfig(YamlReader::fromFile(kRoot + "/config/mission_manager.yaml"), timing);
  EXPECT_DOUBLE_EQ(c.frame_tick_s, timing.tick_s);
  EXPECT_DOUBLE_EQ(c.planner_rate_hz, timing.depth_rate_hz);
  EXPECT_DOUBLE_EQ(c.goal_latency_s, timing.goal_latency_s);
  EXPECT_DOUBLE_EQ(c.manager.plan_latency_s, timing.plan_latency_s);
  EXPECT_EQ(c.manager.validate(), "");
  EXPECT_GT(c.scene_check.max_height_above_scene_m, 0.0);
}

TEST(MissionManagerConfig, RefusalsNameTheKey) {
  auto reasonOf = [](const std::string& yaml) {
    try {
      loadMissionManagerConfig(YamlReader::fromString(yaml, "mm.yaml"),
                               loadTimingContract(YamlReader::fromFile(kRoot + "/config/timing.yaml")));
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), "mm.yaml");
      return e.key() + ": " + e.reason();
    }
    return std::string("<accepted>");
  };
  EXPECT_EQ(reasonOf("hover_s: 1.0\n"), "<accepted>");
  EXPECT_EQ(reasonOf("hovr_s: 1.0\n").rfind("hovr_s: unknown key; did you mean 'hover_s'?", 0), 0u);
  EXPECT_NE(reasonOf("frame_tick_s: 0.004\n").find("frame_tick_s"), std::string::npos);  // disagrees with tick_s
  EXPECT_NE(reasonOf("max_height_above_scene_m: -1\n").find("max_height_above_scene_m: must be"), std::string::npos);
  EXPECT_EQ(reasonOf("planner_rate_hz: 0\n"), "<accepted>");  // no planner: figure-8 style missions
}

}  // namespace
}  // namespace agri_fly
