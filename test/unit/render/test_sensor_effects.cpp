// Sensor effects: statistics against the configured model, determinism, and what stays untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "agri_fly/render/camera_model.h"
#include "agri_fly/render/osmesa_renderer.h"
#include "agri_fly/render/sensor_effects.h"

namespace agri_fly {
namespace {

RenderedFrame flatFrame(int w, int h, float depth, std::uint8_t gray) {
  RenderedFrame f;
  f.width_px = w;
  f.height_px = h;
  f.depth_m.assign(static_cast<std::size_t>(w) * h, depth);
  f.rgb.assign(static_cast<std::size_t>(w) * h * 3, gray);
  f.instance.assign(static_cast<std::size_t>(w) * h, 1);
  return f;
}

void meanStd(const std::vector<double>& x, double* mean, double* stddev) {
  double s = 0, s2 = 0;
  for (double v : x) s += v;
  *mean = s / x.size();
  for (double v : x) s2 += (v - *mean) * (v - *mean);
  *stddev = std::sqrt(s2 / (x.size() - 1));
}

TEST(SensorEffects, DepthNoiseStdGrowsWithDistanceSquaredAsConfigured) {
  PinholeCameraParams cam;
  SensorEffectsParams p;
  p.depth_noise_sigma_const_m = 0.001;
  p.depth_noise_sigma_at_1m_m = 0.004;
  for (double z : {1.0, 2.5, 5.0}) {
    RenderedFrame f = flatFrame(400, 300, static_cast<float>(z), 128);
    applySensorEffects(p, cam, 42, &f);
    std::vector<double> err;
    for (float d : f.depth_m) {
      ASSERT_TRUE(std::isfinite(d));
      err.push_back(d - z);
    }
    double mean, sd;
    meanStd(err, &mean, &sd);
    const double expected = 0.001 + 0.004 * z * z;
    // 120k samples: the std of the sample std is ~0.2 %, of the mean ~0.3 % of sigma.
    EXPECT_NEAR(sd, expected, 0.01 * expected) << "z " << z;
    EXPECT_NEAR(mean, 0.0, 0.02 * expected) << "z " << z;
  }
}

TEST(SensorEffects, SameSeedSameNoiseOtherSeedOtherNoise) {
  PinholeCameraParams cam;
  SensorEffectsParams p;
  p.depth_noise_sigma_at_1m_m = 0.01;
  p.rgb_noise_sigma = 3.0;
  RenderedFrame a = flatFrame(64, 48, 3.0f, 100), b = a, c = a;
  applySensorEffects(p, cam, 7, &a);
  applySensorEffects(p, cam, 7, &b);
  applySensorEffects(p, cam, 8, &c);
  EXPECT_EQ(a.depth_m, b.depth_m);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_NE(a.depth_m, c.depth_m);
  EXPECT_NE(a.rgb, c.rgb);
}

TEST(SensorEffects, RgbNoiseStatisticsAndClamping) {
  PinholeCameraParams cam;
  SensorEffectsParams p;
  p.rgb_noise_sigma = 4.0;
  RenderedFrame f = flatFrame(300, 200, 2.0f, 120);
  const std::vector<float> depth_before = f.depth_m;
  applySensorEffects(p, cam, 3, &f);
  std::vector<double> err;
  for (std::uint8_t c : f.rgb) err.push_back(c - 120.0);
  double mean, sd;
  meanStd(err, &mean, &sd);
  // Rounding to integers adds 1/12 of variance.
  EXPECT_NEAR(sd, std::sqrt(16.0 + 1.0 / 12.0), 0.05);
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_EQ(f.depth_m, depth_before);  // RGB noise leaves depth alone
  RenderedFrame dark = flatFrame(50, 50, 2.0f, 1);
  p.rgb_noise_sigma = 30.0;
  applySensorEffects(p, cam, 3, &dark);
  int zeros = 0;
  for (std::uint8_t c : dark.rgb) zeros += c == 0;
  EXPECT_GT(zeros, 50 * 50 * 3 / 3);  // about half clamp at 0, none wrap to 255
  for (std::uint8_t c : dark.rgb) EXPECT_LT(c, 200);
}

TEST(SensorEffects, HolesOnlyAtDepthEdges) {
  PinholeCameraParams cam;
  SensorEffectsParams p;
  p.depth_edge_hole_probability = 1.0;
  RenderedFrame f = flatFrame(40, 30, 5.0f, 0);
  for (int v = 0; v < 30; ++v)
    for (int u = 20; u < 40; ++u) f.depth_m[f.index(u, v)] = 2.0f;  // a step at u = 19|20
  applySensorEffects(p, cam, 1, &f);
  for (int v = 0; v < 30; ++v) {
    for (int u = 0; u < 40; ++u) {
      const bool at_edge = (u == 19 || u == 20);
      EXPECT_EQ(std::isnan(f.depth_m[f.index(u, v)]), at_edge) << u << "," << v;
    }
  }
  // Half the edge pixels at probability 0.5 (60 edge pixels: a loose binomial bound).
  RenderedFrame g = flatFrame(40, 30, 5.0f, 0);
  for (int v = 0; v < 30; ++v)
    for (int u = 20; u < 40; ++u) g.depth_m[g.index(u, v)] = 2.0f;
  p.depth_edge_hole_probability = 0.5;
  applySensorEffects(p, cam, 1, &g);
  int holes = 0;
  for (float d : g.depth_m) holes += std::isnan(d);
  EXPECT_GT(holes, 15);
  EXPECT_LT(holes, 45);
}

TEST(SensorEffects, DepthBlurNeitherSpreadsNorFillsHolesAndKeepsFlatDepth) {
  PinholeCameraParams cam;
  SensorEffectsParams p;
  p.depth_blur_sigma_px = 1.5;
  RenderedFrame f = flatFrame(30, 30, 4.0f, 0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 10; v < 20; ++v)
    for (int u = 10; u < 20; ++u) f.depth_m[f.index(u, v)] = nan;
  f.depth_m[f.index(2, 2)] = 6.0f;  // an outlier gets pulled toward its neighbours
  applySensorEffects(p, cam, 1, &f);
  for (int v = 0; v < 30; ++v)
    for (int u = 0; u < 30; ++u) {
      const float d = f.depth_m[f.index(u, v)];
      const bool hole = u >= 10 && u < 20 && v >= 10 && v < 20;
      EXPECT_EQ(std::isnan(d), hole) << u << "," << v;
      if (!hole && std::abs(u - 2) > 5 && std::abs(v - 2) > 5) {
        EXPECT_NEAR(d, 4.0f, 1e-5);
      }
    }
  EXPECT_LT(f.depth_m[f.index(2, 2)], 5.0f);
  EXPECT_GT(f.depth_m[f.index(2, 2)], 4.0f);
}

TEST(SensorEffects, NoEffectsLeavesTheFrameBitIdenticalAndNoisePastFarIsNoReturn) {
  PinholeCameraParams cam;
  RenderedFrame f = flatFrame(20, 20, 9.99f, 50), g = f;
  applySensorEffects(SensorEffectsParams(), cam, 5, &g);
  EXPECT_EQ(f.rgb, g.rgb);
  EXPECT_EQ(f.depth_m, g.depth_m);
  SensorEffectsParams p;
  p.depth_noise_sigma_const_m = 0.05;
  applySensorEffects(p, cam, 5, &g);
  int beyond = 0;
  for (float d : g.depth_m) {
    EXPECT_FALSE(std::isnan(d));  // NaN is for holes only
    beyond += d == std::numeric_limits<float>::infinity();  // REP 117: no return within far_m
    if (std::isfinite(d)) {
      EXPECT_LE(d, cam.far_m);
    }
  }
  EXPECT_GT(beyond, 100);  // about half of 400 pixels are pushed beyond 10 m
}

TEST(SensorEffects, InvalidParametersAreRejected) {
  SensorEffectsParams p;
  p.depth_edge_hole_probability = 1.5;
  EXPECT_NE(p.validate(), "");
  p = SensorEffectsParams();
  p.rgb_noise_sigma = std::nan("");
  EXPECT_NE(p.validate().find("rgb_noise_sigma"), std::string::npos);
  PinholeCameraParams cam;
  RenderedFrame f = flatFrame(4, 4, 1.0f, 0);
  EXPECT_THROW(applySensorEffects(p, cam, 1, &f), std::invalid_argument);
}

}  // namespace
}  // namespace agri_fly
