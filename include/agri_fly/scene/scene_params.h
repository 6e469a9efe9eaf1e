#pragma once
// The scene file (scenes/<name>.yaml): what is planted where. Documented in docs/scenes.md.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "agri_fly/common/triangle_mesh.h"
#include "agri_fly/plants/plant_geometry.h"
#include "agri_fly/plants/structures.h"

namespace agri_fly {

class YamlReader;

/// One entry of a weighted species mix.
struct SpeciesWeight {
  std::string species;  ///< a file name in models/species (without .yaml)
  double weight = 1.0;  ///< relative, > 0
};

/// One level of detail: the generator's detail controls and the camera distance up to which it is used.
struct SceneLodParams {
  PlantDetailParams detail;
  float max_distance_m = 1e9f;  ///< a renderer switches to the next LOD beyond this distance [m]
};

/// A trellis along every row of a block (posts and wires, e.g. a VSP vineyard); the posts and
/// wires themselves are the plants module's TrellisParams (structures.h).
struct RowTrellisParams {
  bool enabled = false;
  double end_overhang_m = 1.0;  ///< the trellis extends this far beyond the first and last plant [m], >= 0
  TrellisParams trellis;        ///< row_length_m is set per row by the scene
  std::string validate() const;
};

/// A rectangular grid of plants: `rows` rows of `plants_per_row` plants.
struct PlantBlockParams {
  std::string name = "block";
  std::vector<SpeciesWeight> species;   ///< one species, or a weighted mix drawn per plant
  int rows = 1;                          ///< >= 1
  int plants_per_row = 1;                ///< >= 1
  double row_spacing_m = 6.5;            ///< distance between rows [m], > 0
  double plant_spacing_m = 5.5;          ///< distance between plants in a row [m], > 0
  /// World position of the first plant of the first row [m]; z is the planting height (0: ground).
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  /// Direction in which a row runs, from world +x counter-clockwise [deg]; rows are stacked to its left.
  double row_direction_deg = 0.0;
  /// Planting heights [m] (e.g. rack tiers): the grid is repeated at each; empty = {origin_m.z}.
  std::vector<double> tier_heights_m;
  double scale_mean = 1.0;              ///< mean size factor applied to every plant, > 0
  double scale_sigma = 0.0;             ///< standard deviation of the size factor (clamped to +-3 sigma), >= 0
  double yaw_jitter_deg = 180.0;        ///< plant yaw ~ U(-j, +j) [deg], >= 0 (180: any heading)
  double position_jitter_m = 0.0;       ///< per-axis (x, y) Gaussian standard deviation of the position [m], >= 0
  double missing_probability = 0.0;     ///< probability that a slot stays empty, in [0, 1)
  std::vector<SceneLodParams> lods;     ///< lods[0] = full detail; empty = {default detail}
  RowTrellisParams trellis;
  std::string validate() const;
};

/// A stand-alone structure from the plants module (structures.h), placed in the scene.
struct StructureParams {
  /// "greenhouse_frame", "bench", "strawberry_table", "vertical_farm_rack" or "trellis".
  std::string type;
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  ///< the centre of its footprint on the floor [m]
  double yaw_deg = 0.0;                   ///< its length (+x of its frame) runs along this direction [deg]
  GreenhouseFrameParams greenhouse_frame; ///< used when type == "greenhouse_frame"
  BenchParams bench;                      ///< ... "bench"
  StrawberryTableParams strawberry_table; ///< ... "strawberry_table"
  VerticalFarmRackParams vertical_farm_rack;  ///< ... "vertical_farm_rack"
  TrellisParams trellis;                  ///< ... "trellis"
  std::string validate() const;
};

/// An external mesh (OBJ, PLY, glTF, e.g. exported by Helios) placed as one plant; part labels
/// come from its group / material names (see scene_mesh_io.h).
struct ImportedMeshParams {
  std::string file;                 ///< absolute, or relative to the scene file's folder
  std::string species = "imported"; ///< the name it gets in plants()
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  ///< [m]
  double yaw_deg = 0.0;             ///< [deg]
  double scale = 1.0;               ///< e.g. 0.01 for a mesh in cm, > 0
  bool z_up = true;                 ///< false: the file is y-up (glTF convention) and is rotated to z-up
  std::string validate() const;
};

struct GroundParams {
  bool enabled = true;
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();  ///< [m]
  Eigen::Vector2d size_m{100.0, 100.0};                 ///< extent along x and y [m]
  Rgb8 color{110, 90, 60};
  std::string validate() const;
};

struct SceneParams {
  std::string name = "scene";
  std::uint64_t seed = 1;
  GroundParams ground;
  std::vector<PlantBlockParams> blocks;
  std::vector<StructureParams> structures;
  std::vector<ImportedMeshParams> imports;
  int build_threads = 2;  ///< plants built in parallel; results do not depend on it
  std::string validate() const;
};

/// Parses a scene file. Throws ConfigError naming the file and key (including validate() failures).
SceneParams loadSceneParams(const YamlReader& scene_file);

/// A scene name ("almond_orchard") resolves to scenes_dir/<name>.yaml; anything with a '/' or a
/// .yaml suffix is a path. Throws ConfigError when the file does not exist (listing known scenes).
std::string resolveScenePath(const std::string& name_or_path, const std::string& scenes_dir);

/// Digest of a scene file's bytes: "fnv1a64:" + the 64-bit FNV-1a hash in 16 lower-case hex
/// digits. Recorded with the scene (scene/plants) so that a replay can tell the file changed.
/// Throws ConfigError naming the path when it cannot be read.
std::string sceneFileDigest(const std::string& path);

/// Scene names (file stems) in scenes_dir, sorted.
std::vector<std::string> sceneNames(const std::string& scenes_dir);

}  // namespace agri_fly
