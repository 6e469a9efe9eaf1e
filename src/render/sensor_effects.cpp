#include "agri_fly/render/sensor_effects.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "agri_fly/common/random.h"
#include "agri_fly/render/camera_model.h"
#include "agri_fly/render/osmesa_renderer.h"

namespace agri_fly {

bool SensorEffectsParams::any() const {
  return depth_noise_sigma_const_m > 0 || depth_noise_sigma_at_1m_m > 0 || depth_edge_hole_probability > 0 ||
         depth_blur_sigma_px > 0 || rgb_noise_sigma > 0 || rgb_blur_sigma_px > 0 || depth_stereo_baseline_m > 0 ||
         depth_min_structure_px > 0 || depth_min_range_m > 0 || depth_max_range_m > 0;
}

std::string SensorEffectsParams::validate() const {
  const std::pair<const char*, double> non_negative[] = {
      {"depth_noise_sigma_const_m", depth_noise_sigma_const_m}, {"depth_noise_sigma_at_1m_m", depth_noise_sigma_at_1m_m},
      {"depth_edge_relative_step", depth_edge_relative_step},   {"depth_blur_sigma_px", depth_blur_sigma_px},
      {"rgb_noise_sigma", rgb_noise_sigma},                     {"rgb_blur_sigma_px", rgb_blur_sigma_px},
      {"depth_stereo_baseline_m", depth_stereo_baseline_m},     {"depth_subpixel_rms_px", depth_subpixel_rms_px},
      {"depth_min_structure_px", depth_min_structure_px},       {"depth_min_range_m", depth_min_range_m},
      {"depth_max_range_m", depth_max_range_m}};
  for (const auto& kv : non_negative) {
    if (!(std::isfinite(kv.second) && kv.second >= 0.0)) {
      std::ostringstream s;
      s << kv.first << "=" << kv.second << " must be finite and >= 0";
      return s.str();
    }
  }
  if (!(depth_edge_hole_probability >= 0.0 && depth_edge_hole_probability <= 1.0)) {
    return "depth_edge_hole_probability must be in [0, 1]";
  }
  if (depth_blur_sigma_px > 50.0 || rgb_blur_sigma_px > 50.0) return "blur sigma above 50 px is not a sensor effect";
  if (depth_min_structure_px > 64.0) return "depth_min_structure_px above 64 px is not a stereo matcher";
  if (depth_subpixel_rms_px > 0.0 && !(depth_stereo_baseline_m > 0.0))
    return "depth_subpixel_rms_px needs depth_stereo_baseline_m > 0";
  if (depth_min_range_m > 0.0 && depth_max_range_m > 0.0 && !(depth_min_range_m < depth_max_range_m))
    return "depth_min_range_m must be below depth_max_range_m";
  return "";
}

namespace {

// Blur over valid pixels only (normalised convolution), so holes neither spread nor get filled.
void blurValidDepth(std::vector<float>* depth, int w, int h, double sigma_px) {
  cv::Mat z(h, w, CV_32F, depth->data());
  cv::Mat valid(h, w, CV_32F), values(h, w, CV_32F);
  for (int i = 0; i < w * h; ++i) {
    const float d = (*depth)[i];
    const bool ok = std::isfinite(d);
    valid.ptr<float>()[i] = ok ? 1.0f : 0.0f;
    values.ptr<float>()[i] = ok ? d : 0.0f;
  }
  cv::Mat blurred_values, blurred_weights;
  cv::GaussianBlur(values, blurred_values, cv::Size(0, 0), sigma_px, sigma_px, cv::BORDER_REPLICATE);
  cv::GaussianBlur(valid, blurred_weights, cv::Size(0, 0), sigma_px, sigma_px, cv::BORDER_REPLICATE);
  for (int i = 0; i < w * h; ++i) {
    if (valid.ptr<float>()[i] > 0.0f) z.ptr<float>()[i] = blurred_values.ptr<float>()[i] / blurred_weights.ptr<float>()[i];
  }
}

// Per-thread images reused from frame to frame: allocating them anew each frame costs more in
// page faults than the work done in them.
struct Scratch {
  cv::Mat disparity, opened, unit_noise;
  std::vector<std::uint8_t> edge;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// Disparity [px] of a rendered depth (REP 117 values): +inf (no return) and NaN have none, -inf
// (too near) the largest the camera can see.
float disparityOf(float z, double fb_px_m, double near_m) {
  if (std::isnan(z) || z == std::numeric_limits<float>::infinity()) return 0.0f;
  return static_cast<float>(fb_px_m / (z > 0.0f ? z : near_m));
}

// Structures narrower than `side` px are not matched: a grey opening of the disparity (erode then
// dilate with a side x side square) removes every near feature that cannot hold such a square, and
// what the opening leaves is the depth behind them.
void removeThinStructures(std::vector<float>* depth, int w, int h, int side, double fb_px_m, double near_m,
                          double relative_step) {
  std::vector<float>& z = *depth;
  cv::Mat& disparity = scratch().disparity;
  disparity.create(h, w, CV_32F);
  float* dp = disparity.ptr<float>();
  for (int i = 0; i < w * h; ++i) dp[i] = disparityOf(z[i], fb_px_m, near_m);
  cv::Mat& opened = scratch().opened;
  // OpenCV's default border for morphology ignores what is outside the image (+max for the
  // erosion, -max for the dilation): a structure at the border is judged by its visible part.
  cv::morphologyEx(disparity, opened, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side)));
  const float* op = opened.ptr<float>();
  const float inf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < w * h; ++i) {
    const float d = dp[i], o = op[i];
    // Only what stands out of its surroundings by more than an edge step vanishes (not the
    // sub-edge ripples of a slanted surface).
    if (!(d - o > relative_step * d)) continue;
    z[i] = o > 0.0f ? static_cast<float>(fb_px_m / o) : inf;
    if (z[i] < near_m) z[i] = -inf;
  }
}

