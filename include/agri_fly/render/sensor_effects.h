#pragma once
// Sensor imperfections applied to ground-truth renders: a stereo depth camera's error model (depth
// noise from the subpixel disparity error, occlusion shadows, thin structures below the matcher's
// window dropping out, minimum and maximum range), holes at depth discontinuities, blur (the paper
// blurs Unity's output to resemble a D455), and RGB noise and blur. Every parameter defaults to 0
// (= ground truth); config/cameras.yaml's `d455` preset is the RealSense D455 (docs/sensors.md).
#include <cstdint>
#include <string>

namespace agri_fly {

struct PinholeCameraParams;
struct RenderedFrame;

struct SensorEffectsParams {
  /// Depth noise: z += N(0, sigma), sigma = depth_noise_sigma_const_m + depth_noise_sigma_at_1m_m * z^2 (z in m).
  /// A D455 at 848x480 has roughly 0.002..0.005 m at 1 m (sigma = z^2 * subpixel / (f * baseline)).
  double depth_noise_sigma_const_m = 0.0;
  double depth_noise_sigma_at_1m_m = 0.0;
  /// Stereo pair: baseline b [m] (0 = no stereo model) and the matcher's subpixel disparity error
  /// [px RMS]. Adds sigma_z = z^2 * subpixel / (fx * b) (fx of this camera's resolution) to the
  /// depth noise; with b > 0 pixels no longer seen by the second imager (occlusion shadows left of
  /// nearer objects, the left band whose match falls outside the image) are NaN, and thin
  /// structures use disparity fx * b / z.
  double depth_stereo_baseline_m = 0.0;
  double depth_subpixel_rms_px = 0.0;
  /// Structures narrower than this [px] in either direction (a grey opening of the disparity with a
  /// square of this side) are not matched: the depth behind them shows through (0 = off; < 2 does nothing).
  double depth_min_structure_px = 0.0;
  /// Measured depth nearer than this is -inf (too near), farther +inf (no return). 0 = the camera's
  /// near_m / far_m; they only narrow the camera's range.
  double depth_min_range_m = 0.0;
  double depth_max_range_m = 0.0;
  /// Probability that a pixel at a depth edge becomes a hole (NaN), as stereo matching fails there.
  double depth_edge_hole_probability = 0.0;
  /// A pixel is at an edge when a 4-neighbour's depth differs by more than this fraction of its own
  /// depth, or the neighbour is invalid while it is not.
  double depth_edge_relative_step = 0.05;
  /// Gaussian blur of depth [px sigma], over valid pixels only (holes are not filled, NaN does not spread).
  double depth_blur_sigma_px = 0.0;
  /// Additive Gaussian noise on each RGB channel [0..255 intensity units].
  double rgb_noise_sigma = 0.0;
  /// Gaussian blur of the RGB image [px sigma].
  double rgb_blur_sigma_px = 0.0;

  /// True if any effect changes the images.
  bool any() const;
  /// "" if usable, else the reason.
  std::string validate() const;
};

/// Applies the effects in place: thin structures out, occlusion shadows, edge holes (found on the
/// unblurred depth), depth blur, depth noise, then the valid range again (noise can push a pixel
/// outside it: REP 117, +inf beyond, -inf nearer); RGB blur, then noise (clamped). Non-finite
/// pixels (+inf: open sky or beyond range) get no noise. All draws come from Random(seed); same
/// seed and frame, same output.
/// Throws std::invalid_argument if params are invalid.
void applySensorEffects(const SensorEffectsParams& params, const PinholeCameraParams& camera, std::uint64_t seed,
                        RenderedFrame* frame);

}  // namespace agri_fly
