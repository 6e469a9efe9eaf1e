// Defensive reading of user files: only regular files of bounded size, strict JSON whose errors
// name the key.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/strict_input.h"
#include "temp_dir.h"

namespace agri_fly {
namespace {

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.key() + ": " + e.reason();
  }
  return "<accepted>";
}

using TempDir = test::TempDirTest;

TEST_F(TempDir, ReadsOnlyBoundedRegularFiles) {
  const std::string file = dir_ + "/m.json";
  std::ofstream(file) << "{\"a\": 1}";
  EXPECT_EQ(readRegularFile(file, 100), "{\"a\": 1}");
  EXPECT_EQ(errorOf([&] { readRegularFile(file, 4); }), ": file is 8 bytes; at most 4 are read");
  EXPECT_EQ(errorOf([&] { readRegularFile(dir_, 100); }), ": is a directory, not a file");
  EXPECT_NE(errorOf([&] { readRegularFile(dir_ + "/missing.json", 100); }).find("cannot open file"), std::string::npos);
  const std::string fifo = dir_ + "/pipe.json";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // Refused without opening it: opening a FIFO with no writer would block forever.
  EXPECT_NE(errorOf([&] { readRegularFile(fifo, 100); }).find("not a regular file"), std::string::npos);
  EXPECT_NE(errorOf([] { readRegularFile("/dev/zero", 100); }).find("not a regular file"), std::string::npos);
}

TEST(StrictJson, DuplicateKeysAreNamedByTheirPath) {
  EXPECT_EQ(errorOf([] { parseJsonStrict(R"({"a": 1, "a": 2})", "m.json"); }), "a: duplicate key (each key may appear once)");
  EXPECT_EQ(errorOf([] { parseJsonStrict(R"({"w": [{"p": 1}, {"p": 1, "q": 2, "p": 3}]})", "m.json"); }),
            "w[1].p: duplicate key (each key may appear once)");
  // The same key in two objects is not a duplicate.
  EXPECT_EQ(parseJsonStrict(R"({"w": [{"p": 1}, {"p": 2}]})", "m.json")["w"][1]["p"], 2);
}

TEST(StrictJson, NumberOverflowNamesTheKey) {
  EXPECT_EQ(errorOf([] { parseJsonStrict(R"({"speed": 1e309})", "m.json"); }),
            "speed: number 1e309 is out of the range of a double");
  EXPECT_EQ(errorOf([] { parseJsonStrict(R"({"w": [[1, 2, 3], [4, -1e400, 6]]})", "m.json"); }),
            "w[1][1]: number -1e400 is out of the range of a double");
  try {
    parseJsonStrict(R"({"speed": 1e309})", "m.json");
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "m.json");
  }
}

TEST(StrictJson, MalformedTextNamesTheFileAndPosition) {
  const std::string why = errorOf([] { parseJsonStrict("{\"a\": [1, 2}", "m.json"); });
  EXPECT_NE(why.find("malformed JSON at byte"), std::string::npos) << why;
}

TEST(StrictInput, ExtensionsAreCompared) {
  EXPECT_EQ(lowerCaseExtension("/a/b/Mission.CSV"), ".csv");
  EXPECT_EQ(lowerCaseExtension("/a/b.d/mission"), "");
  EXPECT_EQ(lowerCaseExtension("m.json"), ".json");
}

}  // namespace
}  // namespace agri_fly
