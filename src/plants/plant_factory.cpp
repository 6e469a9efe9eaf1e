#include "agri_fly/plants/plant_factory.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/yaml_reader.h"

#include "agri_fly/plants/structural_plants.h"
#include "agri_fly/plants/weber_penn.h"

namespace agri_fly {

namespace {

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

}  // namespace

PlantFactory::PlantFactory(std::string models_dir) : models_dir_(std::move(models_dir)) {
  registerModel("weber_penn", [](const YamlReader& file, std::uint64_t seed, const PlantDetailParams& detail) {
    const WeberPennParams params = loadWeberPennSpecies(file);
    throwIfInvalid(params.validate(), file.file());
    return generateWeberPennTree(params, seed, detail);
  });
  for (const char* model : {"vsp_grapevine", "strawberry", "tomato", "lettuce"}) {
    registerModel(model, [](const YamlReader& file, std::uint64_t seed, const PlantDetailParams& detail) {
      return generateStructuralPlant(file, seed, detail);
    });
  }
}

void PlantFactory::registerModel(const std::string& model, Generator generator) {
  generators_[model] = std::move(generator);
}

std::vector<std::string> PlantFactory::modelNames() const {
  std::vector<std::string> names;
  for (const auto& [name, generator] : generators_) names.push_back(name);
  return names;
}

std::vector<std::string> PlantFactory::speciesNames() const {
  std::vector<std::string> names;
  const std::filesystem::path dir = std::filesystem::path(models_dir_) / "species";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return names;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string PlantFactory::speciesPath(const std::string& species) const {
  return (std::filesystem::path(models_dir_) / "species" / (species + ".yaml")).string();
}

PlantGeometry PlantFactory::make(const std::string& species, std::uint64_t seed, const PlantDetailParams& detail,
                                 double scale) const {
  const std::vector<std::string> valid = speciesNames();
  if (std::find(valid.begin(), valid.end(), species) == valid.end()) {
    throw ConfigError(models_dir_ + "/species", species,
                      "unknown species '" + species + "'; valid species: " + joinNames(valid));
  }
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw ConfigError(speciesPath(species), "scale", "plant scale must be a finite number > 0");
  }
  const YamlReader file = YamlReader::fromFile(speciesPath(species));
  const std::string model = file.getString("model");
  const auto it = generators_.find(model);
  if (it == generators_.end()) {
    file.fail("model", "unknown model '" + model + "'; known models: " + joinNames(modelNames()));
  }
  PlantGeometry plant = it->second(file, seed, detail);
  if (plant.species.empty()) plant.species = species;
  if (scale != 1.0) scalePlantGeometry(&plant, scale);
  return plant;
}

void scalePlantGeometry(PlantGeometry* plant, double scale) {
  const float s = static_cast<float>(scale);
  for (auto& v : plant->mesh.vertices_m) v *= s;
  for (auto& part : plant->parts) {
    part.position_m *= s;
    part.size_m *= s;
  }
  for (auto& c : plant->capsules) {
    c.a_m *= s;
    c.b_m *= s;
    c.radius_m *= s;
  }
}

}  // namespace agri_fly
