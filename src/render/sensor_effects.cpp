#include "agri_fly/render/sensor_effects.h"

#include <opencv2/imgproc.hpp>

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
         depth_blur_sigma_px > 0 || rgb_noise_sigma > 0 || rgb_blur_sigma_px > 0;
}

std::string SensorEffectsParams::validate() const {
  const std::pair<const char*, double> non_negative[] = {
      {"depth_noise_sigma_const_m", depth_noise_sigma_const_m}, {"depth_noise_sigma_at_1m_m", depth_noise_sigma_at_1m_m},
      {"depth_edge_relative_step", depth_edge_relative_step},   {"depth_blur_sigma_px", depth_blur_sigma_px},
      {"rgb_noise_sigma", rgb_noise_sigma},                     {"rgb_blur_sigma_px", rgb_blur_sigma_px}};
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
    std::vector<std::uint8_t> edge;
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
    const bool noisy = params.depth_noise_sigma_const_m > 0.0 || params.depth_noise_sigma_at_1m_m > 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(z[i])) continue;
      if (!edge.empty() && edge[i] && depth_random.bernoulli(params.depth_edge_hole_probability)) {
        z[i] = nan;
        continue;
      }
      if (noisy) {
        const double d = z[i];
        const double sigma = params.depth_noise_sigma_const_m + params.depth_noise_sigma_at_1m_m * d * d;
        const double noisy_d = d + depth_random.gaussian(sigma);
        // Out of range as the renderer marks it (REP 117): beyond far_m +inf, nearer than near_m -inf.
        const float inf = std::numeric_limits<float>::infinity();
        z[i] = noisy_d > camera.far_m ? inf : noisy_d < camera.near_m ? -inf : static_cast<float>(noisy_d);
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
