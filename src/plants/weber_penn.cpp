// The Weber-Penn tree generator (Weber & Penn, "Creation and Rendering of Realistic Trees",
// SIGGRAPH 1995): the paper's shape and taper functions and the generator's entry point. The
// builder itself is in weber_penn_builder.h.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agri_fly/plants/weber_penn.h"
#include "weber_penn_builder.h"

namespace agri_fly {

using weber_penn_detail::kPi;
using weber_penn_detail::TreeBuilder;

double weberPennShapeRatio(const WeberPennParams& params, int shape, double r) {
  switch (shape) {
    case 0: return 0.2 + 0.8 * r;
    case 1: return 0.2 + 0.8 * std::sin(kPi * r);
    case 2: return 0.2 + 0.8 * std::sin(0.5 * kPi * r);
    case 3: return 1.0;
    case 4: return 0.5 + 0.5 * r;
    case 5: return r <= 0.7 ? r / 0.7 : (1.0 - r) / 0.3;
    case 6: return 1.0 - 0.8 * r;
    case 7: return r <= 0.7 ? 0.5 + 0.5 * r / 0.7 : 0.5 + 0.5 * (1.0 - r) / 0.3;
    case 8: {
      if (r < 0.0 || r > 1.0) return 0.0;
      const double peak = params.prune_width_peak;
      // Continuous at r = 1 - peak (the paper's second branch divides by 1 - peak, continuous only at .5).
      if (r < 1.0 - peak) return std::pow(r / (1.0 - peak), params.prune_power_high);
      return std::pow((1.0 - r) / peak, params.prune_power_low);
    }
    default: return 1.0;
  }
}

double weberPennTaperedRadius(double radius_m, double length_m, double taper, double z_m) {
  const double z = length_m > 0.0 ? std::min(std::max(z_m / length_m, 0.0), 1.0) : 1.0;
  const double unit_taper = taper <= 1.0 ? taper : taper <= 2.0 ? 2.0 - taper : 0.0;
  double r = radius_m * (1.0 - unit_taper * z);
  if (taper > 1.0 && r > 0.0) {
    const double z2 = (1.0 - z) * length_m;
    const double depth = (taper < 2.0 || z2 < r) ? 1.0 : taper - 2.0;
    const double z3 = taper < 2.0 ? z2 : std::abs(z2 - 2.0 * r * std::floor(z2 / (2.0 * r) + 0.5));
    if (taper > 2.0 || z3 < r) {
      const double under = std::max(0.0, r * r - (z3 - r) * (z3 - r));
      r = (1.0 - depth) * r + depth * std::sqrt(under);
    }
  }
  return std::max(0.0, r);
}

PlantGeometry generateWeberPennTree(const WeberPennParams& params, std::uint64_t seed,
                                    const PlantDetailParams& detail, WeberPennStats* stats) {
  const std::string reason = params.validate();
  if (!reason.empty()) throw std::invalid_argument("WeberPennParams: " + reason);
  const std::string detail_reason = detail.validate();
  if (!detail_reason.empty()) throw std::invalid_argument("PlantDetailParams: " + detail_reason);
  WeberPennStats local_stats;
  if (!stats) stats = &local_stats;
  *stats = WeberPennStats{};
  PlantGeometry out;
  out.species = params.species;
  TreeBuilder builder(params, seed, &out, stats);
  builder.build();
  builder.capsules();
  builder.mesh(detail);
  return out;
}

}  // namespace agri_fly
