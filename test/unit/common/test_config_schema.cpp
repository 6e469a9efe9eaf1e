#include <gtest/gtest.h>

#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/yaml_reader.h"
#include "config_test_support.h"

using agri_fly::ConfigError;
using agri_fly::ConfigRange;
using agri_fly::ConfigSchema;
using agri_fly::YamlReader;

namespace {
template <typename F>
std::string errorOf(F f) {
  return agri_fly::test_support::configErrorOf(f);
}

std::string check(const ConfigSchema& schema, const std::string& yaml) {
  return errorOf([&] { schema.check(YamlReader::fromString(yaml, "sim.yaml")); });
}

ConfigSchema simSchema() {
  ConfigSchema lockstep;
  lockstep.boolean("enabled").required().number("timeout_s", ConfigRange::positive());
  ConfigSchema requirement;
  requirement.string("source").required().number("rate_hz", ConfigRange::positive()).number("latency_s");
  lockstep.mapList("requirements", requirement);
  ConfigSchema s;
  s.number("physics_step_s", ConfigRange::closed(1e-5, 0.001))
      .required()
      .integer("seed", ConfigRange::atLeast(0))
      .numbers("initial_position_m", 3)
      .string("mode", {"lockstep", "free"})
      .strings("start_gate")
      .map("lockstep", lockstep);
  return s;
}
}  // namespace

TEST(ConfigSchema, AcceptsAValidFile) {
  EXPECT_EQ(check(simSchema(),
                  "physics_step_s: 0.001\nseed: 3\ninitial_position_m: [0, 1, 2]\nmode: free\nstart_gate: [a, b]\n"
                  "lockstep: {enabled: true, requirements: [{source: renderer, rate_hz: 30}]}\n"),
            "");
}

TEST(ConfigSchema, UnknownKeyNamesTheNearestValidKey) {
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nsed: 3\n"), "sim.yaml: sed: unknown key; did you mean 'seed'?");
  EXPECT_EQ(check(simSchema(), "physics_setp_s: 0.001\n"),
            "sim.yaml: physics_setp_s: unknown key; did you mean 'physics_step_s'?");
  // Far from every valid key: the valid keys are listed instead of a guess.
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nwind: 3\n"),
            "sim.yaml: wind: unknown key; valid keys: physics_step_s, seed, initial_position_m, mode, start_gate, "
            "lockstep");
}

TEST(ConfigSchema, WrongUnitSuffixNamesTheSiKey) {
  EXPECT_EQ(check(simSchema(), "physics_step_ms: 1\n"),
            "sim.yaml: physics_step_ms: unknown key; did you mean 'physics_step_s'? (in s)");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 1 ms\n"),
            "sim.yaml: physics_step_s: expected a plain number in s (the unit is in the key's name), got '1 ms'");
}

TEST(ConfigSchema, WrongTypes) {
  EXPECT_EQ(check(simSchema(), "physics_step_s: fast\n"), "sim.yaml: physics_step_s: expected a number");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nseed: 1.5\n"), "sim.yaml: seed: expected an integer");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\ninitial_position_m: [0, 1]\n"),
            "sim.yaml: initial_position_m: expected 3 numbers, got 2");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nlockstep: yes please\n"), "sim.yaml: lockstep: expected a map");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nlockstep: {enabled: maybe}\n"),
            "sim.yaml: lockstep.enabled: expected true or false");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nstart_gate: [a, [b]]\n"),
            "sim.yaml: start_gate[1]: expected a string");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nmode: fast\n"),
            "sim.yaml: mode: 'fast' is not one of: lockstep, free");
}

TEST(ConfigSchema, OutOfRangeNamesRangeUnitAndValue) {
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.002\n"),
            "sim.yaml: physics_step_s: must be in [1e-05, 0.001] s, got 0.002");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nseed: -1\n"), "sim.yaml: seed: must be >= 0, got -1");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nlockstep: {enabled: true, timeout_s: 0}\n"),
            "sim.yaml: lockstep.timeout_s: must be > 0 s, got 0");
  // The bounds themselves: closed ends accepted, open ends refused.
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\n"), "");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 1e-5\n"), "");
  EXPECT_TRUE(ConfigRange::halfOpen(0, 1).contains(0.0));
  EXPECT_FALSE(ConfigRange::halfOpen(0, 1).contains(1.0));
  EXPECT_FALSE(ConfigRange::positive().contains(0.0));
}

