// Structural plant models by name: the dispatch over the generators in vsp_grapevine.cpp,
// strawberry.cpp, tomato.cpp and lettuce.cpp.
#include "agri_fly/plants/structural_plants.h"

#include "agri_fly/common/yaml_reader.h"

namespace agri_fly {

bool isStructuralPlantModel(const std::string& model) {
  return model == "vsp_grapevine" || model == "strawberry" || model == "tomato" || model == "lettuce";
}

PlantGeometry generateStructuralPlant(const YamlReader& f, std::uint64_t seed, const PlantDetailParams& detail) {
  const std::string model = f.getString("model");
  if (model == "vsp_grapevine") return generateVspGrapevine(loadVspGrapevineParams(f), seed, detail);
  if (model == "strawberry") return generateStrawberry(loadStrawberryParams(f), seed, detail);
  if (model == "tomato") return generateTomato(loadTomatoParams(f), seed, detail);
  if (model == "lettuce") return generateLettuce(loadLettuceParams(f), seed, detail);
  f.fail("model", "unknown structural model '" + model + "'; known: lettuce, strawberry, tomato, vsp_grapevine");
}

}  // namespace agri_fly
