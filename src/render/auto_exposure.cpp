#include "agri_fly/render/auto_exposure.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace agri_fly {

std::string ExposureParams::validate() const {
  std::ostringstream why;
  if (!std::isfinite(ev)) why << "ev must be finite";
  else if (!(target_luminance > 0.0 && target_luminance < 1.0)) why << "target_luminance must be in (0, 1) (got " << target_luminance << ")";
  else if (!(adaptation_rate > 0.0 && adaptation_rate <= 1.0)) why << "adaptation_rate must be in (0, 1] (got " << adaptation_rate << ")";
  else if (!(std::isfinite(min_ev) && std::isfinite(max_ev) && min_ev <= max_ev))
    why << "min_ev must be <= max_ev, both finite (got " << min_ev << ", " << max_ev << ")";
  else if (automatic && !(ev >= min_ev && ev <= max_ev)) why << "ev (the start) must be in [min_ev, max_ev] (got " << ev << ")";
  return why.str();
}

AutoExposure::AutoExposure(const ExposureParams& params) : params_(params), ev_(params.ev) {
  const std::string why = params.validate();
  if (!why.empty()) throw std::invalid_argument("exposure: " + why);
}

float AutoExposure::gain() const { return static_cast<float>(std::exp2(ev_)); }

double AutoExposure::meanLuminance(const std::vector<std::uint8_t>& rgb, int width_px, int height_px) {
  if (width_px <= 0 || height_px <= 0 || rgb.size() < static_cast<std::size_t>(width_px) * height_px * 3) return 0.0;
  // Rec. 709 weights in 1/256 (54 + 183 + 19 = 256), summed in integers.
  std::uint64_t sum = 0, n = 0;
  for (int v = 0; v < height_px; v += 4) {
    const std::uint8_t* row = rgb.data() + static_cast<std::size_t>(v) * width_px * 3;
    for (int u = 0; u < width_px; u += 4, ++n) sum += 54u * row[3 * u] + 183u * row[3 * u + 1] + 19u * row[3 * u + 2];
  }
  return static_cast<double>(sum) / (256.0 * 255.0 * static_cast<double>(n));
}

void AutoExposure::update(const std::vector<std::uint8_t>& rgb, int width_px, int height_px) {
  if (!params_.automatic || rgb.empty()) return;
  // A black frame counts as one level of grey, so that the loop opens up by a bounded step.
  const double y = std::max(meanLuminance(rgb, width_px, height_px), 1.0 / 255.0);
  ev_ = std::clamp(ev_ + params_.adaptation_rate * std::log2(params_.target_luminance / y), params_.min_ev, params_.max_ev);
}

}  // namespace agri_fly
