#pragma once
// What a camera sees where no geometry is drawn: the sky's radiance from the CIE standard clear
// sky (ISO 15469:2004 / CIE S 011/E:2003, type 12), whitening towards the horizon as the air mass
// grows, and below the horizon the ground beyond the view distance seen through the air
// (Koschmieder's law). Colours are the renderer's 8-bit scale over 255 (before clamping). World
// frame: z up. docs/renderer.md, "Sky and distance".
#include <Eigen/Core>

#include "agri_fly/common/triangle_mesh.h"

namespace agri_fly {

struct SkyModelParams {
  Rgb8 zenith_color{150, 195, 235};   ///< the sky's chromaticity at the zenith (its brightness is zenith_luminance's)
  Rgb8 horizon_color{222, 228, 235};  ///< ... and at the horizon, where the air mass is ~38
  /// Luminance (Rec. 709 weights, 0..1 of full scale) of the zenith; the rest of the sky follows
  /// the CIE distribution relative to it.
  float zenith_luminance = 0.6f;
  /// Meteorological visibility [m]: contrast falls to 2 % over this distance (extinction
  /// 3.912 / visibility_m). 20 km: a clear rural day.
  float visibility_m = 20000.0f;
  /// Rayleigh optical depth at 550 nm at sea level (0.097, Bucholtz 1995): how fast the sky
  /// whitens from zenith to horizon with the air mass.
  float rayleigh_optical_depth = 0.097f;
};

/// The CIE standard general sky's luminance relative to the zenith's, L / L_zenith, for type 12
/// (clear sky, low turbidity: gradation a = -1, b = -0.32; indicatrix c = 10, d = -3, e = 0.45):
/// f(chi) phi(Z) / (f(Z_s) phi(0)), with phi(Z) = 1 + a exp(b / cos Z) (1 at the horizon) and
/// f(chi) = 1 + c (exp(d chi) - exp(d pi / 2)) + e cos^2 chi. zenith_angle_rad Z of the sky element
/// (<= pi / 2), sun_zenith_rad Z_s, angle_to_sun_rad chi.
double cieClearSkyRelativeLuminance(double zenith_angle_rad, double sun_zenith_rad, double angle_to_sun_rad);

/// Kasten & Young's (1989) relative optical air mass at zenith angle Z (1 at the zenith, ~38 at the
/// horizon).
double relativeAirMass(double zenith_angle_rad);

/// The sky's colour (0..1 per channel, unclamped) in the unit direction `up_hemisphere_dir`
/// (world, z >= 0; below the horizon the horizon's) with the sun towards `sun_dir` (unit, world).
Eigen::Vector3f skyColor(const SkyModelParams& p, const Eigen::Vector3f& direction, const Eigen::Vector3f& sun_dir);

/// The colour in a unit direction below the horizon from `height_m` over a ground plane of lit
/// colour `ground_lit` (0..1): the ground at distance height / sin(depression) seen through the
/// air, ground_lit T + horizon sky (1 - T), T = exp(-3.912 distance / visibility_m).
Eigen::Vector3f distantGroundColor(const SkyModelParams& p, const Eigen::Vector3f& direction,
                                   const Eigen::Vector3f& sun_dir, const Eigen::Vector3f& ground_lit, double height_m);

}  // namespace agri_fly
