#include "agri_fly/render/sky_model.h"

#include <algorithm>
#include <cmath>

namespace agri_fly {

namespace {

// Rec. 709 luminance of a linear colour.
float luminance(const Eigen::Vector3f& c) { return 0.2126f * c.x() + 0.7152f * c.y() + 0.0722f * c.z(); }

// The colour's chromaticity scaled to unit luminance.
Eigen::Vector3f unitLuminance(const Rgb8& c) {
  const Eigen::Vector3f v(c.r / 255.0f, c.g / 255.0f, c.b / 255.0f);
  const float y = luminance(v);
  return y > 0.0f ? Eigen::Vector3f(v / y) : Eigen::Vector3f::Ones();
}

}  // namespace

double cieClearSkyRelativeLuminance(double zenith_angle_rad, double sun_zenith_rad, double angle_to_sun_rad) {
  constexpr double a = -1.0, b = -0.32, c = 10.0, d = -3.0, e = 0.45;
  // phi(Z) -> 1 at the horizon (exp(b / cos Z) -> 0 as cos Z -> 0+).
  auto gradation = [](double Z) {
    const double cz = std::cos(std::min(Z, M_PI / 2));
    return cz > 0.0 ? 1.0 + a * std::exp(b / cz) : 1.0;
  };
  auto indicatrix = [](double chi) {
    const double cc = std::cos(chi);
    return 1.0 + c * (std::exp(d * chi) - std::exp(d * M_PI / 2)) + e * cc * cc;
  };
  return indicatrix(angle_to_sun_rad) * gradation(zenith_angle_rad) / (indicatrix(sun_zenith_rad) * gradation(0.0));
}

double relativeAirMass(double zenith_angle_rad) {
  const double z_deg = std::clamp(zenith_angle_rad * 180.0 / M_PI, 0.0, 90.0);
  return 1.0 / (std::cos(z_deg * M_PI / 180.0) + 0.50572 * std::pow(96.07995 - z_deg, -1.6364));
}

Eigen::Vector3f skyColor(const SkyModelParams& p, const Eigen::Vector3f& direction, const Eigen::Vector3f& sun_dir) {
  // Below the horizon the sky is the horizon's in that azimuth.
  Eigen::Vector3f dir(direction.x(), direction.y(), std::max(direction.z(), 0.0f));
  if (!(dir.squaredNorm() > 1e-12f)) dir = Eigen::Vector3f::UnitZ();
  dir.normalize();
  const Eigen::Vector3f sun = sun_dir.normalized();
  const double Z = std::acos(std::clamp(static_cast<double>(dir.z()), -1.0, 1.0));
  const double Zs = std::acos(std::clamp(static_cast<double>(sun.z()), 0.0, 1.0));
  const double chi = std::acos(std::clamp(static_cast<double>(dir.dot(sun)), -1.0, 1.0));
  const double relative = cieClearSkyRelativeLuminance(Z, Zs, chi);
  // Whiter where the path through the air is longer: the share of the horizon's colour grows as
  // 1 - exp(-tau (m - 1)), 0 at the zenith.
  const float w = static_cast<float>(1.0 - std::exp(-p.rayleigh_optical_depth * (relativeAirMass(Z) - 1.0)));
  const Eigen::Vector3f chroma = (1.0f - w) * unitLuminance(p.zenith_color) + w * unitLuminance(p.horizon_color);
  return chroma * static_cast<float>(relative) * p.zenith_luminance;
}

Eigen::Vector3f distantGroundColor(const SkyModelParams& p, const Eigen::Vector3f& direction,
                                   const Eigen::Vector3f& sun_dir, const Eigen::Vector3f& ground_lit, double height_m) {
  const Eigen::Vector3f horizon = skyColor(p, Eigen::Vector3f(direction.x(), direction.y(), 0.0f), sun_dir);
  const double down = -direction.normalized().z();
  if (!(down > 0.0)) return horizon;
  const double distance_m = std::max(height_m, 0.0) / down;
  const float T = static_cast<float>(std::exp(-3.912 * distance_m / p.visibility_m));
  return T * ground_lit + (1.0f - T) * horizon;
}

}  // namespace agri_fly
