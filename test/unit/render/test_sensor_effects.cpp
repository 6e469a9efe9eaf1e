// Sensor effects: statistics against the configured model, determinism, and what stays untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/render/camera_config.h"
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
    // Gaussian in shape, not only in variance: the two-sided tail fractions of a normal law
    // (4.550 % beyond 2 sigma, 0.270 % beyond 3 sigma; binomial std 0.06 % and 0.015 %).
    std::size_t beyond2 = 0, beyond3 = 0;
    for (double e : err) {
      beyond2 += std::fabs(e) > 2.0 * expected;
      beyond3 += std::fabs(e) > 3.0 * expected;
    }
    EXPECT_NEAR(static_cast<double>(beyond2) / err.size(), 0.04550, 0.0025) << "z " << z;
    EXPECT_NEAR(static_cast<double>(beyond3) / err.size(), 0.00270, 0.0006) << "z " << z;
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

/// The shipped `d455` preset and front camera (640x480, 87 deg: fx = 337 px).
struct D455 {
  SensorEffectsParams effects;
  PinholeCameraParams camera;
  D455() {
    const RendererConfig cfg =
        loadRendererConfig(YamlReader::fromFile(std::string(AGRI_FLY_SOURCE_DIR) + "/config/cameras.yaml"));
    effects = cfg.effects_presets.at("d455");
    camera = cfg.find("front")->intrinsics;
  }
  /// The white paper's formula, the independent truth: z^2 * subpixel / (fx * baseline).
  double sigma(double z) const { return z * z * 0.08 / (camera.fx_px * 0.095); }
};

TEST(StereoDepth, D455ErrorOnAPlaneMatchesZSquaredSubpixelOverFocalTimesBaseline) {
  // A fronto-parallel plane filling the image at 1..6 m: the mean error is ~0 and its standard
  // deviation is the formula's, with fx of this camera's resolution. The range limit is lifted for
  // the statistics (6 m is the preset's limit: half of the pixels would be pushed beyond it).
  D455 d;
  d.effects.depth_max_range_m = 0.0;
  EXPECT_NEAR(d.camera.fx_px, 320.0 / std::tan(43.5 * M_PI / 180.0), 1e-6);
  for (double z : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}) {
    RenderedFrame f = flatFrame(d.camera.width_px, d.camera.height_px, static_cast<float>(z), 128);
    applySensorEffects(d.effects, d.camera, 11, &f);
    std::vector<double> err;
    int left_band = 0;
    for (int v = 0; v < f.height_px; ++v)
      for (int u = 0; u < f.width_px; ++u) {
        const float m = f.depth_m[f.index(u, v)];
        if (std::isfinite(m)) err.push_back(m - z);
        if (v == 0 && std::isnan(m)) ++left_band;
      }
    // The left columns whose match lies outside the right image: disparity fx b / z pixels wide
    // (plus the random holes next to them, at most the one edge column).
    const double disparity = d.camera.fx_px * 0.095 / z;
    EXPECT_GE(left_band, static_cast<int>(std::floor(disparity)) - 1) << z;
    EXPECT_LE(left_band, static_cast<int>(std::ceil(disparity)) + 1) << z;
    ASSERT_GT(err.size(), 250000u);
    double mean, sd;
    meanStd(err, &mean, &sd);
    // ~290k samples: the sample stddev is within 0.15 % of sigma (1 sigma), the mean within 0.2 %.
    EXPECT_NEAR(sd, d.sigma(z), 0.01 * d.sigma(z)) << "z " << z;
    EXPECT_NEAR(mean, 0.0, 0.02 * d.sigma(z)) << "z " << z;
  }
}

/// A background plane at 5 m with one vertical bar at `z_bar`, `width_px` wide from column u0.
RenderedFrame barFrame(const PinholeCameraParams& cam, int u0, int width_px, float z_bar) {
  RenderedFrame f = flatFrame(cam.width_px, cam.height_px, 5.0f, 90);
  for (int v = 0; v < f.height_px; ++v)
    for (int u = u0; u < u0 + width_px; ++u) f.depth_m[f.index(u, v)] = z_bar;
  return f;
}

