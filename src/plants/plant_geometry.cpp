#include "agri_fly/plants/plant_geometry.h"

namespace agri_fly {

std::string PlantDetailParams::validate() const {
  if (trunk_facets < 3) return "trunk_facets: must be >= 3";
  if (branch_facets < 3) return "branch_facets: must be >= 3";
  if (max_meshed_level < 0) return "max_meshed_level: must be >= 0";
  if (fruit_subdivisions < 0 || fruit_subdivisions > 5) return "fruit_subdivisions: must be in 0..5";
  return "";
}

}  // namespace agri_fly
