#include "agri_fly/render/sensor_effects.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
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
  std::vector<std::uint8_t> hole;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// Disparity [px] of a rendered depth (REP 117 values): +inf (no return) and NaN have none, -inf
// (too near) the largest the camera can see. Branch-free, so the loops over it vectorise.
inline float disparityOf(float z, float fb_px_m, float near_m) {
  const float disparity = fb_px_m / (z > 0.0f ? z : near_m);
  return z < std::numeric_limits<float>::infinity() ? disparity : 0.0f;  // false for NaN and +inf
}

// The disparity image of `z` into scratch().disparity.
float* disparityImage(const std::vector<float>& z, int w, int h, float fb_px_m, float near_m) {
  cv::Mat& disparity = scratch().disparity;
  disparity.create(h, w, CV_32F);
  float* dp = disparity.ptr<float>();
  const float* zp = z.data();
  for (int i = 0; i < w * h; ++i) dp[i] = disparityOf(zp[i], fb_px_m, near_m);
  return dp;
}

// Structures narrower than `side` px are not matched: a grey opening of the disparity (erode then
// dilate with a side x side square) removes every near feature that cannot hold such a square, and
// what the opening leaves is the depth behind them. Keeps `disparity` that of the new depth.
void removeThinStructures(std::vector<float>* depth, float* disparity, int w, int h, int side, float fb_px_m,
                          float near_m, double relative_step) {
  std::vector<float>& z = *depth;
  cv::Mat disparity_image(h, w, CV_32F, disparity);
  cv::Mat& opened = scratch().opened;
  // OpenCV's default border for morphology ignores what is outside the image (+max for the
  // erosion, -max for the dilation): a structure at the border is judged by its visible part.
  cv::morphologyEx(disparity_image, opened, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side)));
  const float* op = opened.ptr<float>();
  const float minus_inf = -std::numeric_limits<float>::infinity();
  const float keep = static_cast<float>(1.0 - relative_step);
  float* zp = z.data();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  // Only what stands out of its surroundings by more than an edge step vanishes (not the sub-edge
  // ripples of a slanted surface): d - o > step d. The depth and the disparity are updated in two
  // loops, as GCC does not vectorise two selects on one condition in one loop.
  for (std::size_t i = 0; i < n; ++i) {
    const float behind = fb_px_m / op[i];  // +inf where the opening found nothing (o = 0)
    const float seen = behind < near_m ? minus_inf : behind;
    const float zi = zp[i];
    zp[i] = op[i] < keep * disparity[i] ? seen : zi;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const float d = disparity[i];
    const float seen_disparity = disparityOf(zp[i], fb_px_m, near_m);
    disparity[i] = op[i] < keep * d ? seen_disparity : d;
  }
}

// Left-reference stereo: pixel u matches u - d(u) in the right image. It is occluded (NaN) when a
// nearer pixel u' > u lands within half a pixel of that spot or left of it (u' - d(u') <=
// u - d(u) + 1/2: the background strip of width d_near - d_far left of a nearer object's edge, the
// edge being half a pixel left of the object's first pixel centre), and unmatched when the spot
// is outside the image. One right-to-left pass per row with the running max of d - u.
void markOcclusions(std::vector<float>* depth, const float* disparity, int w, int h) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Rows are independent; four at a time keep four running maxima in flight, as one row's pass is
  // a chain of dependent max operations.
  constexpr int kRows = 4;
  for (int v0 = 0; v0 < h; v0 += kRows) {
    const int rows = std::min(kRows, h - v0);
    float* z[kRows];
    const float* d[kRows];
    float max_shift[kRows];  // max over u' > u of d(u') - u'
    for (int r = 0; r < kRows; ++r) {
      const int v = v0 + std::min(r, rows - 1);  // a short last group repeats its last row (idempotent)
      z[r] = depth->data() + static_cast<std::size_t>(v) * w;
      d[r] = disparity + static_cast<std::size_t>(v) * w;
      max_shift[r] = -std::numeric_limits<float>::infinity();
    }
    for (int u = w - 1; u >= 0; --u) {
      const float uf = static_cast<float>(u);
      for (int r = 0; r < kRows; ++r) {
        const float shift = d[r][u] - uf;
        const bool occluded = (max_shift[r] >= shift - 0.5f) | (uf - d[r][u] < -0.5f);
        // Non-finite pixels keep their meaning (no return, too near, already a hole).
        const float zu = z[r][u];
        z[r][u] = occluded & (zu - zu == 0.0f) ? nan : zu;
        max_shift[r] = std::max(max_shift[r], shift);
      }
    }
  }
}

