#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/run_root.h"
#include "temp_dir.h"

using namespace agri_fly;
namespace fs = std::filesystem;

namespace {

class RunRoot : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    root_ = dir_ + "/root";
    fs::create_directories(root_ + "/runs");
    fs::create_directories(dir_ + "/elsewhere");
  }
  // The reason pathInRunRoot gives, "" when it accepts the path.
  std::string refusal(const std::string& path) {
    try {
      pathInRunRoot(path, root_, "scene/export", "directory");
      return "";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), "scene/export");
      EXPECT_EQ(e.key(), "directory");
      return e.reason();
    }
  }
  std::string root_;
};

}  // namespace

TEST_F(RunRoot, PathsInsideAreAbsoluteAndNormalised) {
  EXPECT_EQ(pathInRunRoot("runs/a", root_, "", "run_dir"), root_ + "/runs/a");
  EXPECT_EQ(pathInRunRoot(root_ + "/runs/./b/", root_, "", "run_dir"), root_ + "/runs/b");
  EXPECT_EQ(pathInRunRoot(root_, root_, "", "run_dir"), root_);
  EXPECT_EQ(pathInRunRoot("not/yet/made", root_, "", "run_dir"), root_ + "/not/yet/made");
  EXPECT_FALSE(fs::exists(root_ + "/not"));  // creates nothing
}

TEST_F(RunRoot, RefusesEscapes) {
  EXPECT_EQ(refusal(""), "must not be empty");
  EXPECT_EQ(refusal("runs/../../elsewhere"), "'runs/../../elsewhere' must not contain '..'");
  EXPECT_EQ(refusal("runs/.."), "'runs/..' must not contain '..'");  // would stay inside, refused all the same
  const std::string outside = refusal(dir_ + "/elsewhere/x");
  EXPECT_EQ(outside.find("'" + dir_ + "/elsewhere/x' is outside the run root " + root_), 0u) << outside;
  EXPECT_NE(outside.find("AGRI_FLY_RUN_ROOT"), std::string::npos);
  EXPECT_NE(refusal("/etc/cron.d"), "");
  EXPECT_NE(refusal(root_ + "x/sibling"), "");  // a common prefix is not inside
}

TEST_F(RunRoot, NeverFollowsALinkOut) {
  fs::create_directory_symlink(dir_ + "/elsewhere", root_ + "/runs/link");
  EXPECT_NE(refusal("runs/link"), "");
  EXPECT_NE(refusal("runs/link/deeper/still"), "");
  // A link that stays inside is fine: it resolves to where the files really go.
  fs::create_directory_symlink(root_ + "/runs", root_ + "/alias");
  EXPECT_EQ(pathInRunRoot("alias/c", root_, "", "run_dir"), root_ + "/runs/c");
}

TEST_F(RunRoot, TheRootComesFromTheEnvironment) {
  ::setenv("AGRI_FLY_RUN_ROOT", root_.c_str(), 1);
  EXPECT_EQ(runRoot(), root_);
  EXPECT_EQ(makeFolderInRunRoot("runs/made/here", "", "run_dir"), root_ + "/runs/made/here");
  EXPECT_TRUE(fs::is_directory(root_ + "/runs/made/here"));
  EXPECT_THROW(makeFolderInRunRoot(dir_ + "/elsewhere/no", "", "run_dir"), ConfigError);
  EXPECT_FALSE(fs::exists(dir_ + "/elsewhere/no"));  // nothing made outside
  ::unsetenv("AGRI_FLY_RUN_ROOT");
  ::setenv("HOME", dir_.c_str(), 1);
  EXPECT_EQ(runRoot(), dir_ + "/.ros/agri_fly");
}
