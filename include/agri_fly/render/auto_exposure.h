#pragma once
// A camera's exposure: fixed, or steered frame by frame so that the image's mean brightness
// reaches a target, as a camera's auto-exposure loop does (docs/renderer.md, "Exposure"). The
// exposure is a gain on the light before the 8-bit clamp (RenderRequest::exposure), in stops (EV):
// gain = 2^ev.
#include <cstdint>
#include <string>
#include <vector>

namespace agri_fly {

struct ExposureParams {
  bool automatic = false;          ///< false: the gain stays 2^ev (datasets that want one exposure)
  double ev = 0.0;                 ///< fixed: the exposure; automatic: where the loop starts [EV]
  /// Automatic: the mean Rec. 709 luma (0..1 of full scale) of the 8-bit image it steers to.
  double target_luminance = 0.35;
  /// Automatic: the share of the error (in stops) corrected each frame, (0, 1]: the loop's
  /// exposure approaches its goal as (1 - rate)^frames.
  double adaptation_rate = 0.25;
  double min_ev = -3.0, max_ev = 3.0;  ///< automatic: the range it may take [EV]
  /// "" when usable, else what is wrong (names the field).
  std::string validate() const;
};

class AutoExposure {
 public:
  /// Throws std::invalid_argument for invalid params.
  explicit AutoExposure(const ExposureParams& params = ExposureParams());
  const ExposureParams& params() const { return params_; }
  /// The exposure for the next frame [EV] and its gain 2^ev.
  double ev() const { return ev_; }
  float gain() const;
  /// Takes the 8-bit RGB image (row-major, 3 bytes a pixel) drawn at gain(): in automatic mode the
  /// next exposure corrects rate x log2(target / its mean luma), within [min_ev, max_ev]; fixed,
  /// nothing changes. An empty image changes nothing.
  void update(const std::vector<std::uint8_t>& rgb, int width_px, int height_px);
  /// Mean Rec. 709 luma [0, 1] over every 4th pixel of every 4th row (a meter's sampling: a
  /// sixteenth of a frame's pixels estimates the mean to a fraction of a level).
  static double meanLuminance(const std::vector<std::uint8_t>& rgb, int width_px, int height_px);

 private:
  ExposureParams params_;
  double ev_;
};

}  // namespace agri_fly
