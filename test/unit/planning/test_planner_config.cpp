// config/planner.yaml and the loader's errors.
#include <gtest/gtest.h>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/planning/planner_config.h"

namespace agri_fly {
namespace {

TEST(PlannerConfig, ShippedFileLoadsAndValidates) {
  const YamlReader file = YamlReader::fromFile(std::string(AGRI_FLY_SOURCE_DIR) + "/config/planner.yaml");
  const DepthPyramidPlannerParams p = loadDepthPyramidPlannerParams(file.child("planner"));
  EXPECT_EQ(p.validate(), "");
  EXPECT_DOUBLE_EQ(p.vehicle_radius_m, 0.174);
  EXPECT_DOUBLE_EQ(p.limits.max_thrust_mps2, 30.0);
  EXPECT_EQ(p.recorded_candidates, 50);
}

TEST(PlannerConfig, AbsentKeysKeepDefaults) {
  const DepthPyramidPlannerParams p = loadDepthPyramidPlannerParams(YamlReader::fromString("{}", "test.yaml"));
  const DepthPyramidPlannerParams d;
  EXPECT_EQ(p.max_candidates, d.max_candidates);
  EXPECT_EQ(p.limits.min_section_s, d.limits.min_section_s);
}

void expectError(const std::string& yaml, const std::string& key) {
  try {
    loadDepthPyramidPlannerParams(YamlReader::fromString(yaml, "bad.yaml").child("planner"));
    FAIL() << "no error for " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

TEST(PlannerConfig, BadValuesNameFileAndKey) {
  expectError("planner: {vehicle_radius_m: abc}", "planner.vehicle_radius_m");
  expectError("planner: {vehicle_radius_m: -1}", "planner.vehicle_radius_m");
  expectError("planner: {max_end_depth_m: 1.0}", "planner.max_end_depth_m");
  expectError("planner: {max_thrust_mps2: 2.0}", "planner.max_thrust_mps2");
  expectError("planner: {feasibility_min_section_s: 0}", "planner.feasibility_min_section_s");
  expectError("planner: {max_candidates: 1.5}", "planner.max_candidates");
  expectError("planner: {central_fraction: 1.5}", "planner.central_fraction");
  expectError("planner: [1, 2]", "planner");
}

TEST(PlannerConfig, MissingOrMalformedFile) {
  EXPECT_THROW(YamlReader::fromFile("/nonexistent/planner.yaml"), ConfigError);
  EXPECT_THROW(YamlReader::fromString("planner: {a: [1,", "broken.yaml"), ConfigError);
}

}  // namespace
}  // namespace agri_fly
