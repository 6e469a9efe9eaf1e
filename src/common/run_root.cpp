#include "agri_fly/common/run_root.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "agri_fly/common/config_error.h"

namespace agri_fly {
namespace fs = std::filesystem;

namespace {

bool inside(const fs::path& p, const fs::path& root) {
  const fs::path rel = p.lexically_relative(root);
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

std::string runRoot() {
  if (const char* root = std::getenv("AGRI_FLY_RUN_ROOT"); root && *root) return root;
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.ros/agri_fly";
  throw ConfigError("AGRI_FLY_RUN_ROOT", "", "not set, and no HOME to default to");
}

std::string pathInRunRoot(const std::string& path, const std::string& root, const std::string& origin,
                          const std::string& key) {
  if (path.empty()) throw ConfigError(origin, key, "must not be empty");
  const fs::path given(path);
  for (const fs::path& part : given) {
    if (part == "..") throw ConfigError(origin, key, "'" + path + "' must not contain '..'");
  }
  std::error_code ec;
  // Symbolic links in the part that exists are followed: where a write would really land.
  const fs::path real_root = fs::weakly_canonical(fs::absolute(root), ec);
  if (ec) throw ConfigError(origin, key, "cannot resolve the run root " + root + ": " + ec.message());
  const fs::path target = given.is_absolute() ? given : fs::path(root) / given;
  fs::path real = fs::weakly_canonical(fs::absolute(target), ec);
  if (ec) throw ConfigError(origin, key, "cannot resolve '" + path + "': " + ec.message());
  if (!real.has_filename() && real != real.root_path()) real = real.parent_path();  // "dir/" is "dir"
  if (!inside(real, real_root)) {
    throw ConfigError(origin, key, "'" + path + "' is outside the run root " + real_root.string() +
                                       " (set AGRI_FLY_RUN_ROOT to write elsewhere)");
  }
  return real.string();
}

std::string makeFolderInRunRoot(const std::string& path, const std::string& origin, const std::string& key) {
  const std::string root = runRoot();
  const std::string dir = pathInRunRoot(path, root, origin, key);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw ConfigError(origin, key, "cannot create " + dir + ": " + ec.message());
  return pathInRunRoot(dir, root, origin, key);
}

}  // namespace agri_fly
