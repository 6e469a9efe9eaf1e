#include "agri_fly/common/package_paths.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "agri_fly/common/config_error.h"

namespace agri_fly {

namespace fs = std::filesystem;

namespace {

constexpr const char* kPackage = "agri_fly";

bool holdsData(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "package.xml", ec) && fs::is_directory(dir / "config", ec) &&
         fs::is_directory(dir / "scenes", ec);
}

// package.xml names this package (rospack identifies packages by their manifest, not folder).
bool namesPackage(const fs::path& dir) {
  std::ifstream in(dir / "package.xml");
  if (!in) return false;
  std::stringstream text;
  text << in.rdbuf();
  return text.str().find(std::string("<name>") + kPackage + "</name>") != std::string::npos;
}

std::string envOrEmpty(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : std::string();
}

}  // namespace

std::string findPackageDataDir(const PackageSearch& search) {
  std::vector<std::string> looked;
  if (!search.data_dir_override.empty()) {
    if (holdsData(search.data_dir_override)) return fs::path(search.data_dir_override).lexically_normal().string();
    throw ConfigError("AGRI_FLY_DATA_DIR", search.data_dir_override,
                      "holds no agri_fly data (package.xml, config/, scenes/)");
  }
  std::error_code ec;
  if (!search.program_path.empty()) {
    // <prefix>/lib/agri_fly/<program> -> <prefix>/share/agri_fly
    const fs::path lib_dir = fs::path(search.program_path).parent_path();
    const fs::path candidate = lib_dir.parent_path().parent_path() / "share" / kPackage;
    if (lib_dir.filename() == kPackage && holdsData(candidate)) return candidate.lexically_normal().string();
    looked.push_back(candidate.lexically_normal().string());
  }
  std::stringstream entries(search.ros_package_path);
  std::string entry;
  while (std::getline(entries, entry, ':')) {
    if (entry.empty()) continue;
    std::vector<fs::path> candidates = {fs::path(entry)};
    if (fs::is_directory(entry, ec))
      for (const auto& child : fs::directory_iterator(entry, ec))
        if (child.is_directory(ec)) candidates.push_back(child.path());
    for (const fs::path& c : candidates)
      if (namesPackage(c) && holdsData(c)) return c.lexically_normal().string();
    looked.push_back(entry);
  }
  std::string where;
  for (const auto& l : looked) where += (where.empty() ? "" : ", ") + l;
  throw ConfigError("agri_fly data", "", "not found (set AGRI_FLY_DATA_DIR, source the workspace's setup.bash, or "
                                          "run an installed program); looked in: " +
                                              (where.empty() ? std::string("nothing (no ROS_PACKAGE_PATH)") : where));
}

std::string packageDataDir() {
  static std::mutex mutex;
  static std::string cached;
  std::lock_guard<std::mutex> lock(mutex);
  if (cached.empty()) {
    PackageSearch s;
    s.data_dir_override = envOrEmpty("AGRI_FLY_DATA_DIR");
    std::error_code ec;
    s.program_path = fs::read_symlink("/proc/self/exe", ec).string();
    s.ros_package_path = envOrEmpty("ROS_PACKAGE_PATH");
    cached = findPackageDataDir(s);
  }
  return cached;
}

std::string packageDataPath(const std::string& relative, const std::string& override_path) {
  if (!override_path.empty()) return override_path;
  return packageDataDir() + "/" + relative;
}

}  // namespace agri_fly
