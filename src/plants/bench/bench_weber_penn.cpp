// Weber-Penn benchmark and species survey: per species, over a number of seeds, the time to build one
// tree, its triangle counts per detail level, part counts, height and crown width.
// Usage: bench_weber_penn [models_dir] [seeds=5] [species,...]
// Light detail: trunk 6 / branch 3 facets, levels <= 1 meshed, quad leaves, 20-triangle fruit.
// Last line: "bench_weber_penn: <ms> ms/tree" (almond, default detail, median CPU time over the seeds,
// after one warm-up tree).
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/weber_penn.h"

using namespace agri_fly;

namespace {

// Process CPU time (user + system, which includes the page faults of fresh output memory) [ms]: on a
// shared 2-core machine wall time mostly measures the other processes.
double cpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
#ifdef AGRI_FLY_SOURCE_DIR
  std::string models = std::string(AGRI_FLY_SOURCE_DIR) + "/models/species";
#else
  std::string models = "models/species";
#endif
  if (argc > 1) models = argv[1];
  const int seeds = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  std::vector<std::string> names;
  if (argc > 3) {
    std::string list = argv[3];
    std::size_t pos = 0;
    while (pos != std::string::npos) {
      const std::size_t comma = list.find(',', pos);
      names.push_back(list.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
      pos = comma == std::string::npos ? comma : comma + 1;
    }
  } else {
    for (const auto& e : std::filesystem::directory_iterator(models)) {
      if (e.path().extension() != ".yaml") continue;
      try {
        if (YamlReader::fromFile(e.path().string()).getString("model") == "weber_penn")
          names.push_back(e.path().stem().string());
      } catch (const ConfigError&) {
      }
    }
    std::sort(names.begin(), names.end());
  }
  PlantDetailParams full;
  full.leaf_single_quad = false;
  const PlantDetailParams standard;
  PlantDetailParams light;
  light.trunk_facets = 6;
  light.branch_facets = 3;
  light.max_meshed_level = 1;
  light.fruit_subdivisions = 0;
  std::printf("%-14s %7s %11s %11s %9s %9s %9s %7s %7s %6s %10s %10s\n", "species", "ms/tree", "height_m",
              "crown_m", "tris_full", "tris_std", "tris_lt", "stems", "leaves", "fruit", "capsules", "parts");
  double almond_ms = -1.0;
  for (const std::string& name : names) {
    const std::string path = models + "/" + name + ".yaml";
    WeberPennParams p;
    try {
      p = loadWeberPennSpecies(YamlReader::fromFile(path));
      throwIfInvalid(p.validate(), path);
    } catch (const ConfigError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
    std::vector<double> ms, h, crown, tf, ts, tl, stems, leaves, fruit, caps, parts;
    generateWeberPennTree(p, 999, standard);  // warm-up: the first tree also pays for fresh heap pages
    for (int s = 0; s < seeds; ++s) {
      const double t0 = cpuMs();
      WeberPennStats st;
      const PlantGeometry g = generateWeberPennTree(p, 1000 + s, standard, &st);
      ms.push_back(cpuMs() - t0);
      const auto b = g.mesh.bounds();
      h.push_back(b.max().z());
      crown.push_back(0.5 * ((b.max().x() - b.min().x()) + (b.max().y() - b.min().y())));
      ts.push_back(g.mesh.triangleCount());
      tf.push_back(generateWeberPennTree(p, 1000 + s, full).mesh.triangleCount());
      tl.push_back(generateWeberPennTree(p, 1000 + s, light).mesh.triangleCount());
      int n = 0;
      for (int l = 0; l < 9; ++l) n += st.stems_per_level[l];
      stems.push_back(n);
      leaves.push_back(st.leaves);
      fruit.push_back(st.fruit);
      caps.push_back(g.capsules.size());
      parts.push_back(g.parts.size());
    }
    auto range = [](const std::vector<double>& v) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.1f-%.1f", *std::min_element(v.begin(), v.end()),
                    *std::max_element(v.begin(), v.end()));
      return std::string(buf);
    };
    const double m = median(ms);
    if (name == "almond") almond_ms = m;
    std::printf("%-14s %7.1f %11s %11s %9.0f %9.0f %9.0f %7.0f %7.0f %6.0f %10.0f %10.0f\n", name.c_str(), m,
                range(h).c_str(), range(crown).c_str(), median(tf), median(ts), median(tl), median(stems),
                median(leaves), median(fruit), median(caps), median(parts));
  }
  if (almond_ms >= 0.0) std::printf("bench_weber_penn: %.1f ms/tree\n", almond_ms);
  return 0;
}