// Standard normal draws from a quantile table: entry k is the normal quantile at (k + 1/2) / 2^16,
// so a 16-bit uniform index gives a normal draw, exact to the table's resolution and cut at
// +-4.3 sigma (the variance lost is 2e-4 of it). Four draws per 64-bit hash make a frame's noise
// several times cheaper than a normal generator's.
const std::vector<float>& normalQuantiles() {
  static const std::vector<float> table = [] {
    std::vector<float> q(1u << 16);
    for (std::size_t k = 0; k < q.size() / 2; ++k) {
      const double p = (static_cast<double>(k) + 0.5) / static_cast<double>(q.size());  // lower tail
      // Abramowitz & Stegun 26.2.23 (error < 4.5e-4), then Newton on 0.5 erfc(-x / sqrt 2) = p.
      const double t = std::sqrt(-2.0 * std::log(p));
      double x = -(t - (2.515517 + 0.802853 * t + 0.010328 * t * t) /
                           (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t));
      for (int it = 0; it < 8; ++it) x -= (0.5 * std::erfc(-x / std::sqrt(2.0)) - p) / (std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI));
      q[k] = static_cast<float>(x);
      q[q.size() - 1 - k] = static_cast<float>(-x);
    }
    return q;
  }();
  return table;
}

// Fills `unit` with n standard normal draws from the frame's seed.
void fillUnitNormals(std::uint64_t frame_seed, std::size_t n, float* unit) {
  const float* q = normalQuantiles().data();
  for (std::size_t i = 0; i < n; i += 4) {
    const std::uint64_t bits = Random::deriveSeed(frame_seed, i / 4);
    for (std::size_t k = 0; k < 4 && i + k < n; ++k) unit[i + k] = q[(bits >> (16 * k)) & 0xFFFFu];
  }
}

// A uniform draw in [0, 1) for pixel i of a frame: a counter-based hash (splitmix64's finaliser) of
// the frame's seed and the pixel, so a pixel's draw does not depend on how many pixels before it
// needed one.
inline double pixelUniform(std::uint64_t frame_seed, std::size_t i) {
  return static_cast<double>(Random::deriveSeed(frame_seed, i) >> 11) * 0x1.0p-53;
}

