#pragma once
// Where the package's data lives (config/, scenes/, models/, launch/), found one way by every
// node and tool, in a source checkout, a catkin devel space and an install space alike.
#include <string>
#include <vector>

namespace agri_fly {

/// What the search looks at; packageDataDir() fills it from the process environment.
struct PackageSearch {
  std::string data_dir_override;        ///< $AGRI_FLY_DATA_DIR: used as is when set
  std::string program_path;             ///< the running executable (/proc/self/exe)
  std::string ros_package_path;         ///< $ROS_PACKAGE_PATH (':'-separated)
};

/// The package's data folder, searched in this order:
///  1. `data_dir_override` when not empty (it must hold the data);
///  2. the install space around the program: <prefix>/lib/agri_fly/<program> ->
///     <prefix>/share/agri_fly;
///  3. each $ROS_PACKAGE_PATH entry, or a direct sub-folder of it, whose package.xml names
///     agri_fly (a source checkout or a workspace's src/, as rospack finds packages).
/// A candidate counts when it holds package.xml, config/ and scenes/. Throws ConfigError listing
/// the places it looked when none does.
std::string findPackageDataDir(const PackageSearch& search);

/// findPackageDataDir() for this process (cached after the first call).
std::string packageDataDir();

/// `override_path` when it is not empty, else packageDataDir() + "/" + relative
/// (e.g. packageDataPath("scenes", param) for a node's ~scenes_dir).
std::string packageDataPath(const std::string& relative, const std::string& override_path = "");

}  // namespace agri_fly
