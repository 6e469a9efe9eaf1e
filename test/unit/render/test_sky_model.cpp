// The sky and the ground beyond the view distance (RendererParams::sky_model): the sky's
// luminance against the CIE standard clear sky as ISO 15469 gives it, the rendered sky against
// the model pixel by pixel, the distant ground against Koschmieder's law, and depth and ids
// unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "agri_fly/render/osmesa_renderer.h"
#include "agri_fly/render/sky_model.h"
#include "analytic_meshes.h"

namespace agri_fly {
namespace {

using test::lookAt;

// ISO 15469:2004 / CIE S 011/E:2003, sky type 12 (clear, low turbidity), written out here on its own.
double cieType12(double Z, double Zs, double chi) {
  auto phi = [](double z) { return z >= M_PI / 2 ? 1.0 : 1.0 - std::exp(-0.32 / std::cos(z)); };
  auto f = [](double x) { return 1.0 + 10.0 * (std::exp(-3.0 * x) - std::exp(-3.0 * M_PI / 2)) + 0.45 * std::cos(x) * std::cos(x); };
  return f(chi) * phi(Z) / (f(Zs) * phi(0.0));
}

double luminance(const Eigen::Vector3f& c) { return 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z(); }

Eigen::Vector3f unit(double elevation_deg, double azimuth_deg) {
  const double el = elevation_deg * M_PI / 180, az = azimuth_deg * M_PI / 180;
  return Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)).cast<float>();
}

PinholeCameraParams camera(int w, int h, double hfov_deg) { return test::pinholeCamera(w, h, hfov_deg, "sky"); }

TEST(SkyModel, LuminanceIsTheCieClearSkyRelativeToTheZenith) {
  SkyModelParams p;
  const Eigen::Vector3f sun = unit(40.0, 30.0);
  const double Zs = 50.0 * M_PI / 180;
  int checked = 0;
  for (double el = 1.0; el <= 90.0; el += 7.0)
    for (double az = 0.0; az < 360.0; az += 15.0) {
      const Eigen::Vector3f d = unit(el, az);
      const double chi = std::acos(std::clamp(static_cast<double>(d.dot(sun)), -1.0, 1.0));
      const double expected = cieType12((90.0 - el) * M_PI / 180, Zs, chi);
      EXPECT_NEAR(cieClearSkyRelativeLuminance((90.0 - el) * M_PI / 180, Zs, chi), expected, 1e-12);
      // The colour's luminance is the zenith's times the distribution, whatever its chromaticity.
      EXPECT_NEAR(luminance(skyColor(p, d, sun)) / p.zenith_luminance, expected, 2e-5 * (1 + expected));
      ++checked;
    }
  EXPECT_GT(checked, 300);
  // The zenith is the reference; the sky is brightest round the sun and darkest about 90 deg from it.
  EXPECT_NEAR(luminance(skyColor(p, Eigen::Vector3f::UnitZ(), sun)), p.zenith_luminance, 1e-6);
  EXPECT_GT(luminance(skyColor(p, unit(40.0, 35.0), sun)), 2.5 * luminance(skyColor(p, unit(40.0, 210.0), sun)));
}

TEST(SkyModel, WhitensWithTheAirMassAndIsZenithColouredOverhead) {
  SkyModelParams p;
  // Kasten & Young: 1 at the zenith, 37.9 at the horizon, 1 / cos Z at moderate angles.
  EXPECT_NEAR(relativeAirMass(0.0), 1.0, 1e-3);
  EXPECT_NEAR(relativeAirMass(M_PI / 2), 37.9, 0.2);
  EXPECT_NEAR(relativeAirMass(60.0 * M_PI / 180), 2.0, 0.01);
  const Eigen::Vector3f sun = unit(60.0, 0.0);
  const Eigen::Vector3f zenith = skyColor(p, Eigen::Vector3f::UnitZ(), sun);
  const Eigen::Vector3f horizon = skyColor(p, unit(0.0, 180.0), sun);
  // Chromaticity (blue over red): the zenith colour's at the zenith, near the horizon colour's there.
  const double zenith_ratio = static_cast<double>(p.zenith_color.b) / p.zenith_color.r;
  const double horizon_ratio = static_cast<double>(p.horizon_color.b) / p.horizon_color.r;
  EXPECT_NEAR(zenith.z() / zenith.x(), zenith_ratio, 1e-4);
  const double w = 1.0 - std::exp(-p.rayleigh_optical_depth * (relativeAirMass(M_PI / 2) - 1.0));
  EXPECT_GT(w, 0.95);
  EXPECT_NEAR(horizon.z() / horizon.x(), horizon_ratio, 0.05 * (zenith_ratio - horizon_ratio));
}