TEST(StereoDepth, A1cmTwigAt4mVanishesWhileA5cmBranchStays) {
  D455 d;
  // Projected widths at 4 m: 1 cm -> 0.84 px (drawn as 1 px), 5 cm -> 4.2 px (drawn as 4 px).
  const int twig_px = std::max(1, static_cast<int>(std::lround(d.camera.fx_px * 0.01 / 4.0)));
  const int branch_px = static_cast<int>(std::lround(d.camera.fx_px * 0.05 / 4.0));
  ASSERT_EQ(twig_px, 1);
  ASSERT_EQ(branch_px, 4);
  const int u0 = 320;
  auto near4m = [&](const RenderedFrame& f, int u) {
    int n = 0;
    for (int v = 0; v < f.height_px; ++v) {
      const float m = f.depth_m[f.index(u, v)];
      n += std::isfinite(m) && std::abs(m - 4.0) < 5 * d.sigma(4.0);
    }
    return n;
  };
  // Ground truth sees both; the D455 model loses the twig (the background shows through: the
  // column reads 5 m within its noise) and keeps the branch's inner columns.
  RenderedFrame twig = barFrame(d.camera, u0, twig_px, 4.0f), truth = twig;
  applySensorEffects(SensorEffectsParams(), d.camera, 3, &truth);
  EXPECT_EQ(near4m(truth, u0), truth.height_px);
  applySensorEffects(d.effects, d.camera, 3, &twig);
  EXPECT_EQ(near4m(twig, u0), 0);
  int background = 0;
  for (int v = 0; v < twig.height_px; ++v) {
    const float m = twig.depth_m[twig.index(u0, v)];
    background += std::isfinite(m) && std::abs(m - 5.0) < 5 * d.sigma(5.0);
  }
  EXPECT_EQ(background, twig.height_px);

  RenderedFrame branch = barFrame(d.camera, u0, branch_px, 4.0f);
  applySensorEffects(d.effects, d.camera, 3, &branch);
  for (int u = u0 + 1; u < u0 + branch_px - 1; ++u) EXPECT_GT(near4m(branch, u), 0.6 * branch.height_px) << u;
  // Its occlusion shadow: the background just left of it is unseen by the right imager, a band of
  // fx b (1/4 - 1/5) = 1.6 px: 2 px of NaN.
  const int shadow = static_cast<int>(std::lround(d.camera.fx_px * 0.095 * (1.0 / 4.0 - 1.0 / 5.0)));
  ASSERT_EQ(shadow, 2);
  for (int u = u0 - shadow; u < u0; ++u) EXPECT_TRUE(std::isnan(branch.depth_m[branch.index(u, 240)])) << u;
  EXPECT_FALSE(std::isnan(branch.depth_m[branch.index(u0 - shadow - 3, 240)]));
}

TEST(StereoDepth, RangeLimitsAndOpenSkyKeepTheirRep117Meanings) {
  D455 d;
  d.effects.depth_edge_hole_probability = 0.0;
  // Top half open sky (+inf from the renderer), bottom half a plane at 0.45 m (below the D455's
  // 0.52 m minimum range) or at 7 m (beyond its 6 m limit).
  const int w = d.camera.width_px, h = d.camera.height_px, half = w * h / 2;
  for (float z : {0.45f, 7.0f}) {
    RenderedFrame f = flatFrame(w, h, z, 100);
    for (int i = 0; i < half; ++i) f.depth_m[i] = std::numeric_limits<float>::infinity();
    applySensorEffects(d.effects, d.camera, 9, &f);
    for (int i = 0; i < half; ++i) ASSERT_EQ(f.depth_m[i], std::numeric_limits<float>::infinity());
    int too_near = 0, no_return = 0, band = 0;
    for (int i = half; i < w * h; ++i) {
      too_near += f.depth_m[i] == -std::numeric_limits<float>::infinity();
      no_return += f.depth_m[i] == std::numeric_limits<float>::infinity();
      band += std::isnan(f.depth_m[i]);
    }
    // Every pixel outside the left band (NaN: its match is outside the right image, fx b / z
    // columns) is out of range the REP 117 way: -inf too near, +inf no return.
    EXPECT_EQ((z < 1.0f ? too_near : no_return) + band, half) << z;
    const double columns = d.camera.fx_px * 0.095 / z;
    EXPECT_NEAR(band, columns * h / 2, 1.5 * h / 2) << z;
  }
}

TEST(StereoDepth, SameSeedSameFrame) {
  D455 d;
  RenderedFrame a = barFrame(d.camera, 100, 6, 3.0f), b = a, c = a;
  applySensorEffects(d.effects, d.camera, 21, &a);
  applySensorEffects(d.effects, d.camera, 21, &b);
  applySensorEffects(d.effects, d.camera, 22, &c);
  ASSERT_EQ(a.depth_m.size(), b.depth_m.size());
  EXPECT_EQ(0, std::memcmp(a.depth_m.data(), b.depth_m.data(), a.depth_m.size() * sizeof(float)));
  EXPECT_NE(0, std::memcmp(a.depth_m.data(), c.depth_m.data(), a.depth_m.size() * sizeof(float)));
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
