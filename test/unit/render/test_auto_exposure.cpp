// The camera's exposure: a gain on the light before the 8-bit clamp (colour only), and the
// automatic loop against its closed form, ev_n = ev* + (ev_0 - ev*) (1 - rate)^n.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/render/auto_exposure.h"
#include "agri_fly/render/camera_config.h"
#include "agri_fly/render/osmesa_renderer.h"
#include "analytic_meshes.h"

namespace agri_fly {
namespace {

using test::lookAt;

// A grey plane filling the view from 2 m up, lit by a sun straight above.
struct PlaneView {
  PlaneView() : renderer(params()), camera(test::pinholeCamera(160, 120, 60.0)) {
    renderer.addMesh(test::horizontalPlane(0.0f, 200.0f, 4, {90, 90, 90}));
  }
  static RendererParams params() {
    RendererParams p;
    p.sun_direction = Eigen::Vector3f::UnitZ();
    return p;
  }
  RenderedFrame shoot(float exposure) {
    RenderRequest request;
    request.exposure = exposure;
    return renderer.render(camera, lookAt({0, 0, 2}, {0.001, 0, 0}), request);
  }
  OsmesaRenderer renderer;
  PinholeCameraParams camera;
};

TEST(Exposure, IsAGainOnTheLightBeforeTheClampAndLeavesDepthAndIdsAlone) {
  PlaneView view;
  const RenderedFrame plain = view.renderer.render(view.camera, lookAt({0, 0, 2}, {0.001, 0, 0}));
  const RenderedFrame one = view.shoot(1.0f), half = view.shoot(0.5f), bright = view.shoot(4.0f);
  EXPECT_EQ(plain.rgb, one.rgb);  // 1: the lighting model's own scale, bit for bit
  // The plane's colour is 90 (ambient 0.45 + diffuse 0.6) = 94.5: half is 47.25, four times clamps.
  const double lit = 90.0 * (0.45 + 0.6);
  for (std::size_t i = 0; i < one.rgb.size(); ++i) {
    ASSERT_NEAR(one.rgb[i], lit, 1.0);
    ASSERT_NEAR(half.rgb[i], 0.5 * lit, 1.0);
    ASSERT_EQ(bright.rgb[i], 255);
  }
  for (const RenderedFrame* f : {&half, &bright}) {
    EXPECT_EQ(0, std::memcmp(f->depth_m.data(), one.depth_m.data(), one.depth_m.size() * sizeof(float)));
    EXPECT_EQ(f->instance, one.instance);
  }
  EXPECT_THROW(view.shoot(0.0f), RenderError);
  EXPECT_THROW(view.shoot(NAN), RenderError);
}

TEST(AutoExposure, ConvergesAsItsClosedFormToTheTarget) {
  PlaneView view;
  ExposureParams p;
  p.automatic = true;
  p.target_luminance = 0.25;
  p.adaptation_rate = 0.3;
  p.ev = 1.5;
  AutoExposure loop(p);
  const double y0 = AutoExposure::meanLuminance(view.shoot(1.0f).rgb, 160, 120);
  ASSERT_NEAR(y0, 90.0 * 1.05 / 255.0, 0.005);
  const double ev_star = std::log2(p.target_luminance / y0);
  for (int n = 0; n <= 20; ++n) {
    const double expected = ev_star + (p.ev - ev_star) * std::pow(1.0 - p.adaptation_rate, n);
    EXPECT_NEAR(loop.ev(), expected, 0.03) << "frame " << n;
    const RenderedFrame f = view.shoot(loop.gain());
    loop.update(f.rgb, f.width_px, f.height_px);
  }
  EXPECT_NEAR(AutoExposure::meanLuminance(view.shoot(loop.gain()).rgb, 160, 120), p.target_luminance, 0.01);
}

TEST(AutoExposure, FixedStaysAndAutomaticKeepsItsRange) {
  const std::vector<std::uint8_t> black(64 * 48 * 3, 0), white(64 * 48 * 3, 255);
  ExposureParams fixed;
  fixed.ev = -1.0;
  AutoExposure still(fixed);
  still.update(black, 64, 48);
  EXPECT_EQ(still.ev(), -1.0);
  EXPECT_FLOAT_EQ(still.gain(), 0.5f);
  ExposureParams a;
  a.automatic = true;
  a.adaptation_rate = 1.0;
  AutoExposure loop(a);
  for (int i = 0; i < 5; ++i) loop.update(black, 64, 48);
  EXPECT_EQ(loop.ev(), a.max_ev);
  loop.update(white, 64, 48);  // a full correction of log2(target / 1) at rate 1
  EXPECT_NEAR(loop.ev(), a.max_ev + std::log2(a.target_luminance), 1e-12);
  for (int i = 0; i < 5; ++i) loop.update(white, 64, 48);
  EXPECT_EQ(loop.ev(), a.min_ev);
  a.adaptation_rate = 0.0;
  EXPECT_THROW(AutoExposure{a}, std::invalid_argument);
}

TEST(AutoExposure, CameraConfigKeys) {
  const std::string base = "cameras:\n  - name: front\n    rate_hz: 30\n    width_px: 64\n    height_px: 48\n    hfov_deg: 60\n";
  const auto load = [&](const std::string& extra) {
    return loadRendererConfig(YamlReader::fromString(base + extra, "cams.yaml")).cameras[0].exposure;
  };
  EXPECT_FALSE(load("").automatic);
  const ExposureParams e = load("    exposure: {mode: auto, target_luminance: 0.3, min_ev: -2}\n");
  EXPECT_TRUE(e.automatic);
  EXPECT_EQ(e.target_luminance, 0.3);
  EXPECT_EQ(e.min_ev, -2.0);
  auto error = [&](const std::string& extra) {
    try {
      load(extra);
    } catch (const ConfigError& err) {
      return std::string(err.what());
    }
    return std::string();
  };
  EXPECT_NE(error("    exposure: {mode: sometimes}\n").find("cams.yaml: cameras[0].exposure.mode: must be fixed or auto"),
            std::string::npos);
  EXPECT_NE(error("    exposure: {mode: auto, adaptation_rate: 0}\n").find("cams.yaml: cameras[0].exposure: adaptation_rate"),
            std::string::npos);
  EXPECT_NE(error("    exposure: {mode: auto, min_ev: 2, max_ev: 1}\n").find("min_ev must be <= max_ev"), std::string::npos);
}

}  // namespace
}  // namespace agri_fly
