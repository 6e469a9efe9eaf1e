// The planner's reading of stereo holes against the truth behind them: random bars and leaf
// clusters in front of open sky or a far hedge, through the shipped D455 model, with the shipped
// planner settings. The rendered depth before the model is the independent truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "agri_fly/common/random.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/planning/depth_pyramid_planner.h"
#include "agri_fly/planning/planner_config.h"
#include "agri_fly/render/camera_config.h"
#include "agri_fly/render/osmesa_renderer.h"
#include "agri_fly/render/sensor_effects.h"

namespace agri_fly {
namespace {

const float kNoReturn = std::numeric_limits<float>::infinity();

struct Shipped {
  SensorEffectsParams d455;
  PinholeCameraParams camera;
  DepthPyramidPlannerParams planner;
  Shipped() {
    const std::string dir = std::string(AGRI_FLY_SOURCE_DIR) + "/config/";
    const RendererConfig cfg = loadRendererConfig(YamlReader::fromFile(dir + "cameras.yaml"));
    d455 = cfg.effects_presets.at("d455");
    camera = cfg.find("front")->intrinsics;
    planner = loadDepthPyramidPlannerParams(YamlReader::fromFile(dir + "planner.yaml").child("planner"));
  }
};

// Ground-truth depth of a canopy-like view: open sky (+inf) or a hedge beyond the range, and in
// front of it bars 1-20 px wide at random angles (branches, twigs, posts) and rectangles (leaf
// clusters), each at 0.8-9.5 m, so that some are in range and some beyond it.
std::vector<float> randomView(Random& rng, const PinholeCameraParams& cam) {
  const int w = cam.width_px, h = cam.height_px;
  const float background = rng.bernoulli(0.5) ? kNoReturn : static_cast<float>(rng.uniform(6.5, 9.5));
  std::vector<float> z(static_cast<std::size_t>(w) * h, background);
  const int bars = rng.uniformInt(5, 30);
  for (int b = 0; b < bars; ++b) {
    const float depth = static_cast<float>(rng.uniform(0.8, 9.5));
    const double u0 = rng.uniform(0, w), v0 = rng.uniform(0, h), angle = rng.uniform(0, M_PI);
    const double half_width = 0.5 * rng.uniform(1.0, 20.0), half_length = rng.uniform(20, 400);
    const double cu = std::cos(angle), su = std::sin(angle);
    const bool cluster = rng.bernoulli(0.25);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const double du = u - u0, dv = v - v0;
        const double along = du * cu + dv * su, across = -du * su + dv * cu;
        const bool inside = cluster ? (std::abs(du) < 4 * half_width && std::abs(dv) < 3 * half_width)
                                    : (std::abs(across) <= half_width && std::abs(along) <= half_length);
        float& pixel = z[static_cast<std::size_t>(v) * w + u];
        if (inside && depth < pixel) pixel = depth;
      }
  }
  return z;
}

// Every NaN pixel the planner's hole rules turn into "no return" shows, in truth, nothing nearer
// than the range limit (less the model's noise there: 3 sigma = 0.27 m at 6 m), or is a remnant
// of a thin structure the camera itself has lost (a neighbour on the same surface reads no
// return: the matcher's blind spot, which the planner cannot see past). The test can fail: taking
// every NaN for no return frees in-range surfaces by the thousand.
TEST(StereoPlanning, HolesReadAsNoReturnHideNothingInRange) {
  const Shipped s;
  ASSERT_GT(s.planner.stereo_baseline_m, 0.0);
  ASSERT_DOUBLE_EQ(s.planner.no_return_depth_m, s.d455.depth_max_range_m);
  const int w = s.camera.width_px, h = s.camera.height_px;
  const int beyond = stereoBeyondRangeRunPx(s.camera.fx_px, s.planner.stereo_baseline_m, s.planner.no_return_depth_m);
  const double range_m = s.planner.no_return_depth_m;
  const double sigma_at_range_m = range_m * range_m * s.d455.depth_subpixel_rms_px / (s.camera.fx_px * s.d455.depth_stereo_baseline_m);
  const double in_range_m = range_m - 3.0 * sigma_at_range_m;
  Random rng(2026);
  long freed = 0, freed_in_range = 0, freed_remnants = 0, every_nan_in_range = 0, still_unknown = 0;
  std::vector<float> scratch(w);
  for (int frame = 0; frame < 24; ++frame) {
    const std::vector<float> truth = randomView(rng, s.camera);
    RenderedFrame f;
    f.width_px = w;
    f.height_px = h;
    f.depth_m = truth;
    applySensorEffects(s.d455, s.camera, 500 + frame, &f);
    for (int v = 0; v < h; ++v) {
      const float* row = &f.depth_m[static_cast<std::size_t>(v) * w];
      const float* filled = fillStereoHoles(DepthImageView{f.depth_m.data(), w, h, 0}, v, scratch.data(),
                                            s.planner.stereo_hole_fill_max_px, beyond);
      for (int u = 0; u < w; ++u) {
        if (!std::isnan(row[u])) continue;
        const float t = truth[static_cast<std::size_t>(v) * w + u];
        every_nan_in_range += t < in_range_m;
        if (filled[u] == kNoReturn) {
          ++freed;
          if (!(t < in_range_m)) continue;
          // A remnant: a pixel beside it on the same surface is no return in the camera's image.
          bool erased_neighbour = false;
          for (int r = std::max(0, v - 1); r <= std::min(h - 1, v + 1); ++r)
            for (int q = std::max(0, u - 1); q <= std::min(w - 1, u + 1); ++q) {
              const std::size_t i = static_cast<std::size_t>(r) * w + q;
              erased_neighbour |= f.depth_m[i] == kNoReturn && std::abs(truth[i] - t) < 0.05f * t;
            }
          if (erased_neighbour) {
            ++freed_remnants;
            continue;
          }
          ++freed_in_range;
          if (freed_in_range <= 5) ADD_FAILURE() << "frame " << frame << " (" << u << ", " << v << "): true depth " << t;
        } else {
          still_unknown += std::isnan(filled[u]);
        }
      }
    }
  }
  std::printf("NaN read as no return: %ld (remnants of erased thin structures: %ld); in-range NaN: %ld\n", freed, freed_remnants, every_nan_in_range);
  EXPECT_EQ(freed_in_range, 0);
  EXPECT_LT(freed_remnants, freed / 100);  // remnants are rare
  EXPECT_GT(freed, 1000);           // the rule does something
  EXPECT_GT(still_unknown, 100);    // ... and not everything
  EXPECT_GT(every_nan_in_range, 1000);  // the scenes have holes over in-range surfaces to get wrong
}

}  // namespace
}  // namespace agri_fly
