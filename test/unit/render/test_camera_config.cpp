// config/cameras.yaml loading: the shipped file, and every bad input named by file and key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "agri_fly/common/tick_clock.h"
#include "agri_fly/common/timing_contract.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/render/camera_config.h"

#include <map>

namespace agri_fly {
namespace {

const char* kMinimal = R"(
cameras:
  - name: front
    rate_hz: 30
    width_px: 640
    height_px: 480
    hfov_deg: 87
)";

std::string errorOf(const std::string& yaml) {
  try {
    loadRendererConfig(YamlReader::fromString(yaml, "cams.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kMinimal;
  s.replace(s.find(from), from.size(), to);
  return s;
}

TEST(CameraConfig, ShippedFileLoadsWithTheD455LikeFrontCamera) {
  const RendererConfig cfg = loadRendererConfig(YamlReader::fromFile(std::string(AGRI_FLY_SOURCE_DIR) + "/config/cameras.yaml"));
  const CameraConfig* front = cfg.find("front");
  ASSERT_NE(front, nullptr);
  EXPECT_EQ(front->intrinsics.width_px, 640);
  EXPECT_NEAR(front->intrinsics.horizontalFovDeg(), 87.0, 1e-9);
  EXPECT_EQ(front->opticalFrame(), "front_optical");
  EXPECT_FALSE(front->effects.any());
  // 0.1 m ahead, optical z along base x.
  const Eigen::Isometry3d t = front->baseToOptical();
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(0.1, 0, 0)));
  EXPECT_TRUE((t.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((t.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY()));
  // The left camera looks along base +y; right along -y.
  ASSERT_NE(cfg.find("left"), nullptr);
  EXPECT_TRUE((cfg.find("left")->baseToOptical().linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((cfg.find("right")->baseToOptical().linear() * Eigen::Vector3d::UnitZ()).isApprox(-Eigen::Vector3d::UnitY()));
  // 30 Hz on the 2 ms control grid: exactly 30 frames in one second of ticks.
  TickClock clock(cfg.tick_s);
  EXPECT_DOUBLE_EQ(cfg.tick_s, 0.002);
  int frames = 0;
  for (std::int64_t tick = 0; tick < clock.toTick(1.0); ++tick) frames += clock.fires(front->rate_hz, tick);
  EXPECT_EQ(frames, 30);
}

TEST(CameraConfig, EffectsPresetsAreSelectedPerCameraAndOverriddenByName) {
  const std::string presets = "effects_presets:\n  noisy: {depth_noise_sigma_at_1m_m: 0.01, rgb_noise_sigma: 2}\n";
  const RendererConfig cfg = loadRendererConfig(YamlReader::fromString(
      presets + replaced("hfov_deg: 87", "hfov_deg: 87\n    effects: {preset: noisy, rgb_noise_sigma: 0}"), "c.yaml"));
  EXPECT_DOUBLE_EQ(cfg.cameras[0].effects.depth_noise_sigma_at_1m_m, 0.01);
  EXPECT_DOUBLE_EQ(cfg.cameras[0].effects.rgb_noise_sigma, 0.0);
  EXPECT_EQ(cfg.cameras[0].effects_preset, "noisy");
  EXPECT_EQ(errorOf(presets + replaced("hfov_deg: 87", "hfov_deg: 87\n    effects: {preset: d455}")),
            "cams.yaml: cameras[0].effects.preset: unknown preset 'd455' (effects_presets has: noisy)");
  EXPECT_NE(errorOf("effects_presets:\n  bad: {depth_subpixel_rms_px: 0.1}\n" + std::string(kMinimal))
                .find("cams.yaml: effects_presets.bad: depth_subpixel_rms_px needs depth_stereo_baseline_m > 0"),
            std::string::npos);

  // The shipped file: the navigation camera is ground truth, d455 is there to select (the
  // renderer's ~depth_preset does it for the timing contract's depth camera).
  RendererConfig shipped =
      loadRendererConfig(YamlReader::fromFile(std::string(AGRI_FLY_SOURCE_DIR) + "/config/cameras.yaml"));
  EXPECT_EQ(shipped.find("front")->effects_preset, "ground_truth");
  EXPECT_FALSE(shipped.find("front")->effects.any());
  EXPECT_EQ(selectEffectsPreset(&shipped, "front", "d455"), "");
  EXPECT_DOUBLE_EQ(shipped.find("front")->effects.depth_stereo_baseline_m, 0.095);
  EXPECT_EQ(shipped.find("front")->effects_preset, "d455");
  EXPECT_EQ(selectEffectsPreset(&shipped, "front", "d435"), "unknown preset 'd435' (effects_presets has: d455, ground_truth)");
  EXPECT_EQ(selectEffectsPreset(&shipped, "rear", "d455"), "no camera 'rear'");
}

TEST(CameraConfig, BadInputNamesTheFileAndKey) {
  EXPECT_EQ(errorOf(kMinimal), "");
  EXPECT_NE(errorOf(replaced("width_px: 640", "width_px: 0")).find("cams.yaml: cameras[0].width_px: must be > 0"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced("hfov_deg: 87", "hfov_deg: 180")).find("cams.yaml: cameras[0].hfov_deg: must be in (0, 180)"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced("rate_hz: 30", "rate_hz: -1")).find("cameras[0].rate_hz"), std::string::npos);
  EXPECT_NE(errorOf(replaced("    rate_hz: 30\n", "")).find("cameras[0].rate_hz: missing"), std::string::npos);
  EXPECT_NE(errorOf(replaced("hfov_deg: 87", "hfov_deg: 87\n    far_m: 0.1")).find("far_m"), std::string::npos);
  EXPECT_NE(errorOf(replaced("hfov_deg: 87", "hfov_deg: 87\n    effects: {depth_edge_hole_probability: 2}"))
                .find("cameras[0].effects: depth_edge_hole_probability"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced("hfov_deg: 87", "hfov_deg: [87]")).find("cameras[0].hfov_deg: expected a number"),
            std::string::npos);
  const std::string twice = std::string(kMinimal) + R"(  - name: front
    rate_hz: 3
    width_px: 64
    height_px: 48
    hfov_deg: 60
)";
  EXPECT_NE(errorOf(twice).find("cameras[1].name: duplicate camera name 'front'"), std::string::npos) << errorOf(twice);
  EXPECT_NE(errorOf("cameras: []").find("cameras: needs at least one camera"), std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "tick_s: .nan\n").find("tick_s"), std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "renderer: {sky_color: [1, 2]}\n").find("renderer.sky_color"),
            std::string::npos);
}

TEST(CameraConfig, SunOfAPlaceAndATime) {
  const auto sun = [](const std::string& map) {
    return loadRendererConfig(YamlReader::fromString(std::string(kMinimal) + "renderer: {sun: " + map + "}\n", "cams.yaml"))
        .renderer.sun_direction.cast<double>();
  };
  // Overhead at the equator at the March equinox's solar noon (12:00 UTC minus the equation of
  // time, -7.4 min on 20 March, at longitude 0).
  const Eigen::Vector3d equinox = sun("{latitude_deg: 0, longitude_deg: 0, time: '2026-03-20T12:07:24Z'}");
  EXPECT_GT(equinox.z(), 0.9999);
  // Solar noon at the solstice in California (UTC-8 h 8 min of longitude, equation of time
  // -1.7 min): due south, 90 - 37.76 + 23.44 deg up; world axes are east-north-up.
  const Eigen::Vector3d noon = sun("{latitude_deg: 37.76, longitude_deg: -121.95, time: '2026-06-21T13:09:30-07:00'}");
  EXPECT_NEAR(noon.z(), std::sin((90.0 - 37.76 + 23.44) * M_PI / 180.0), 0.001);
  EXPECT_LT(noon.y(), -0.2);
  EXPECT_NEAR(noon.x(), 0.0, 0.01);
  EXPECT_NEAR(noon.norm(), 1.0, 1e-6);
  // Bad input is named by file and key.
  EXPECT_NE(errorOf(std::string(kMinimal) + "renderer: {sun_direction: [0, 0, 1], sun: {latitude_deg: 0, longitude_deg: 0, "
                                            "time: '2026-03-20T12:00Z'}}\n")
                .find("cams.yaml: renderer.sun: give either sun"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "renderer: {sun: {latitude_deg: 37.76, longitude_deg: -121.95, time: "
                                            "'2026-06-21T00:30-07:00'}}\n")
                .find("cams.yaml: renderer.sun.time: the sun is below the horizon"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "renderer: {sun: {latitude_deg: 0, longitude_deg: 0, time: '2026-02-30T12:00Z'}}\n")
                .find("cams.yaml: renderer.sun.time: '2026-02-30T12:00Z' is not an ISO 8601 time"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "renderer: {sun: {latitude_deg: 95, longitude_deg: 0, time: '2026-03-20T12:00Z'}}\n")
                .find("renderer.sun.latitude_deg"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "renderer: {sun: {longitude_deg: 0, time: '2026-03-20T12:00Z'}}\n")
                .find("renderer.sun.latitude_deg"),
            std::string::npos);
}

TEST(CameraConfig, SkyModelKeys) {
  const RendererConfig cfg = loadRendererConfig(YamlReader::fromString(
      std::string(kMinimal) + "renderer: {sky_model: true, sky: {visibility_m: 5000, horizon_color: [1, 2, 3]}}\n", "cams.yaml"));
  EXPECT_TRUE(cfg.renderer.sky_model);
  EXPECT_EQ(cfg.renderer.sky.visibility_m, 5000.0f);
  EXPECT_EQ(cfg.renderer.sky.horizon_color.b, 3);
  EXPECT_EQ(cfg.renderer.sky.zenith_luminance, SkyModelParams().zenith_luminance);
  EXPECT_FALSE(loadRendererConfig(YamlReader::fromString(kMinimal, "cams.yaml")).renderer.sky_model);
  EXPECT_NE(errorOf(std::string(kMinimal) + "renderer: {sky: {visibility_m: 0}}\n").find("cams.yaml: renderer.sky.visibility_m"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "renderer: {sky: {zenith_color: [1, 2]}}\n").find("renderer.sky.zenith_color"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "renderer: {sky: {horizon_colour: [1, 2, 3]}}\n").find("renderer.sky"),
            std::string::npos);
}

TEST(CameraConfig, DatasetAnnotatesFruitAndTrunksUnlessToldOtherwise) {
  const auto load = [](const std::string& yaml) { return loadRendererConfig(YamlReader::fromString(yaml, "cams.yaml")); };
  EXPECT_EQ(load(kMinimal).dataset_annotate, (std::vector<std::string>{"fruit", "trunk"}));
  EXPECT_EQ(load(std::string(kMinimal) + "dataset: {annotate: [fruit, leaf, branch]}\n").dataset_annotate,
            (std::vector<std::string>{"fruit", "leaf", "branch"}));
  EXPECT_NE(errorOf(std::string(kMinimal) + "dataset: {annotate: [fruit, leaves]}\n")
                .find("cams.yaml: dataset.annotate: unknown 'leaves' (fruit, trunk, branch, leaf)"),
            std::string::npos);
}

TEST(CameraConfig, MalformedOrMissingFileIsAConfigError) {
  EXPECT_THROW(YamlReader::fromFile("/nonexistent/cameras.yaml"), ConfigError);
  EXPECT_THROW(loadRendererConfig(YamlReader::fromString("cameras: [", "broken.yaml")), ConfigError);
}

TEST(CameraConfig, FrameSeedsDifferAcrossCamerasAndTicksAndRepeat) {
  EXPECT_EQ(frameNoiseSeed(1, 0, 33), frameNoiseSeed(1, 0, 33));
  EXPECT_NE(frameNoiseSeed(1, 0, 33), frameNoiseSeed(1, 1, 33));
  EXPECT_NE(frameNoiseSeed(1, 0, 33), frameNoiseSeed(1, 0, 66));
  EXPECT_NE(frameNoiseSeed(1, 0, 33), frameNoiseSeed(2, 0, 33));
}

}  // namespace
}  // namespace agri_fly

#include "agri_fly/render/frame_schedule.h"

namespace agri_fly {
namespace {

TEST(FrameSchedule, EveryFrameTickIsDueExactlyOnceWhenOdometryComesEvery2Ticks) {
  const TickClock clock(0.001);
  const std::vector<double> rates = {30.0, 10.0 / 3.0, 10.0};
  std::map<std::size_t, std::vector<std::int64_t>> seen;
  std::int64_t previous = -1;
  std::int64_t last_frame = -1;
  for (std::int64_t t = 0; t <= 3000; t += 2) {  // 500 Hz odometry
    for (const DueFrame& f : framesDue(clock, rates, previous, t)) {
      EXPECT_GT(f.tick, previous);
      EXPECT_LE(f.tick, t);
      EXPECT_GT(f.tick, last_frame);  // ascending, no repeats
      last_frame = f.tick;
      for (std::size_t c : f.cameras) seen[c].push_back(f.tick);
    }
    previous = t;
  }
  // Brute force: every tick the clock says fires, in [0, 3000].
  for (std::size_t c = 0; c < rates.size(); ++c) {
    std::vector<std::int64_t> expected;
    for (std::int64_t t = 0; t <= 3000; ++t) {
      if (clock.fires(rates[c], t)) expected.push_back(t);
    }
    EXPECT_EQ(seen[c], expected) << "camera " << c;
  }
  EXPECT_EQ(seen[0].size(), 91u);  // 30 Hz over 3 s, both ends
  EXPECT_EQ(seen[0][1], 33);       // an odd tick: between two odometry messages
}

TEST(FrameSchedule, InterpolatedPoseIsExactForUniformMotion) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = Eigen::Isometry3d::Identity();
  a.translation() = Eigen::Vector3d(1, 2, 3);
  b.translation() = Eigen::Vector3d(1.2, 2, 2.9);
  b.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d m = interpolatePose(a, b, 0.5);
  EXPECT_TRUE(m.translation().isApprox(Eigen::Vector3d(1.1, 2, 2.95)));
  EXPECT_NEAR(Eigen::AngleAxisd(m.linear()).angle(), 0.15, 1e-12);
  EXPECT_TRUE(interpolatePose(a, b, 0.0).isApprox(a));
  EXPECT_TRUE(interpolatePose(a, b, 1.0).isApprox(b));
}

TEST(CameraConfig, TimingContractMismatchIsAStartUpError) {
  const std::string source = AGRI_FLY_SOURCE_DIR;
  const TimingContract timing = loadTimingContractFile(source + "/config/timing.yaml");
  const RendererConfig shipped = loadRendererConfig(YamlReader::fromFile(source + "/config/cameras.yaml"));
  EXPECT_NO_THROW(checkRendererTiming(shipped, timing, "cameras.yaml"));
  // The front camera's rate changed alone: the simulator would wait for 30 Hz frames forever.
  RendererConfig slower = shipped;
  const std::size_t front = static_cast<std::size_t>(slower.find("front") - slower.cameras.data());
  slower.cameras[front].rate_hz = 20.0;
  try {
    checkRendererTiming(slower, timing, "cameras.yaml");
    ADD_FAILURE() << "a 20 Hz depth camera against a 30 Hz contract was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "cameras.yaml: cameras[" + std::to_string(front) +
                                         "].rate_hz: 20 Hz disagrees with the timing contract " + source +
                                         "/config/timing.yaml: depth_rate_hz = 30 Hz (leave the key out to use the "
                                         "contract, or change the contract)");
  }
  RendererConfig other_tick = shipped;
  other_tick.tick_s = 0.001;
  EXPECT_THROW(checkRendererTiming(other_tick, timing, "cameras.yaml"), ConfigError);
  // Other cameras may run at any rate; a config without the depth camera is not checked for it.
  RendererConfig side = shipped;
  for (auto& c : side.cameras)
    if (c.intrinsics.name != "front") c.rate_hz = 7.0;
  EXPECT_NO_THROW(checkRendererTiming(side, timing, "cameras.yaml"));
}

TEST(CameraConfig, MisspeltKeysNameTheNearestValidKey) {
  EXPECT_EQ(errorOf(replaced("hfov_deg: 87", "hfov_dg: 87")),
            "cams.yaml: cameras[0].hfov_dg: unknown key; did you mean 'hfov_deg'?");
  EXPECT_EQ(errorOf(std::string("tick_ms: 2\n") + kMinimal),
            "cams.yaml: tick_ms: unknown key; did you mean 'tick_s'? (in s)");
}

}  // namespace
}  // namespace agri_fly
