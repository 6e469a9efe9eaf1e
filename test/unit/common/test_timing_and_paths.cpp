#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "agri_fly/common/package_paths.h"
#include "agri_fly/common/timing_contract.h"
#include "agri_fly/common/yaml_reader.h"
#include "config_test_support.h"

using agri_fly::ConfigError;
using agri_fly::TimingContract;
using agri_fly::YamlReader;
namespace fs = std::filesystem;

namespace {
template <typename F>
std::string errorOf(F f) {
  return agri_fly::test_support::configErrorOf(f);
}

const std::string kContract =
    "tick_s: 0.002\ndepth_rate_hz: 30\ndepth_camera: front\nrender_latency_s: 0.002\nplan_latency_s: 0.02\n"
    "mission_rate_hz: 10\ngoal_latency_s: 0.05\n";

// A folder laid out like the package's data (package.xml naming agri_fly, config/, scenes/).
struct DataTree {
  fs::path root;
  explicit DataTree(const std::string& name) : root(fs::temp_directory_path() / ("agri_fly_paths_" + name)) {
    fs::remove_all(root);
  }
  ~DataTree() { fs::remove_all(root); }
  fs::path package(const fs::path& dir, const std::string& package_name = "agri_fly") const {
    fs::create_directories(dir / "config");
    fs::create_directories(dir / "scenes");
    std::ofstream(dir / "package.xml") << "<package><name>" << package_name << "</name></package>\n";
    return dir;
  }
};
}  // namespace

TEST(TimingContract, ShippedFileIsTheBuiltInContract) {
  // The defaults in the struct document the contract; the shipped file must say the same.
  const TimingContract file = agri_fly::loadTimingContractFile(std::string(AGRI_FLY_SOURCE_DIR) + "/config/timing.yaml");
  const TimingContract built_in;
  for (const char* key :
       {"tick_s", "depth_rate_hz", "render_latency_s", "plan_latency_s", "mission_rate_hz", "goal_latency_s"})
    EXPECT_DOUBLE_EQ(file.value(key), built_in.value(key)) << key;
  EXPECT_EQ(file.depth_camera, built_in.depth_camera);
}

TEST(TimingContract, EveryKeyIsRequiredAndChecked) {
  EXPECT_EQ(errorOf([] { agri_fly::loadTimingContract(YamlReader::fromString("tick_s: 0.002\n", "timing.yaml")); }),
            "timing.yaml: depth_rate_hz: missing");
  EXPECT_EQ(errorOf([] {
              agri_fly::loadTimingContract(YamlReader::fromString(kContract + "plan_latancy_s: 1\n", "timing.yaml"));
            }),
            "timing.yaml: plan_latancy_s: unknown key; did you mean 'plan_latency_s'?");
  std::string slow = kContract;
  slow.replace(slow.find("depth_rate_hz: 30"), 17, "depth_rate_hz: 900");
  EXPECT_EQ(errorOf([&] { agri_fly::loadTimingContract(YamlReader::fromString(slow, "timing.yaml")); }),
            "timing.yaml: depth_rate_hz: must be in (0, 1 / tick_s]");
}

TEST(TimingContract, MismatchNamesBothFilesAndKeys) {
  const TimingContract t = agri_fly::loadTimingContract(YamlReader::fromString(kContract, "timing.yaml"));
  EXPECT_EQ(errorOf([&] { t.require("depth_rate_hz", 20.0, "cameras.yaml", "cameras[0].rate_hz"); }),
            "cameras.yaml: cameras[0].rate_hz: 20 Hz disagrees with the timing contract timing.yaml: depth_rate_hz = "
            "30 Hz (leave the key out to use the contract, or change the contract)");
  EXPECT_EQ(errorOf([&] { t.require("depth_rate_hz", 30.0, "cameras.yaml", "cameras[0].rate_hz"); }), "");
  // A file that leaves the key out takes the contract's value; one that sets it must agree.
  const YamlReader planner = YamlReader::fromString("node: {plan_latency_s: 0.03}\n", "planner.yaml");
  EXPECT_EQ(errorOf([&] { t.agreed("plan_latency_s", planner, "node.plan_latency_s"); }),
            "planner.yaml: node.plan_latency_s: 0.03 s disagrees with the timing contract timing.yaml: "
            "plan_latency_s = 0.02 s (leave the key out to use the contract, or change the contract)");
  EXPECT_EQ(errorOf([&] { t.agreed("plan_latency_s", planner.child("node"), "plan_latency_s"); }),
            "planner.yaml: node.plan_latency_s: 0.03 s disagrees with the timing contract timing.yaml: "
            "plan_latency_s = 0.02 s (leave the key out to use the contract, or change the contract)");
  const YamlReader silent = YamlReader::fromString("node: {}\n", "planner.yaml");
  EXPECT_DOUBLE_EQ(t.agreed("goal_latency_s", silent, "node.goal_latency_s"), 0.05);
  EXPECT_THROW(t.value("wind_s"), std::logic_error);
}

TEST(PackagePaths, OverrideWinsAndMustHoldData) {
  DataTree tree("override");
  agri_fly::PackageSearch s;
  s.data_dir_override = tree.package(tree.root / "mine").string();
  s.ros_package_path = tree.package(tree.root / "other").string();
  EXPECT_EQ(agri_fly::findPackageDataDir(s), (tree.root / "mine").string());
  s.data_dir_override = (tree.root / "empty").string();
  EXPECT_NE(errorOf([&] { agri_fly::findPackageDataDir(s); }).find("holds no agri_fly data"), std::string::npos);
}

TEST(PackagePaths, InstallSpaceAroundTheProgram) {
  DataTree tree("install");
  const fs::path share = tree.package(tree.root / "share" / "agri_fly");
  agri_fly::PackageSearch s;
  s.program_path = (tree.root / "lib" / "agri_fly" / "scene_manager").string();
  EXPECT_EQ(agri_fly::findPackageDataDir(s), share.string());
  // A program outside lib/agri_fly (a devel space's or a test's) does not look there.
  s.program_path = (tree.root / "lib" / "scene_manager").string();
  EXPECT_NE(errorOf([&] { agri_fly::findPackageDataDir(s); }).find("not found"), std::string::npos);
}

TEST(PackagePaths, RosPackagePathEntryOrItsChildren) {
  DataTree tree("ros_package_path");
  tree.package(tree.root / "ws" / "src" / "not_it", "other_package");
  const fs::path ours = tree.package(tree.root / "ws" / "src" / "agri_fly");
  agri_fly::PackageSearch s;
  s.ros_package_path = "/nonexistent:" + (tree.root / "ws" / "src").string();
  EXPECT_EQ(agri_fly::findPackageDataDir(s), ours.string());
  s.ros_package_path = ours.string();
  EXPECT_EQ(agri_fly::findPackageDataDir(s), ours.string());
  s.ros_package_path = (tree.root / "ws" / "src" / "not_it").string();
  const std::string error = errorOf([&] { agri_fly::findPackageDataDir(s); });
  EXPECT_NE(error.find("looked in: " + s.ros_package_path), std::string::npos) << error;
  EXPECT_EQ(agri_fly::packageDataPath("scenes", "/my/scenes"), "/my/scenes");
}
