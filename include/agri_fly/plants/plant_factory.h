#pragma once
// Builds any plant by species name: reads models/species/<name>.yaml, dispatches on its top-level
// `model:` key (weber_penn, vsp_grapevine, strawberry, tomato, lettuce) to the generator, and
// scales the result. Scenes and tools use only this, so a new model needs one registration here.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "agri_fly/plants/plant_geometry.h"

namespace agri_fly {

class YamlReader;

class PlantFactory {
 public:
  /// Makes one plant from a parsed species file (the whole file, rooted at the top level).
  using Generator =
      std::function<PlantGeometry(const YamlReader& species_file, std::uint64_t seed, const PlantDetailParams&)>;

  /// `models_dir` holds species/<name>.yaml. The built-in models whose generators are compiled
  /// into the plants module are registered here.
  explicit PlantFactory(std::string models_dir);

  /// Adds (or replaces) the generator for a `model:` value; tests and plug-ins use this.
  void registerModel(const std::string& model, Generator generator);
  /// The `model:` values this factory can build, sorted.
  std::vector<std::string> modelNames() const;

  /// Species files found in models_dir/species (file names without .yaml), sorted.
  std::vector<std::string> speciesNames() const;
  /// The path of a species file (it may not exist).
  std::string speciesPath(const std::string& species) const;

  /// One plant in its own frame, every length multiplied by `scale` (> 0). Part ids start at 1.
  /// Same species file + seed + detail + scale => identical geometry.
  /// Throws ConfigError: unknown species (the reason lists the valid ones), a species file whose
  /// `model` is unknown (lists the known ones), or a generator's own parameter error.
  PlantGeometry make(const std::string& species, std::uint64_t seed, const PlantDetailParams& detail,
                     double scale = 1.0) const;

  const std::string& modelsDir() const { return models_dir_; }

 private:
  std::string models_dir_;
  std::map<std::string, Generator> generators_;
};

/// Multiplies every length of a plant (mesh, part positions and sizes, capsules) by `scale`.
void scalePlantGeometry(PlantGeometry* plant, double scale);

}  // namespace agri_fly
