#pragma once
// The cameras a renderer serves (config/cameras.yaml): intrinsics, mount in base_link, rate,
// outputs and sensor effects per camera, plus the renderer's lighting and culling options.
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "agri_fly/render/auto_exposure.h"
#include "agri_fly/render/camera_model.h"
#include "agri_fly/render/osmesa_renderer.h"
#include "agri_fly/render/sensor_effects.h"

namespace agri_fly {

class YamlReader;

struct CameraConfig {
  PinholeCameraParams intrinsics;
  double rate_hz = 30.0;                 ///< frames per second of sim time (on TickClock ticks)
  /// Camera body mount in base_link (x forward, y left, z up); the optical frame adds the fixed
  /// body->optical rotation. Default: 0.1 m ahead of the centre, as Agri-fly's depth camera.
  Eigen::Vector3d position_m = Eigen::Vector3d(0.1, 0.0, 0.0);
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();
  std::string frame_id;                  ///< optical frame name; "" -> "<name>_optical"
  bool rgb = true, depth = true, instance = true;
  bool dataset = false;                  ///< frames go to the dataset writer when one is configured
  /// Draw every chunk at full detail (no LOD): exact labels at a higher cost. Default: = dataset.
  bool full_detail = false;
  SensorEffectsParams effects;
  std::string effects_preset;            ///< the effects preset the effects start from ("" = none)
  ExposureParams exposure;               ///< `exposure:` fixed (default, 0 EV) or automatic

  /// base_T_optical.
  Eigen::Isometry3d baseToOptical() const { return mountToOptical(position_m, rpy_rad); }
  std::string opticalFrame() const { return frame_id.empty() ? intrinsics.name + "_optical" : frame_id; }
  std::string validate() const;
};

/// `renderer.sun`: the sun of a place at a time (solarPosition), instead of a fixed sun_direction.
struct SunPlaceAndTime {
  double latitude_deg = 0.0;   ///< north +
  double longitude_deg = 0.0;  ///< east +
  std::string time;            ///< ISO 8601 with a zone, e.g. "2026-06-21T11:30:00-07:00"
};

/// The unit vector towards that sun in the world frame's east-north-up axes (REP 103). Throws
/// std::invalid_argument for a malformed time, an impossible place, or a sun below the horizon.
Eigen::Vector3f sunDirection(const SunPlaceAndTime& sun);

struct RendererConfig {
  double tick_s = 0.001;                 ///< physics tick; camera ticks are TickClock events at rate_hz
  std::uint64_t seed = 1;                ///< sensor-effect noise seed (per camera and tick streams are derived)
  RendererParams renderer;              ///< renderer.sun_direction is `sun`'s when that is given
  std::optional<SunPlaceAndTime> sun;  ///< `renderer.sun`, if the file places the sun
  std::vector<CameraConfig> cameras;
  /// `effects_presets`: named sensor-effect sets a camera's `effects: {preset: NAME}` starts from.
  std::map<std::string, SensorEffectsParams> effects_presets;
  /// `dataset.annotate`: what dataset frames annotate, of fruit, trunk, branch, leaf (leaf and
  /// branch masks are most of a canopy frame's annotation bytes).
  std::vector<std::string> dataset_annotate = {"fruit", "trunk"};

  const CameraConfig* find(const std::string& name) const;
  std::string validate() const;
};

/// Reads the `cameras.yaml` layout (see config/cameras.yaml). Throws ConfigError naming the file
/// and key of a missing or bad value (zero resolution, FOV >= 180 deg, duplicate names, ...).
RendererConfig loadRendererConfig(const YamlReader& yaml);

/// Gives camera `camera` the effects of preset `preset` (its own keys are dropped). "" on
/// success, else the reason (unknown preset, listing the known ones; no such camera).
std::string selectEffectsPreset(RendererConfig* config, const std::string& camera, const std::string& preset);

struct TimingContract;
/// Throws ConfigError naming `file` (the cameras config) and the timing contract's file unless
/// the config's tick_s and the contract's depth camera's rate_hz agree with the contract (a
/// camera the config does not have is not checked: the renderer then serves no depth frames).
void checkRendererTiming(const RendererConfig& config, const TimingContract& timing, const std::string& file);

/// Noise seed of one camera frame: independent across cameras and ticks, fixed by the config seed.
std::uint64_t frameNoiseSeed(std::uint64_t config_seed, std::size_t camera_index, std::int64_t tick);

}  // namespace agri_fly