TEST(SkyDome, RenderedSkyFollowsTheModelAndLeavesDepthAndIdsAlone) {
  RendererParams with;
  with.sky_model = true;
  with.sun_direction = unit(35.0, 60.0);
  RendererParams without = with;
  without.sky_model = false;
  OsmesaRenderer sky(with), flat(without);
  // A box in front, so that drawn pixels keep their colour, depth and id.
  for (OsmesaRenderer* r : {&sky, &flat}) r->addMesh(test::box({6.0f, -0.5f, 0.5f}, {7.0f, 0.5f, 3.0f}, 9));
  const PinholeCameraParams c = camera(240, 180, 90.0);
  const Eigen::Isometry3d pose = lookAt({0, 0, 1.5}, {10, -4, 6});  // up into the sky, away from the sun
  const RenderedFrame a = sky.render(c, pose), b = flat.render(c, pose);
  ASSERT_EQ(a.depth_m.size(), b.depth_m.size());
  EXPECT_EQ(0, std::memcmp(a.depth_m.data(), b.depth_m.data(), a.depth_m.size() * sizeof(float)));
  EXPECT_EQ(a.instance, b.instance);
  int sky_pixels = 0, box_pixels = 0;
  double error_sum = 0, worst = 0;
  for (int v = 0; v < c.height_px; ++v)
    for (int u = 0; u < c.width_px; ++u) {
      const std::size_t i = a.index(u, v);
      if (a.instance[i] == 9u) {
        ++box_pixels;
        for (int k = 0; k < 3; ++k) ASSERT_EQ(a.rgb[3 * i + k], b.rgb[3 * i + k]);
        continue;
      }
      const Eigen::Vector3f d = (pose.linear() * c.rayDirection(u, v)).normalized().cast<float>();
      if (d.z() < 0.02f) continue;  // the ground's half (no ground given here: the horizon's sky)
      const Eigen::Vector3f model = skyColor(with.sky, d, with.sun_direction.normalized()).cwiseMin(1.0f);
      const Eigen::Vector3f seen(a.rgb[3 * i] / 255.0f, a.rgb[3 * i + 1] / 255.0f, a.rgb[3 * i + 2] / 255.0f);
      const double e = (seen - model).cwiseAbs().maxCoeff();
      error_sum += e;
      worst = std::max(worst, e);
      ++sky_pixels;
    }
  ASSERT_GT(sky_pixels, 10000);
  ASSERT_GT(box_pixels, 200);
  // The dome is coloured at its vertices (rings 0.3-15 deg apart, 3.75 deg of azimuth) and
  // interpolated between: the image follows the model to a few levels of 255.
  EXPECT_LT(error_sum / sky_pixels, 4.0 / 255) << "worst " << worst * 255;
  EXPECT_LT(worst, 16.0 / 255);
}

TEST(SkyDome, DistantGroundFadesIntoTheHorizonByKoschmieder) {
  RendererParams p;
  p.sky_model = true;
  p.sky.visibility_m = 30.0f;  // thick haze, so that 10 m of air shows
  p.sun_direction = unit(50.0, 200.0);
  OsmesaRenderer r(p);
  const Rgb8 soil{120, 100, 70};
  r.setDistantGround(soil, 0.0f);
  const PinholeCameraParams c = camera(161, 121, 40.0);
  const double height = 2.0;
  for (double depression_deg : {10.0, 25.0}) {
    const Eigen::Vector3f axis = -unit(depression_deg, 90.0);  // looking north-ish and down
    const Eigen::Vector3d at = Eigen::Vector3d(0, 0, height) + 5.0 * axis.cast<double>();
    const RenderedFrame f = r.render(c, lookAt({0, 0, height}, at));
    const std::size_t centre = f.index(80, 60);
    const double distance = height / std::sin(depression_deg * M_PI / 180);
    const double T = std::exp(-3.912 * distance / p.sky.visibility_m);
    const float light = p.ambient + p.diffuse * p.sun_direction.normalized().z();
    const Eigen::Vector3f ground = Eigen::Vector3f(soil.r, soil.g, soil.b) / 255.0f * light;
    const Eigen::Vector3f horizon = skyColor(p.sky, unit(0.0, 270.0), p.sun_direction.normalized());
    const Eigen::Vector3f expected = (T * ground + (1 - T) * horizon).cwiseMin(1.0f) * 255.0f;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.rgb[3 * centre + k], expected[k], 3.0) << depression_deg << " deg, channel " << k;
    EXPECT_TRUE(std::isinf(f.depth_m[centre]));  // nothing drawn there: the depth image is empty
    EXPECT_EQ(f.instance[centre], kNoPart);
  }
}

}  // namespace
}  // namespace agri_fly
