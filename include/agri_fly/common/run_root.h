#pragma once
// The one folder the nodes write into (run folders, datasets, bags, scene exports): a path from a
// parameter or a service request is taken only if it stays inside it. The services are reachable
// by anyone who can reach the ROS master; this keeps them from writing anywhere else.
#include <string>

namespace agri_fly {

/// The run root: $AGRI_FLY_RUN_ROOT when set and not empty, else $HOME/.ros/agri_fly. Throws
/// ConfigError when neither variable is set.
std::string runRoot();

/// `path` as an absolute, normalised path inside `root`, for writing. A relative path is taken
/// relative to `root`. Refused with ConfigError(`origin`, `key`, reason): an empty path, a `..`
/// component, and a path that is (or, through a symbolic link in its existing part, leads)
/// outside `root`. Creates nothing; `root` need not exist yet.
std::string pathInRunRoot(const std::string& path, const std::string& root, const std::string& origin,
                          const std::string& key);

/// pathInRunRoot(path, runRoot(), origin, key), then creates the folder (and its parents) and
/// checks again: a link put in place meanwhile cannot lead out.
std::string makeFolderInRunRoot(const std::string& path, const std::string& origin, const std::string& key);

}  // namespace agri_fly
