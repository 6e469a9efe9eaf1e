#pragma once
// Build a scene once, share it between processes and runs (docs/scenes.md, "Scene cache").
//
// A mission launch starts four processes that each need the same scene (simulator, renderer,
// scene manager, mission manager). Built in each, the scene costs four builds in parallel on the
// machine's cores. Through the cache the first process to ask builds it while holding a lock on
// the cache entry, writes it to the cache folder, and every other process (and every later run)
// reads it: a scene is a pure function of its key, so a read scene is the built one, bit for bit.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "agri_fly/scene/scene.h"

namespace agri_fly {

struct SceneCacheParams {
  std::string dir;              ///< the cache folder; "" = no cache: build in this process
  std::size_t max_entries = 8;  ///< scenes kept; beyond this the least recently used are deleted
};

/// The cache folder users get: $AGRI_FLY_SCENE_CACHE if set and not empty ("off" disables the cache),
/// else $XDG_CACHE_HOME/agri_fly/scenes, else $HOME/.cache/agri_fly/scenes; "" if none is known.
std::string defaultSceneCacheDir();

/// The key of a built scene: a digest of everything its geometry is a function of: the scene's
/// parameters (the bytes of `scene_file` and the seed in `params`), every species file in
/// models_dir/species, each imported mesh file, the cache format, and the source code of the
/// scene, plant and common modules (digested when agri_fly is built, so a changed generator never
/// reads an old scene). 16 hex digits. Throws ConfigError if the scene file cannot be read.
std::string sceneCacheKey(const std::string& scene_file, const SceneParams& params, const std::string& models_dir);

/// Writes a built scene to `path` (through a temporary file and a rename, so a reader sees all of
/// it or nothing). Host byte order: the cache is local to a machine. Throws std::runtime_error
/// "path: reason".
void writeSceneFile(const Scene& scene, const std::string& key, const std::string& path);

/// Reads a scene written by writeSceneFile with the same key; `params` become its params().
/// nullopt, with the reason in *why, if the file is missing, of another key or format version,
/// or truncated.
std::optional<Scene> readSceneFile(const std::string& path, const std::string& key, const SceneParams& params,
                                   std::string* why = nullptr);

/// What loadSceneShared tells its caller while it works (all optional).
struct SceneLoadEvents {
  SceneBuildProgress building;                     ///< this process builds the scene
  std::function<void(double waited_s)> waiting;    ///< another process is building it (every ~5 s)
  std::function<void(const std::string&)> warning; ///< the cache could not be used (the scene is built)
};

struct LoadedScene {
  Scene scene;
  bool from_cache = false;  ///< read from the cache (else built here)
  std::string scene_file;   ///< the scene file it was resolved to
  std::string cache_path;   ///< the entry read or written; "" without a cache
  double seconds = 0.0;     ///< wall time spent loading, waiting included [s]
};

/// Scene::load through the cache: reads scenes_dir/<name>.yaml (or a path), overrides its seed and
/// build threads if given, and returns the cached scene of its key, building and storing it first
/// if no process has. Processes asking for the same key at once wait for the one that builds it
/// (an advisory lock on the entry; reading an existing entry takes none). A cache that cannot be
/// used (unwritable folder, corrupt entry) is reported through events.warning and the scene is
/// built here. Throws ConfigError for a bad scene file or species, as Scene::load does.
LoadedScene loadSceneShared(const std::string& name_or_path, const std::string& scenes_dir,
                            const std::string& models_dir, std::optional<std::uint64_t> seed_override,
                            const SceneCacheParams& cache, const SceneLoadEvents& events = {},
                            std::optional<int> build_threads = std::nullopt);

}  // namespace agri_fly
