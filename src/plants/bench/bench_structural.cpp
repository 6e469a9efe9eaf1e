// Benchmark of the structural plant and structure generators: generation time and triangles per
// model at full and light detail. Timing here is measurement only; generation never reads a clock.
//
// Usage: bench_structural [models_dir] [repetitions]
// Last line: "bench_structural: <VSP vines generated per CPU second at default detail> vines/s" (CPU
// time, so the figure holds when other jobs share the cores; wall time is printed per row too).
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/structural_plants.h"
#include "agri_fly/plants/structures.h"

namespace {

using agri_fly::PlantDetailParams;
using agri_fly::PlantGeometry;

struct Result {
  double ms_per_plant;      ///< wall clock
  double cpu_ms_per_plant;  ///< process CPU time: robust when other jobs share the cores
  std::size_t triangles, parts;
};

Result measure(const std::function<PlantGeometry(std::uint64_t)>& make, int reps) {
  std::size_t triangles = 0, parts = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (int i = 0; i < reps; ++i) {
    const PlantGeometry g = make(static_cast<std::uint64_t>(i));
    triangles += g.mesh.triangleCount();
    parts += g.parts.size();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  return {1e3 * s / reps, 1e3 * cpu_s / reps, triangles / reps, parts / reps};
}

}  // namespace

int main(int argc, char** argv) {
  const std::string models = argc > 1 ? argv[1] : std::string(AGRI_FLY_SOURCE_DIR) + "/models";
  const int reps = argc > 2 ? std::max(1, std::atoi(argv[2])) : 20;
  PlantDetailParams full;
  full.leaf_single_quad = false;
  PlantDetailParams standard;  // the PlantDetailParams defaults
  PlantDetailParams light;
  light.trunk_facets = 4;
  light.branch_facets = 3;
  light.max_meshed_level = 1;
  light.fruit_subdivisions = 0;

  std::printf("%-20s %-9s %10s %10s %10s %8s\n", "model", "detail", "wall_ms", "cpu_ms", "triangles", "parts");
  double vine_ms = 0.0;
  for (const std::string species : {"vsp_grapevine", "strawberry", "tomato", "lettuce"}) {
    const agri_fly::YamlReader file = agri_fly::YamlReader::fromFile(models + "/species/" + species + ".yaml");
    const std::pair<const char*, PlantDetailParams> details[] = {{"full", full}, {"default", standard}, {"light", light}};
    for (const auto& [name, detail] : details) {
      const PlantDetailParams d = detail;
      const Result r = measure([&](std::uint64_t seed) { return agri_fly::generateStructuralPlant(file, seed, d); }, reps);
      std::printf("%-20s %-9s %10.3f %10.3f %10zu %8zu\n", species.c_str(), name, r.ms_per_plant, r.cpu_ms_per_plant,
                  r.triangles, r.parts);
      if (species == "vsp_grapevine" && std::string(name) == "default") vine_ms = r.cpu_ms_per_plant;
    }
  }
  const std::pair<const char*, std::function<PlantGeometry(std::uint64_t)>> structures[] = {
      {"trellis_30m", [&](std::uint64_t) { return agri_fly::generateTrellis(agri_fly::TrellisParams(), standard); }},
      {"greenhouse_40x24m",
       [&](std::uint64_t) { return agri_fly::generateGreenhouseFrame(agri_fly::GreenhouseFrameParams(), standard); }},
      {"bench_10m", [&](std::uint64_t) { return agri_fly::generateBench(agri_fly::BenchParams(), standard); }},
      {"strawberry_table_20m",
       [&](std::uint64_t) { return agri_fly::generateStrawberryTable(agri_fly::StrawberryTableParams(), standard); }},
      {"rack_4_tiers",
       [&](std::uint64_t) { return agri_fly::generateVerticalFarmRack(agri_fly::VerticalFarmRackParams(), standard); }},
  };
  for (const auto& [name, make] : structures) {
    const Result r = measure(make, reps);
    std::printf("%-20s %-9s %10.3f %10.3f %10zu %8zu\n", name, "default", r.ms_per_plant, r.cpu_ms_per_plant, r.triangles,
                r.parts);
  }
  std::printf("bench_structural: %.1f vines/s\n", vine_ms > 0.0 ? 1e3 / vine_ms : 0.0);
  return 0;
}
