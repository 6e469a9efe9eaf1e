#include <gtest/gtest.h>

#include "agri_fly/common/timing_contract.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/simulation/sim_config.h"
#include "../common/config_test_support.h"

using namespace agri_fly;

namespace {
template <typename F>
std::string errorOf(F f) {
  return agri_fly::test_support::configErrorOf(f);
}

const std::string kSim =
    "seed: 4\nphysics_step_s: 0.001\ncontrol_rate_hz: 500\ninitial_position_m: [1, 2, 0]\n"
    "lockstep: {enabled: true, start_gate: [controller], requirements: [{source: renderer, timing: depth_frames}]}\n";

SimConfig load(const std::string& text, const TimingContract& timing = TimingContract()) {
  return loadSimConfig(YamlReader::fromString(text, "sim.yaml"), timing);
}
}  // namespace

TEST(SimConfig, ShippedFileLoadsWithTheContractsTick) {
  const SimConfig c = loadSimConfig(YamlReader::fromFile(std::string(AGRI_FLY_SOURCE_DIR) + "/config/sim.yaml"),
                                    loadTimingContractFile(std::string(AGRI_FLY_SOURCE_DIR) + "/config/timing.yaml"));
  EXPECT_DOUBLE_EQ(1.0 / c.simulator.control_rate_hz, 0.002);
  EXPECT_TRUE(c.lockstep);
  EXPECT_EQ(c.start_gate, std::vector<std::string>{"controller"});
}

TEST(SimConfig, ReadsValuesAndDefaults) {
  const SimConfig c = load(kSim);
  EXPECT_EQ(c.simulator.seed, 4u);
  EXPECT_EQ(c.simulator.initial_position_m, Eigen::Vector3d(1, 2, 0));
  EXPECT_DOUBLE_EQ(c.clock_rate_hz, 500.0);  // defaults to the control rate
  EXPECT_DOUBLE_EQ(c.timeout_s, 60.0);
  ASSERT_EQ(c.requirements.size(), 1u);
  EXPECT_EQ(c.requirements[0].source, "renderer");
}

TEST(SimConfig, RolesTakeTheContractsFigures) {
  TimingContract t;
  t.depth_rate_hz = 20.0;
  t.render_latency_s = 0.004;
  t.plan_latency_s = 0.03;
  t.mission_rate_hz = 5.0;
  t.goal_latency_s = 0.1;
  auto role = [&](const std::string& name) {
    return loadLockstepRequirement(YamlReader::fromString("{source: x, timing: " + name + "}", "launch"), t);
  };
  const LockstepRequirement frames = role("depth_frames"), plans = role("plans"), ticks = role("mission_ticks"),
                            goals = role("goals");
  EXPECT_DOUBLE_EQ(frames.rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(frames.latency_s, 0.004);
  EXPECT_DOUBLE_EQ(frames.schedule_tick_s, t.tick_s);
  EXPECT_DOUBLE_EQ(plans.rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(plans.latency_s, 0.03);
  EXPECT_DOUBLE_EQ(plans.schedule_tick_s, t.tick_s);
  EXPECT_DOUBLE_EQ(ticks.rate_hz, 5.0);
  EXPECT_DOUBLE_EQ(ticks.latency_s, 0.03);
  EXPECT_DOUBLE_EQ(ticks.schedule_tick_s, 0.0);
  EXPECT_DOUBLE_EQ(goals.rate_hz, 5.0);
  EXPECT_DOUBLE_EQ(goals.latency_s, 0.1);
  // The figures a mission launch used to spell out are the shipped contract's roles.
  const TimingContract shipped;
  const LockstepRequirement r =
      loadLockstepRequirement(YamlReader::fromString("{source: renderer, timing: depth_frames}", "launch"), shipped);
  EXPECT_DOUBLE_EQ(r.rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(r.latency_s, 0.002);
  EXPECT_DOUBLE_EQ(r.schedule_tick_s, 0.002);
}

TEST(SimConfig, BadRequirementsAndTicksAreRefused) {
  const TimingContract t;
  EXPECT_EQ(errorOf([&] {
              loadLockstepRequirement(YamlReader::fromString("{source: x, timing: frames}", "launch"), t);
            }),
            "launch: timing: 'frames' is not one of: depth_frames, plans, mission_ticks, goals");
  EXPECT_EQ(errorOf([&] {
              loadLockstepRequirement(YamlReader::fromString("{source: x, timing: plans, rate_hz: 30}", "launch"), t);
            }),
            "launch: rate_hz: give either timing or rate_hz/latency_s/schedule_tick_s, not both");
  EXPECT_EQ(errorOf([&] { loadLockstepRequirement(YamlReader::fromString("{source: x, rate_hz: 30}", "launch"), t); }),
            "launch: expected {source, timing} or {source, rate_hz, latency_s}");
  std::string fast = kSim;
  fast.replace(fast.find("control_rate_hz: 500"), 20, "control_rate_hz: 1000");
  EXPECT_EQ(errorOf([&] { load(fast); }),
            "sim.yaml: control_rate_hz: 1 / control_rate_hz = 0.001 s disagrees with the timing contract <built-in "
            "timing contract>: tick_s = 0.002 s");
  std::string typo = kSim;
  typo.replace(typo.find("start_gate"), 10, "start_gat");
  EXPECT_EQ(errorOf([&] { load(typo); }), "sim.yaml: lockstep.start_gat: unknown key; did you mean 'start_gate'?");
}