// Left-reference stereo: pixel u matches u - d(u) in the right image. It is occluded (NaN) when a
// nearer pixel u' > u lands within half a pixel of that spot or left of it (u' - d(u') <=
// u - d(u) + 1/2: the background strip of width d_near - d_far left of a nearer object's edge, the
// edge being half a pixel left of the object's first pixel centre), and unmatched when the spot
// is outside the image. One right-to-left pass per row with the running max of d - u.
void markOcclusions(std::vector<float>* depth, int w, int h, double fb_px_m, double near_m) {
  std::vector<float>& z = *depth;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> d(w);
  for (int v = 0; v < h; ++v) {
    float* row = &z[static_cast<std::size_t>(v) * w];
    for (int u = 0; u < w; ++u) d[u] = disparityOf(row[u], fb_px_m, near_m);
    float max_shift = -std::numeric_limits<float>::infinity();  // max over u' > u of d(u') - u'
    for (int u = w - 1; u >= 0; --u) {
      const float shift = d[u] - static_cast<float>(u);
      if (std::isfinite(row[u]) && (max_shift >= shift - 0.5f || static_cast<float>(u) - d[u] < -0.5f)) row[u] = nan;
      max_shift = std::max(max_shift, shift);
    }
  }
}

}  // namespace

void applySensorEffects(const SensorEffectsParams& params, const PinholeCameraParams& camera, std::uint64_t seed,
                        RenderedFrame* frame) {
  const std::string why = params.validate();
  if (!why.empty()) throw std::invalid_argument("sensor effects: " + why);
  if (!params.any()) return;
  const int w = frame->width_px, h = frame->height_px;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  // Separate streams so enabling RGB noise does not change the depth noise of the same seed.
  Random depth_random(Random::deriveSeed(seed, 1)), rgb_random(Random::deriveSeed(seed, 2));
  const float nan = std::numeric_limits<float>::quiet_NaN();

  if (frame->depth_m.size() == n) {
    std::vector<float>& z = frame->depth_m;
    const bool stereo = params.depth_stereo_baseline_m > 0.0;
    const double fb_px_m = camera.fx_px * params.depth_stereo_baseline_m;  // disparity [px] = fb / z
    const int side = static_cast<int>(std::lround(params.depth_min_structure_px));
    if (stereo && side >= 2) removeThinStructures(&z, w, h, side, fb_px_m, camera.near_m, params.depth_edge_relative_step);
    if (stereo) markOcclusions(&z, w, h, fb_px_m, camera.near_m);
    std::vector<std::uint8_t>& edge = scratch().edge;
    edge.clear();
    if (params.depth_edge_hole_probability > 0.0) {
      edge.assign(n, 0);
      const float step = static_cast<float>(params.depth_edge_relative_step);
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          const float d = z[frame->index(u, v)];
          if (!std::isfinite(d)) continue;
          const int nu[4] = {u - 1, u + 1, u, u}, nv[4] = {v, v, v - 1, v + 1};
          for (int k = 0; k < 4; ++k) {
            if (nu[k] < 0 || nu[k] >= w || nv[k] < 0 || nv[k] >= h) continue;
            const float e = z[frame->index(nu[k], nv[k])];
            if (!std::isfinite(e) || std::fabs(e - d) > step * d) {
              edge[frame->index(u, v)] = 1;
              break;
            }
          }
        }
      }
    }
    if (params.depth_blur_sigma_px > 0.0) blurValidDepth(&z, w, h, params.depth_blur_sigma_px);
    const double stereo_at_1m_m = stereo ? params.depth_subpixel_rms_px / fb_px_m : 0.0;
    const double at_1m_m = params.depth_noise_sigma_at_1m_m + stereo_at_1m_m;
    const bool noisy = params.depth_noise_sigma_const_m > 0.0 || at_1m_m > 0.0;
    const double near_m = std::max(camera.near_m, params.depth_min_range_m);
    const double far_m = params.depth_max_range_m > 0.0 ? std::min(camera.far_m, params.depth_max_range_m) : camera.far_m;
    const bool ranged = near_m > camera.near_m || far_m < camera.far_m;
    const float inf = std::numeric_limits<float>::infinity();
    // Unit normal draws for every pixel in one vectorised fill (a tenth of the per-pixel cost),
    // seeded from the frame's depth stream so that the frame stays a function of its seed.
    cv::Mat& unit_noise = scratch().unit_noise;
    if (noisy) {
      unit_noise.create(h, w, CV_32F);
      cv::RNG(depth_random.engine()()).fill(unit_noise, cv::RNG::NORMAL, 0.0, 1.0);
    }
    const float* unit = noisy ? unit_noise.ptr<float>() : nullptr;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(z[i])) continue;
      if (!edge.empty() && edge[i] && depth_random.bernoulli(params.depth_edge_hole_probability)) {
        z[i] = nan;
        continue;
      }
      if (noisy || ranged) {
        const double d = z[i];
        const double sigma = params.depth_noise_sigma_const_m + at_1m_m * d * d;
        const double noisy_d = noisy ? d + sigma * unit[i] : d;
        // Out of range as the renderer marks it (REP 117): beyond the far limit +inf, nearer -inf.
        z[i] = noisy_d > far_m ? inf : noisy_d < near_m ? -inf : static_cast<float>(noisy_d);
      }
    }
  }

  if (frame->rgb.size() == n * 3) {
    if (params.rgb_blur_sigma_px > 0.0) {
      cv::Mat image(h, w, CV_8UC3, frame->rgb.data());
      cv::Mat blurred;
      cv::GaussianBlur(image, blurred, cv::Size(0, 0), params.rgb_blur_sigma_px, params.rgb_blur_sigma_px,
                       cv::BORDER_REPLICATE);
      blurred.copyTo(image);
    }
    if (params.rgb_noise_sigma > 0.0) {
      for (std::uint8_t& c : frame->rgb) {
        const double value = std::round(c + rgb_random.gaussian(params.rgb_noise_sigma));
        c = static_cast<std::uint8_t>(value < 0.0 ? 0.0 : (value > 255.0 ? 255.0 : value));
      }
    }
  }
}

}  // namespace agri_fly
