#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "agri_fly/common/yaml_reader.h"
#include "config_test_support.h"

using agri_fly::ConfigError;
using agri_fly::YamlReader;

namespace {
// Returns the message of the ConfigError thrown by f, or "" if none was thrown.
template <typename F>
std::string errorOf(F f) {
  return agri_fly::test_support::configErrorOf(f);
}
}  // namespace

TEST(YamlReader, ReadsNestedTypedValues) {
  const auto r = YamlReader::fromString("a:\n  b: 2.5\n  n: 3\n  flag: true\n  v: [1, 2, 3]\n  s: hello\n", "cfg.yaml");
  EXPECT_DOUBLE_EQ(r.getDouble("a.b"), 2.5);
  EXPECT_EQ(r.getInt("a.n"), 3);
  EXPECT_TRUE(r.getBool("a.flag"));
  EXPECT_EQ(r.getString("a.s"), "hello");
  EXPECT_EQ(r.getVector3("a.v"), Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(r.getDouble("a.missing", 7.0), 7.0);
  EXPECT_EQ(r.child("a").getInt("n"), 3);
  // Reading must not insert keys (yaml-cpp's non-const operator[] would).
  EXPECT_FALSE(r.has("a.missing"));
}

TEST(YamlReader, ErrorsNameFileAndFullKey) {
  const auto r = YamlReader::fromString("gains:\n  kp: fast\n  v: [1, 2]\n", "controller.yaml");
  EXPECT_EQ(errorOf([&] { r.getDouble("gains.kp"); }), "controller.yaml: gains.kp: expected a number");
  EXPECT_EQ(errorOf([&] { r.child("gains").getDouble("kd"); }), "controller.yaml: gains.kd: missing");
  EXPECT_EQ(errorOf([&] { r.getVector3("gains.v"); }), "controller.yaml: gains.v: expected 3 numbers, got 2");
  EXPECT_EQ(errorOf([&] { r.getDouble("gains.kp", 1.0); }), "controller.yaml: gains.kp: expected a number");
}

TEST(YamlReader, RejectsNonFiniteAndMalformed) {
  const auto r = YamlReader::fromString("x: .nan\n", "f.yaml");
  EXPECT_EQ(errorOf([&] { r.getDouble("x"); }), "f.yaml: x: must be finite");
  EXPECT_NE(errorOf([] { YamlReader::fromString("a: [1, 2\n", "bad.yaml"); }).find("bad.yaml: malformed YAML"),
            std::string::npos);
  EXPECT_EQ(errorOf([] { YamlReader::fromFile("/nonexistent/agri_fly.yaml"); }),
            "/nonexistent/agri_fly.yaml: cannot open file");
}

TEST(YamlReader, SequencesKeepIndexedKeys) {
  const auto r = YamlReader::fromString("rotors:\n  - {k: 1}\n  - {k: oops}\n", "air.yaml");
  const auto items = r.sequence("rotors");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].getDouble("k"), 1.0);
  EXPECT_EQ(errorOf([&] { items[1].getDouble("k"); }), "air.yaml: rotors[1].k: expected a number");
}