TEST(ConfigSchema, NestedKeysCarryTheirFullPath) {
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nlockstep: {enabled: true, timout_s: 3}\n"),
            "sim.yaml: lockstep.timout_s: unknown key; did you mean 'timeout_s'?");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nlockstep: {enabled: true, requirements: [{source: a}, "
                               "{source: b, rate_hz: -30}]}\n"),
            "sim.yaml: lockstep.requirements[1].rate_hz: must be > 0 Hz, got -30");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nlockstep: {enabled: true, requirements: [{sourse: a}]}\n"),
            "sim.yaml: lockstep.requirements[0].sourse: unknown key; did you mean 'source'?");
  EXPECT_EQ(check(simSchema(), "physics_step_s: 0.001\nlockstep: {timeout_s: 3}\n"), "sim.yaml: lockstep.enabled: missing");
  EXPECT_EQ(check(simSchema(), "seed: 1\n"), "sim.yaml: physics_step_s: missing");
  // A child reader's errors keep its prefix.
  const YamlReader r = YamlReader::fromString("outer:\n  physics_step_s: 0.5\n", "f.yaml");
  EXPECT_EQ(errorOf([&] { simSchema().check(r.child("outer")); }),
            "f.yaml: outer.physics_step_s: must be in [1e-05, 0.001] s, got 0.5");
}

TEST(ConfigSchema, OpenMapsAcceptDataKeys) {
  ConfigSchema weights;
  weights.openKeys();
  ConfigSchema s;
  s.map("species", weights);
  EXPECT_EQ(check(s, "species: {almond: 2, walnut: 1}\n"), "");
  EXPECT_EQ(check(s, "specis: {almond: 2}\n"), "sim.yaml: specis: unknown key; did you mean 'species'?");
}

TEST(ConfigSchema, SchemaMistakesAreLogicErrors) {
  ConfigSchema s;
  s.number("a_s");
  EXPECT_THROW(s.number("a_s"), std::logic_error);
  EXPECT_THROW(s.number("a.b"), std::logic_error);
  EXPECT_THROW(ConfigSchema().required(), std::logic_error);
}

TEST(ConfigSchema, EditDistanceAndUnits) {
  EXPECT_EQ(agri_fly::editDistance("", "abc"), 3u);
  EXPECT_EQ(agri_fly::editDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(agri_fly::editDistance("seed", "seed"), 0u);
  EXPECT_EQ(agri_fly::editDistance("ab", "ba"), 2u);
  EXPECT_EQ(agri_fly::unitOfKey("max_thrust_mps2"), "m/s^2");
  EXPECT_EQ(agri_fly::unitOfKey("speed_mps"), "m/s");
  EXPECT_EQ(agri_fly::unitOfKey("rate_hz"), "Hz");
  EXPECT_EQ(agri_fly::unitOfKey("max_body_rate_radps"), "rad/s");
  EXPECT_EQ(agri_fly::unitOfKey("ambient"), "");
}

TEST(KeyedReason, OneWayFromAReasonToAKey) {
  EXPECT_EQ(agri_fly::splitKeyedReason("blocks[0].rows: must be >= 1").key, "blocks[0].rows");
  EXPECT_EQ(agri_fly::splitKeyedReason("blocks[0].rows: must be >= 1").reason, "must be >= 1");
  EXPECT_EQ(agri_fly::splitKeyedReason("the mass must be positive: got 0").key, "");
  EXPECT_EQ(agri_fly::splitKeyedReason("no key here").reason, "no key here");
  const YamlReader r = YamlReader::fromString("block: {rows: 0}\n", "scene.yaml");
  EXPECT_EQ(errorOf([&] { r.child("block").throwIfInvalid("rows: must be >= 1"); }),
            "scene.yaml: block.rows: must be >= 1");
  EXPECT_EQ(errorOf([&] { r.child("block").throwIfInvalid("too many rows"); }), "scene.yaml: block: too many rows");
  EXPECT_EQ(errorOf([] { agri_fly::throwIfInvalid("rate_hz: must be > 0", "cameras.yaml", "cameras[1]"); }),
            "cameras.yaml: cameras[1].rate_hz: must be > 0");
  EXPECT_EQ(errorOf([&] { r.throwIfInvalid(""); }), "");
}