// Marks hole[i] = 1 for the pixels at a depth edge (a 4-neighbour invalid or differing by more
// than `step` of the pixel's depth) whose draw falls under `probability`. Invalid pixels are not
// marked (they are holes already). First the edge flags, branch-free, then a draw for each edge.
void markEdgeHoles(const std::vector<float>& z, int w, int h, float step, double probability,
                   std::uint64_t frame_seed, std::vector<std::uint8_t>* hole) {
  hole->assign(z.size(), 0);
  std::uint8_t* edge = hole->data();
  // |e - d| <= step d is false for any non-finite e: an invalid neighbour makes an edge too.
  auto differs = [step](float d, float e) { return !(std::fabs(e - d) <= step * d); };
  for (int v = 0; v < h; ++v) {
    const float* row = &z[static_cast<std::size_t>(v) * w];
    const float* up = v > 0 ? row - w : row;  // a missing row is compared with itself: no edge
    const float* down = v + 1 < h ? row + w : row;
    std::uint8_t* out = edge + static_cast<std::size_t>(v) * w;
    auto mark = [&](int u, float left, float right) {
      const float d = row[u];
      const bool at_edge = differs(d, left) | differs(d, right) | differs(d, up[u]) | differs(d, down[u]);
      out[u] = at_edge & (d - d == 0.0f);
    };
    mark(0, row[0], row[std::min(1, w - 1)]);  // a missing neighbour is compared with the pixel itself
    for (int u = 1; u + 1 < w; ++u) mark(u, row[u - 1], row[u + 1]);
    if (w > 1) mark(w - 1, row[w - 2], row[w - 1]);
  }
  // Edges are a small fraction of the pixels: skip eight non-edges at a time.
  for (std::size_t i = 0; i < z.size(); i += 8) {
    std::uint64_t word = 0;
    const std::size_t count = std::min<std::size_t>(8, z.size() - i);
    std::memcpy(&word, edge + i, count);
    if (word == 0) continue;
    for (std::size_t k = i; k < i + count; ++k) {
      if (edge[k]) edge[k] = pixelUniform(frame_seed, k) < probability;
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
    const float fb_px_m = static_cast<float>(camera.fx_px * params.depth_stereo_baseline_m);  // disparity [px] = fb / z
    const float camera_near_m = static_cast<float>(camera.near_m);
    const int side = static_cast<int>(std::lround(params.depth_min_structure_px));
    if (stereo) {
      float* disparity = disparityImage(z, w, h, fb_px_m, camera_near_m);
      if (side >= 2)
        removeThinStructures(&z, disparity, w, h, side, fb_px_m, camera_near_m, params.depth_edge_relative_step);
      markOcclusions(&z, disparity, w, h);
    }
    std::vector<std::uint8_t>& hole = scratch().hole;
    hole.clear();
    if (params.depth_edge_hole_probability > 0.0) {
      markEdgeHoles(z, w, h, static_cast<float>(params.depth_edge_relative_step), params.depth_edge_hole_probability,
                    depth_random.engine()(), &hole);
    }
    if (params.depth_blur_sigma_px > 0.0) blurValidDepth(&z, w, h, params.depth_blur_sigma_px);
    const double stereo_at_1m_m = stereo ? params.depth_subpixel_rms_px / fb_px_m : 0.0;
    const float at_1m_m = static_cast<float>(params.depth_noise_sigma_at_1m_m + stereo_at_1m_m);
    const float const_m = static_cast<float>(params.depth_noise_sigma_const_m);
    const bool noisy = const_m > 0.0f || at_1m_m > 0.0f;
    const float near_m = static_cast<float>(std::max(camera.near_m, params.depth_min_range_m));
    const float far_m = static_cast<float>(
        params.depth_max_range_m > 0.0 ? std::min(camera.far_m, params.depth_max_range_m) : camera.far_m);
    const float inf = std::numeric_limits<float>::infinity();
    // Unit normal draws for every pixel, seeded from the frame's depth stream so that the frame
    // stays a function of its seed.
    cv::Mat& unit_noise = scratch().unit_noise;
    if (noisy) {
      unit_noise.create(h, w, CV_32F);
      fillUnitNormals(depth_random.engine()(), n, unit_noise.ptr<float>());
    }
    const float* unit = noisy ? unit_noise.ptr<float>() : nullptr;
    float* zp = z.data();
    const std::uint8_t* holes = hole.empty() ? nullptr : hole.data();
    // Branch-free per pixel, so that it vectorises: holes, then the noise, then the range again
    // (REP 117: beyond the far limit +inf, nearer -inf). Non-finite pixels stay as they are.
    for (std::size_t i = 0; i < n; ++i) {
      const float d = zp[i];
      const bool finite = d - d == 0.0f;
      const float sigma = const_m + at_1m_m * d * d;
      const float noisy_d = unit ? d + sigma * unit[i] : d;
      const float ranged = noisy_d > far_m ? inf : noisy_d < near_m ? -inf : noisy_d;
      const float out = holes && holes[i] ? nan : ranged;
      zp[i] = finite ? out : d;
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
