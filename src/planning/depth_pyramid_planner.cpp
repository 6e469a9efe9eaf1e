#include "agri_fly/planning/depth_pyramid_planner.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "agri_fly/common/polynomial_trajectory.h"
#include "agri_fly/common/random.h"
#include "depth_minimum.h"
#include "section_geometry.h"

namespace agri_fly {

using namespace section_geometry;  // the section tests of section_geometry.h
using detail::PyramidPlanes;
using detail::Quintics;

namespace {

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Folds one depth row into `acc` (acc[u] = min(acc[u], depth)) with REP 117's meanings: a
// measured depth (> 0, finite) is clamped to `far`, a no-return pixel (+inf) counts as `far`, an
// unknown one (NaN, -inf, <= 0) as `unknown`; returns the number of measured and no-return pixels.
// Branch-free so that it vectorises: it touches every pixel.
int foldRow(const float* __restrict row, float* __restrict acc, int width, float far, float unknown) {
  int valid = 0;
  for (int u = 0; u < width; ++u) {
    const float d = row[u];
    const bool ok = d > 0.0f;  // false for NaN, -inf and <= 0; true for +inf
    const float clean = ok ? (d < far ? d : far) : unknown;
    acc[u] = clean < acc[u] ? clean : acc[u];
    valid += ok;
  }
  return valid;
}

// Inward unit normals of the planes through the camera centre and the pixel edges u = u_edge
// (left/right) and v = v_edge (top/bottom).
void faceNormals(const PinholeIntrinsics& k, double u_left, double u_right, double v_top, double v_bottom,
                 Eigen::Vector3d out[4]) {
  out[0] = Eigen::Vector3d(1, 0, -(u_left - k.cx_px) / k.fx_px).normalized();
  out[1] = Eigen::Vector3d(-1, 0, (u_right - k.cx_px) / k.fx_px).normalized();
  out[2] = Eigen::Vector3d(0, 1, -(v_top - k.cy_px) / k.fy_px).normalized();
  out[3] = Eigen::Vector3d(0, -1, (v_bottom - k.cy_px) / k.fy_px).normalized();
}

// The nearest measured depth (> 0, +inf included) in [begin, end) of a row; +inf if none. Positive
// floats order as their bit patterns do, so this is an integer minimum, which vectorises (a float
// one does not, for NaN's sake).
float nearestMeasured(const float* row, int begin, int end) {
  constexpr std::int32_t kInfBits = 0x7f800000;
  std::int32_t nearest = kInfBits;
  for (int i = begin; i < end; ++i) {
    std::int32_t bits;
    std::memcpy(&bits, row + i, sizeof(bits));
    const std::int32_t x = row[i] > 0.0f ? bits : kInfBits;
    nearest = x < nearest ? x : nearest;
  }
  float out;
  std::memcpy(&out, &nearest, sizeof(out));
  return out;
}

}  // namespace

const float* fillStereoHoles(const DepthImageView& image, int v, float* scratch, int max_run_px,
                             int beyond_range_run_px) {
  const int width = image.width;
  const int stride = image.row_stride > 0 ? image.row_stride : image.width;
  const float* row = image.data + static_cast<std::size_t>(v) * stride;
  // Any NaN: one vectorised pass over the bits (a float comparison with itself does not vectorise).
  std::int32_t nans = 0;
  for (int u = 0; u < width; ++u) {
    std::int32_t bits;
    std::memcpy(&bits, row + u, sizeof(bits));
    nans |= (bits & 0x7fffffff) > 0x7f800000;
  }
  if (!nans) return row;
  std::copy(row, row + width, scratch);
  for (int u = 0; u < width;) {
    if (!std::isnan(row[u])) {
      ++u;
      continue;
    }
    const int begin = u;
    while (u < width && std::isnan(row[u])) ++u;
    // [begin, u): a run of NaN; left at the row's ends, longer than the limit, or next to -inf / <= 0.
    if (begin == 0 || u == width || u - begin > max_run_px) continue;
    if (!(row[begin - 1] > 0.0f) || !(row[u] > 0.0f)) continue;
    // The nearest measured depth within max_run_px of the run (its bounds included): between two
    // no-return pixels this finds the nearer object whose occlusion shadow or edge the run is.
    float nearest = std::min(nearestMeasured(row, std::max(0, begin - max_run_px), begin),
                             nearestMeasured(row, u, std::min(width, u + max_run_px)));
    if (!std::isfinite(nearest) && u - begin <= beyond_range_run_px && begin >= max_run_px) {
      // Between two no-return pixels and short enough to be the hole of content beyond the range,
      // unless the rows around show it is the dropped-out part of something in range: then that.
      // (Nearer the left border it may be the unmatched band of something in range, f b / z wide
      // in a left-reference pair: it stays unknown.)
      const int reach = beyond_range_run_px;
      for (int r = std::max(0, v - reach); r <= std::min(image.height - 1, v + reach); ++r) {
        if (r == v) continue;  // its own row was searched above
        const float* other = image.data + static_cast<std::size_t>(r) * stride;
        nearest = std::min(nearest, nearestMeasured(other, std::max(0, begin - reach), std::min(width, u + reach)));
      }
      std::fill(scratch + begin, scratch + u, nearest);  // +inf when nothing in range is near
    } else if (std::isfinite(nearest)) {
      std::fill(scratch + begin, scratch + u, nearest);
    }
  }
  return scratch;
}

const float* fillStereoHoles(const float* row, float* scratch, int width, int max_run_px, int beyond_range_run_px) {
  return fillStereoHoles(DepthImageView{row, width, 1, 0}, 0, scratch, max_run_px, beyond_range_run_px);
}

int stereoBeyondRangeRunPx(double fx_px, double baseline_m, double range_m) {
  // An occlusion shadow is as wide as its occluder's disparity step, under fx b / z_max when the
  // occluder is beyond the range too; an edge dropout adds a pixel on either side.
  if (!(baseline_m > 0.0) || !(range_m > 0.0)) return 0;
  return static_cast<int>(std::ceil(fx_px * baseline_m / range_m)) + 2;
}

double ProgressRateCost::evaluate(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double T) const {
  return -((start - goal_).norm() - (end - goal_).norm()) / T;
}

std::string DepthPyramidPlannerParams::validate() const {
  std::ostringstream why;
  const std::string lim = limits.validate();
  if (!lim.empty()) return "limits." + lim;
  auto positive = [&](const char* name, double v) {
    if (why.tellp() == 0 && !(v > 0 && std::isfinite(v))) why << name << " must be finite and > 0 (got " << v << ")";
  };
  positive("vehicle_radius_m", vehicle_radius_m);
  positive("min_end_depth_m", min_end_depth_m);
  positive("min_duration_s", min_duration_s);
  positive("no_return_depth_m", no_return_depth_m);
  positive("brake_deceleration_mps2", brake_deceleration_mps2);
  if (why.tellp() == 0 && !(unknown_depth_radii >= 1 && std::isfinite(unknown_depth_radii)))
    why << "unknown_depth_radii must be finite and >= 1 (got " << unknown_depth_radii << ")";
  if (why.tellp() == 0 && !(stereo_baseline_m >= 0 && std::isfinite(stereo_baseline_m)))
    why << "stereo_baseline_m must be finite and >= 0 (got " << stereo_baseline_m << ")";
  if (why.tellp() == 0 && stereo_hole_fill_max_px < 0)
    why << "stereo_hole_fill_max_px must be >= 0 (got " << stereo_hole_fill_max_px << ")";
  positive("min_brake_duration_s", min_brake_duration_s);
  if (why.tellp() != 0) return why.str();
  if (!(max_end_depth_m >= min_end_depth_m) || !std::isfinite(max_end_depth_m))
    why << "max_end_depth_m must be finite and >= min_end_depth_m (got " << max_end_depth_m << ")";
  else if (!(max_duration_s >= min_duration_s) || !std::isfinite(max_duration_s))
    why << "max_duration_s must be finite and >= min_duration_s (got " << max_duration_s << ")";
  else if (!(central_fraction > 0 && central_fraction <= 1))
    why << "central_fraction must be in (0, 1] (got " << central_fraction << ")";
  else if (!(max_speed_per_axis_mps >= 0) || !std::isfinite(max_speed_per_axis_mps))
    why << "max_speed_per_axis_mps must be finite and >= 0 (got " << max_speed_per_axis_mps << ")";
  else if (!(max_speed_mps >= 0) || !std::isfinite(max_speed_mps))
    why << "max_speed_mps must be finite and >= 0 (got " << max_speed_mps << ")";
  else if (!(min_speed_fraction > 0 && min_speed_fraction <= max_speed_fraction) || !std::isfinite(max_speed_fraction))
    why << "min_speed_fraction must be > 0 and <= max_speed_fraction (got " << min_speed_fraction << ", "
        << max_speed_fraction << ")";
  else if (!(min_end_range_m > 0) || !std::isfinite(min_end_range_m))
    why << "min_end_range_m must be finite and > 0 (got " << min_end_range_m << ")";
  else if (!(near_field_max_depth_m > 0) || !std::isfinite(near_field_max_depth_m))
    why << "near_field_max_depth_m must be finite and > 0 (got " << near_field_max_depth_m << ")";
  else if (max_candidates < 0) why << "max_candidates must be >= 0 (got " << max_candidates << ")";
  else if (max_pyramids < 1) why << "max_pyramids must be >= 1 (got " << max_pyramids << ")";
  else if (fov_margin_px < 0) why << "fov_margin_px must be >= 0 (got " << fov_margin_px << ")";
  else if (pyramid_grid_stride_px < 0)
    why << "pyramid_grid_stride_px must be >= 0 (0 = auto) (got " << pyramid_grid_stride_px << ")";
  else if (!(near_field_margin_m >= 0) || !std::isfinite(near_field_margin_m))
    why << "near_field_margin_m must be finite and >= 0 (got " << near_field_margin_m << ")";
  else if (!(min_valid_pixel_fraction >= 0 && min_valid_pixel_fraction <= 1))
    why << "min_valid_pixel_fraction must be in [0, 1] (got " << min_valid_pixel_fraction << ")";
  else if (!(goal_reach_distance_m >= 0) || !std::isfinite(goal_reach_distance_m))
    why << "goal_reach_distance_m must be finite and >= 0 (got " << goal_reach_distance_m << ")";
  else if (!(goal_sample_fraction >= 0 && goal_sample_fraction <= 1))
    why << "goal_sample_fraction must be in [0, 1] (got " << goal_sample_fraction << ")";
  else if (!(goal_sample_stddev_m >= 0) || !std::isfinite(goal_sample_stddev_m))
    why << "goal_sample_stddev_m must be finite and >= 0 (got " << goal_sample_stddev_m << ")";
  else if (stop_check_interval < 1) why << "stop_check_interval must be >= 1 (got " << stop_check_interval << ")";
  else if (recorded_candidates < 0) why << "recorded_candidates must be >= 0 (got " << recorded_candidates << ")";
  return why.str();
}

void DepthPyramidPlanner::setMaxSpeedPerAxis(double max_speed_mps) {
  if (!(max_speed_mps >= 0.0) || !std::isfinite(max_speed_mps))
    throw std::invalid_argument("max speed per axis must be finite and >= 0, got " + std::to_string(max_speed_mps));
  params_.max_speed_per_axis_mps = max_speed_mps;
}

void DepthPyramidPlanner::setMaxSpeed(double max_speed_mps) {
  if (!(max_speed_mps >= 0.0) || !std::isfinite(max_speed_mps))
    throw std::invalid_argument("max speed must be finite and >= 0, got " + std::to_string(max_speed_mps));
  params_.max_speed_mps = max_speed_mps;
}

DepthPyramidPlanner::DepthPyramidPlanner(const DepthPyramidPlannerParams& params) : params_(params) {
  const std::string why = params.validate();
  if (!why.empty()) throw std::invalid_argument("DepthPyramidPlannerParams: " + why);
  pyramids_.reserve(params.max_pyramids);
  planes_.reserve(params.max_pyramids);
  recorded_.reserve(params.recorded_candidates);
}

std::string DepthPyramidPlanner::prepareFrame(const DepthImageView& depth, const PinholeIntrinsics& k) {
  pyramids_.clear();
  planes_.clear();
  last_hit_ = 0;
  valid_pixels_ = 0;
  near_field_depth_m_ = -std::numeric_limits<double>::infinity();
  std::string why = k.validate();
  if (!why.empty()) return "camera intrinsics: " + why;
  if (depth.data == nullptr || depth.width <= 0 || depth.height <= 0) return "depth image is empty";
  if (depth.width != k.width_px || depth.height != k.height_px) {
    std::ostringstream s;
    s << "depth image is " << depth.width << "x" << depth.height << " but camera info says " << k.width_px << "x"
      << k.height_px;
    return s.str();
  }
  const int stride = depth.row_stride > 0 ? depth.row_stride : depth.width;
  if (stride < depth.width) return "depth image row stride is shorter than its width";
  intrinsics_ = k;
  stride_ = params_.pyramid_grid_stride_px > 0 ? params_.pyramid_grid_stride_px
                                               : std::max(1, static_cast<int>(std::lround(k.width_px / 160.0)));
  grid_w_ = (k.width_px + stride_ - 1) / stride_;
  grid_h_ = (k.height_px + stride_ - 1) / stride_;
  cell_of_u_.resize(k.width_px);
  cell_of_v_.resize(k.height_px);
  for (int u = 0; u < k.width_px; ++u) cell_of_u_[u] = u / stride_;
  for (int v = 0; v < k.height_px; ++v) cell_of_v_[v] = v / stride_;
  const float far = static_cast<float>(params_.no_return_depth_m);
  // An unknown pixel may hide an obstacle anywhere along its ray but in the space round the vehicle
  // that is assumed free (or no plan could start, and no sphere leave it): unknown_depth_radii.
  const float unknown = params_.unknown_depth_is_free
                            ? far
                            : static_cast<float>(params_.unknown_depth_radii * params_.vehicle_radius_m);
  depth_.resize(static_cast<std::size_t>(grid_w_) * grid_h_);
  mask_words_ = (params_.max_pyramids + 63) / 64;
  column_mask_.assign(static_cast<std::size_t>(grid_w_) * mask_words_, 0);
  row_mask_.assign(static_cast<std::size_t>(grid_h_) * mask_words_, 0);
  // Each grid cell keeps the nearest depth of its stride x stride block, so a rectangle of cells
  // is free wherever the full-resolution rectangle it covers is (conservative by construction).
  // Rows are folded into a full-width accumulator first (vectorised), then each block's
  // columns once per grid row.
  row_.resize(k.width_px);
  hole_row_.resize(k.width_px);
  const int hole_fill = params_.stereo_hole_fill_max_px;
  const int beyond_range_run = stereoBeyondRangeRunPx(k.fx_px, params_.stereo_baseline_m, params_.no_return_depth_m);
  // A stereo camera's band at the image border (no match in the other imager) narrows the field of
  // view: the widest NaN run from either border over all rows, up to hole_fill, in whole grid cells.
  int band_left_px = 0, band_right_px = 0;
  if (hole_fill > 0)
    for (int v = 0; v < k.height_px; ++v) {
      const float* row = depth.data + static_cast<std::size_t>(v) * stride;
      int l = 0, r = 0;
      while (l < std::min(hole_fill, k.width_px) && std::isnan(row[l])) ++l;
      while (r < std::min(hole_fill, k.width_px - l) && std::isnan(row[k.width_px - 1 - r])) ++r;
      band_left_px = std::max(band_left_px, l);
      band_right_px = std::max(band_right_px, r);
    }
  crop_left_cells_ = (band_left_px + stride_ - 1) / stride_;
  crop_right_cells_ = (band_right_px + stride_ - 1) / stride_;
  if (crop_left_cells_ + crop_right_cells_ >= grid_w_) crop_left_cells_ = crop_right_cells_ = 0;
  for (int cv = 0; cv < grid_h_; ++cv) {
    float* out = depth_.data() + static_cast<std::size_t>(cv) * grid_w_;
    float* acc = stride_ == 1 ? out : row_.data();  // at stride 1 the grid row is the accumulator
    std::fill(acc, acc + k.width_px, far);
    for (int v = cv * stride_; v < std::min((cv + 1) * stride_, k.height_px); ++v) {
      const float* row = depth.data + static_cast<std::size_t>(v) * stride;
      if (hole_fill > 0) row = fillStereoHoles(depth, v, hole_row_.data(), hole_fill, beyond_range_run);
      valid_pixels_ += foldRow(row, acc, k.width_px, far, unknown);
    }
    if (stride_ > 1)
      for (int cu = 0; cu < grid_w_; ++cu) {
        const int u0 = cu * stride_, u1 = std::min(u0 + stride_, k.width_px);
        out[cu] = planning_detail::depthMinimum(acc + u0, acc + u1);
      }
  }
  // The nearest depth in the field of view (a border band's unknown pixels are outside it).
  float min_depth = std::numeric_limits<float>::infinity();
  for (int cv = 0; cv < grid_h_; ++cv) {
    const float* r = depth_.data() + static_cast<std::size_t>(cv) * grid_w_;
    min_depth = std::min(min_depth, planning_detail::depthMinimum(r + crop_left_cells_, r + grid_w_ - crop_right_cells_));
  }
  if (valid_pixels_ == 0) return "depth image has no valid pixel (all NaN, -inf or <= 0)";
  if (valid_pixels_ < params_.min_valid_pixel_fraction * k.width_px * k.height_px) {
    std::ostringstream s;
    s << "depth image has only " << valid_pixels_ << " valid pixels (min_valid_pixel_fraction "
      << params_.min_valid_pixel_fraction << ")";
    return s.str();
  }
  min_depth_m_ = min_depth;
  // Every observed point has z >= min_depth, so anything shallower than min_depth - radius clears
  // them all; this is what lets a trajectory leave the pyramids' apex region.
  // (capped: the allowance to leave the field of view is for the first stretch only).
  near_field_depth_m_ = std::min(min_depth_m_ - params_.vehicle_radius_m, params_.near_field_max_depth_m);
  // The view's pixel edges: the border bands' whole grid cells are outside it.
  const double fov_left_px = crop_left_cells_ * stride_ - 0.5;
  const double fov_right_px = std::min((grid_w_ - crop_right_cells_) * stride_, k.width_px) - 0.5;
  faceNormals(k, fov_left_px, fov_right_px, -0.5, k.height_px - 0.5, fov_normals_);
  fov_planes_ = pyramidPlanes(fov_normals_, -params_.near_field_margin_m, near_field_depth_m_);
  local_fov_planes_ = pyramidPlanes(fov_normals_, -params_.near_field_margin_m, params_.near_field_max_depth_m);
  // A sphere on the optical axis fits in the field of view from depth r / sin(half the narrower
  // angle) on (the inward face normals' z are the sines of the half-angles); the margin leaves it
  // room to move there.
  double sin_half = 1.0;
  for (const Eigen::Vector3d& n : fov_normals_) sin_half = std::min(sin_half, n.z());
  start_region_depth_m_ = params_.vehicle_radius_m / std::max(sin_half, 1e-3) + params_.near_field_margin_m;
  start_planes_ = pyramidPlanes(fov_normals_, -params_.near_field_margin_m, start_region_depth_m_);
  sphere_fov_planes_ = pyramidPlanes(fov_normals_, params_.vehicle_radius_m, near_field_depth_m_);
  sphere_fov_local_planes_ = pyramidPlanes(fov_normals_, params_.vehicle_radius_m, params_.near_field_max_depth_m);
  near_tiles_.clear();
  // A near-field point has z <= near_field_max_depth_m; its sphere reaches radius further.
  if (params_.local_near_field && near_field_depth_m_ < params_.near_field_max_depth_m)
    near_tiles_.build(depth_.data(), grid_w_, grid_h_, stride_, k,
                      params_.near_field_max_depth_m + params_.vehicle_radius_m);
  return "";
}

bool DepthPyramidPlanner::buildPyramid(const Eigen::Vector3d& seed, DepthPyramid& out) const {
  const PinholeIntrinsics& k = intrinsics_;
  if (!(seed.z() > 0)) return false;
  const double u = k.fx_px * seed.x() / seed.z() + k.cx_px, v = k.fy_px * seed.y() / seed.z() + k.cy_px;
  if (!(u >= -0.5 && u < k.width_px - 0.5 && v >= -0.5 && v < k.height_px - 0.5)) return false;
  const int m = (params_.fov_margin_px + stride_ - 1) / stride_;  // margin in grid cells
  const int lo_u = std::max(m, crop_left_cells_), hi_u = grid_w_ - 1 - std::max(m, crop_right_cells_);
  const int lo_v = m, hi_v = grid_h_ - 1 - m;
  if (lo_u > hi_u || lo_v > hi_v) return false;
  const int fu = std::clamp(static_cast<int>(std::floor(u + 0.5)), 0, k.width_px - 1);
  const int fv = std::clamp(static_cast<int>(std::floor(v + 0.5)), 0, k.height_px - 1);
  if (fu / stride_ < lo_u || fu / stride_ > hi_u || fv / stride_ < lo_v || fv / stride_ > hi_v) return false;
  const int iu = fu / stride_, iv = fv / stride_;
  // Pixels must lie deeper than the seed by the radius so the base (min depth - radius) is
  // behind the seed point.
  const float threshold = static_cast<float>(seed.z() + params_.vehicle_radius_m);
  const float* img = depth_.data();
  const int w = grid_w_;
  float dmin = img[iv * w + iu];
  if (!(dmin > threshold)) return false;
  int u0 = iu, u1 = iu, v0 = iv, v1 = iv;
  bool left = false, right = false, top = false, bottom = false;
  auto column = [&](int uc, float& mn) {
    for (int r = v0; r <= v1; ++r) {
      const float d = img[r * w + uc];
      if (!(d > threshold)) return false;
      mn = std::min(mn, d);
    }
    return true;
  };
  auto row = [&](int vr, float& mn) {
    // Every cell deeper than the threshold iff their minimum is (the grid holds no NaN), and the
    // minimum of a run vectorises where the early out does not.
    const float* p = img + vr * w;
    const float d = planning_detail::depthMinimum(p + u0, p + u1 + 1);
    if (!(d > threshold)) return false;
    mn = std::min(mn, d);
    return true;
  };
  // Grow one pixel per side per round, so the rectangle stays roughly centred on the seed.
  while (!(left && right && top && bottom)) {
    float mn = dmin;
    if (!left) {
      if (u0 > lo_u && column(u0 - 1, mn)) --u0, dmin = mn;
      else left = true;
    }
    mn = dmin;
    if (!right) {
      if (u1 < hi_u && column(u1 + 1, mn)) ++u1, dmin = mn;
      else right = true;
    }
    mn = dmin;
    if (!top) {
      if (v0 > lo_v && row(v0 - 1, mn)) --v0, dmin = mn;
      else top = true;
    }
    mn = dmin;
    if (!bottom) {
      if (v1 < hi_v && row(v1 + 1, mn)) ++v1, dmin = mn;
      else bottom = true;
    }
  }
  // Back to full-resolution pixels: the faces pass through the outer edges of the cells.
  out.u_min = u0 * stride_;
  out.u_max = std::min(u1 * stride_ + stride_ - 1, k.width_px - 1);
  out.v_min = v0 * stride_;
  out.v_max = std::min(v1 * stride_ + stride_ - 1, k.height_px - 1);
  out.base_depth_m = dmin - params_.vehicle_radius_m;
  faceNormals(k, out.u_min - 0.5, out.u_max + 0.5, out.v_min - 0.5, out.v_max + 0.5, out.normals);
  return true;
}

bool DepthPyramidPlanner::cellOf(double x, double y, double z, int& cu, int& cv) const {
  if (!(z > 0)) return false;
  const PinholeIntrinsics& k = intrinsics_;
  const double inv_z = 1.0 / z;
  // Pixel i covers [i - 0.5, i + 0.5): i = floor(u + 0.5), a truncation once it is known >= 0.
  const double u = k.fx_px * x * inv_z + k.cx_px + 0.5, v = k.fy_px * y * inv_z + k.cy_px + 0.5;
  if (!(u >= 0 && u < k.width_px && v >= 0 && v < k.height_px)) return false;
  cu = cell_of_u_[static_cast<int>(u)];
  cv = cell_of_v_[static_cast<int>(v)];
  return true;
}

bool DepthPyramidPlanner::sectionFree(const Quintics& q, double t1, double t2) {
  const SectionVerdict global = sectionFreeWithNearField(q, t1, t2, near_field_depth_m_, false, true);
  if (global == SectionVerdict::kFree) return true;
  // The near field bounded by the nearest pixel anywhere is shallower than it may be: try the
  // local one, proven against the tiles of observed points, down to its full depth.
  if (!params_.local_near_field || !(near_field_depth_m_ < params_.near_field_max_depth_m)) return false;
  const double z1 = evalQuintic(q.c[2], t1), z2 = evalQuintic(q.c[2], t2);
  if (!(std::min(z1, z2) < params_.near_field_max_depth_m)) return false;
  // Deeper than the local near field, the retry needs the section's deep end inside one of the
  // pyramids the first try left (it may not grow one unless the first try stopped in the near
  // field): when none holds that point, it cannot succeed, and the crossing need not be found.
  if (global == SectionVerdict::kNotInPyramids && std::max(z1, z2) > params_.near_field_max_depth_m) {
    const double t_deep = z1 > z2 ? t1 : t2;
    if (!pointInPyramids(evalQuintic(q.c[0], t_deep), evalQuintic(q.c[1], t_deep), std::max(z1, z2))) return false;
  }
  // The pyramid part keeps its deep end, the seed a new pyramid grows from: if the first try got
  // that far it already grew (or could not grow) that pyramid, and growing it again would scan
  // the image for the same answer.
  const bool may_build = global == SectionVerdict::kNearFieldBlocked;
  return sectionFreeWithNearField(q, t1, t2, params_.near_field_max_depth_m, true, may_build) == SectionVerdict::kFree;
}

DepthPyramidPlanner::SectionVerdict DepthPyramidPlanner::sectionFreeWithNearField(const Quintics& q, double t1,
                                                                                  double t2, double nf, bool local,
                                                                                  bool may_build) {
  SectionHull hull;
  const double* zc = q.c[2];
  const double z1 = evalQuintic(zc, t1), z2 = evalQuintic(zc, t2);
  // Near field: shallower than every observed point minus the radius (global) or at least the
  // radius from each observed point (local), and inside the field of view widened by
  // near_field_margin_m (the start sits just behind the camera) or, with near_field_sphere_in_fov,
  // the sphere inside the field of view beyond the start region (where no camera holds it).
  const PyramidPlanes& near_planes = local ? local_fov_planes_ : fov_planes_;
  auto near_free = [&](const SectionHull& h, double ta, double tb) {
    if (!params_.near_field_sphere_in_fov) {
      if (!sectionInside(h, near_planes)) return false;
    } else if (!nearFieldInView(q, h, ta, tb, local ? sphere_fov_local_planes_ : sphere_fov_planes_)) {
      return false;
    }
    return !local || near_tiles_.sectionClear(h.b, params_.vehicle_radius_m, 4);
  };
  if (std::max(z1, z2) <= nf) {
    sectionHull(q, t1, t2, hull);
    return near_free(hull, t1, t2) ? SectionVerdict::kFree : SectionVerdict::kNearFieldBlocked;
  }
  double ta = t1, tb = t2;
  if (std::min(z1, z2) < nf) {
    // The section is depth-monotone: one crossing of the near-field depth.
    const double tc = nearSideCrossing(zc, t1, t2, z1, z2, nf, kCrossingToleranceM);
    double near_a = t1, near_b = t2;
    if (z1 < z2) {
      sectionHull(q, t1, tc, hull);
      ta = near_b = tc;
    } else {
      sectionHull(q, tc, t2, hull);
      tb = near_a = tc;
    }
    // Without building, the pyramid lookup changes nothing and costs a fraction of the tile
    // bounds: try it first (the verdict is the same either way).
    if (!may_build && !sectionInPyramids(q, ta, tb, false)) return SectionVerdict::kNotInPyramids;
    if (!near_free(hull, near_a, near_b)) return SectionVerdict::kNearFieldBlocked;
    if (!may_build) return SectionVerdict::kFree;
  }
  return sectionInPyramids(q, ta, tb, may_build) ? SectionVerdict::kFree : SectionVerdict::kNotInPyramids;
}

bool DepthPyramidPlanner::nearFieldInView(const Quintics& q, const SectionHull& h, double ta, double tb,
                                          const PyramidPlanes& sphere_planes) const {
  const double za = h.b[2][0], zb = h.b[2][5];  // the part is depth-monotone: its ends bound it
  const double start = start_region_depth_m_;
  if (std::max(za, zb) <= start) return sectionInside(h, start_planes_);
  if (std::min(za, zb) >= start) return sectionInside(h, sphere_planes);
  // Across the start region's depth: its shallow part there, the rest with the sphere in view.
  const double tc = nearSideCrossing(q.c[2], ta, tb, za, zb, start, kCrossingToleranceM);
  SectionHull shallow, deep;
  sectionHull(q, za < zb ? ta : tc, za < zb ? tc : tb, shallow);
  sectionHull(q, za < zb ? tc : ta, za < zb ? tb : tc, deep);
  return sectionInside(shallow, start_planes_) && sectionInside(deep, sphere_planes);
}

// Only pyramids whose pixel rectangle holds the point's cell can hold it (a point inside an
// inflated pyramid projects at least r f / z pixels inside its rectangle); the column and row masks
// give them without touching the others. The one that held the last section goes first:
// neighbouring candidates tend to share one.
template <class Holds>
int DepthPyramidPlanner::firstCoveringPyramid(double x, double y, double z, Holds holds) const {
  const int n = static_cast<int>(pyramids_.size());
  int cu = 0, cv = 0;
  if (n == 0 || !cellOf(x, y, z, cu, cv)) return -1;
  const std::uint64_t* col = column_mask_.data() + static_cast<std::size_t>(cu) * mask_words_;
  const std::uint64_t* row = row_mask_.data() + static_cast<std::size_t>(cv) * mask_words_;
  const int last_word = last_hit_ / 64;
  const std::uint64_t last_bit = std::uint64_t{1} << (last_hit_ % 64);
  const bool last_covers = last_hit_ < n && (col[last_word] & row[last_word] & last_bit) != 0;
  if (last_covers && holds(planes_[last_hit_])) return last_hit_;
  for (int w = 0; w < mask_words_; ++w) {
    std::uint64_t bits = col[w] & row[w];
    if (w == last_word && last_covers) bits &= ~last_bit;
    for (; bits != 0; bits &= bits - 1) {
      const int i = 64 * w + __builtin_ctzll(bits);
      if (holds(planes_[i])) return i;
    }
  }
  return -1;
}

bool DepthPyramidPlanner::pointInPyramids(double x, double y, double z) const {
  return firstCoveringPyramid(x, y, z, [&](const PyramidPlanes& P) { return pointInside(P, x, y, z); }) >= 0;
}

bool DepthPyramidPlanner::sectionInPyramids(const Quintics& q, double ta, double tb, bool may_build) {
  SectionHull hull;
  sectionHull(q, ta, tb, hull);
  const int deep = hull.b[2][0] > hull.b[2][5] ? 0 : 5;
  const int n = static_cast<int>(pyramids_.size());
  const int hit = firstCoveringPyramid(hull.b[0][deep], hull.b[1][deep], hull.b[2][deep],
                                       [&hull](const PyramidPlanes& P) { return sectionInside(hull, P); });
  if (hit >= 0) {
    last_hit_ = hit;
    return true;
  }
  if (!may_build || n >= params_.max_pyramids) return false;
  const Eigen::Vector3d deepest(hull.b[0][deep], hull.b[1][deep], hull.b[2][deep]);
  // A pyramid grown from a seed that an existing pyramid already holds would cover much the same
  // free space the section just failed to fit in: skip the (image-scanning) build.
  // (Tested on the seed's projection, without the radius margin, so seeds near a face count.)
  for (const DepthPyramid& pyr : pyramids_) {
    bool holds = deepest.z() <= pyr.base_depth_m;
    for (int i = 0; i < 4 && holds; ++i) holds = pyr.normals[i].dot(deepest) >= 0;
    if (holds) return false;
  }
  DepthPyramid fresh;
  if (!buildPyramid(deepest, fresh)) return false;
  pyramids_.push_back(fresh);
  planes_.push_back(pyramidPlanes(fresh.normals, params_.vehicle_radius_m, fresh.base_depth_m));
  const std::uint64_t bit = std::uint64_t{1} << (n % 64);
  for (int c = fresh.u_min / stride_; c <= fresh.u_max / stride_; ++c)
    column_mask_[static_cast<std::size_t>(c) * mask_words_ + n / 64] |= bit;
  for (int r = fresh.v_min / stride_; r <= fresh.v_max / stride_; ++r)
    row_mask_[static_cast<std::size_t>(r) * mask_words_ + n / 64] |= bit;
  if (!sectionInside(hull, planes_.back())) return false;
  last_hit_ = n;
  return true;
}

bool DepthPyramidPlanner::endPointProvable(double x, double y, double z) const {
  // The end point lies in the global near field, in a pyramid (whose bases are at most its
  // pixel's depth minus the radius deep) or in the local near field, as the section holding it
  // must; a point that fails the local near field's plane or tile test fails every section
  // through it (the tests are 1-Lipschitz: NearFieldTiles::pointClear). The margin leaves the
  // verdict of a point on a bound to the full check.
  constexpr double kMarginM = 1e-9;
  if (z <= near_field_depth_m_) return true;
  int cu, cv;
  if (cellOf(x, y, z, cu, cv) && z <= depth_[static_cast<std::size_t>(cv) * grid_w_ + cu] - params_.vehicle_radius_m)
    return true;
  if (!params_.local_near_field || !(near_field_depth_m_ < params_.near_field_max_depth_m)) return false;
  if (!pointInside(local_fov_planes_, x, y, z, kMarginM)) return false;
  return near_tiles_.pointClear(Eigen::Vector3d(x, y, z), params_.vehicle_radius_m - kMarginM);
}

bool DepthPyramidPlanner::checkCollision(const MinJerkPrimitive& p) {
  if (depth_.empty() || !std::isfinite(near_field_depth_m_)) return false;
  Quintics q;
  quintics(p, q);
  const double T = q.duration;
  if (!endPointProvable(evalQuintic(q.c[0], T), evalQuintic(q.c[1], T), evalQuintic(q.c[2], T))) return false;
  // Split where the depth changes direction, so each section's deepest point is an end point.
  double splits[4];
  const int n = depthTurningPoints(q.c[2], T, splits);
  double t_prev = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t_next = i < n ? splits[i] : T;
    if (t_next > t_prev && !sectionFree(q, t_prev, t_next)) return false;
    t_prev = t_next;
  }
  return true;
}

MinJerkPrimitive DepthPyramidPlanner::brakingTrajectory(const PlannerStartState& s, const Eigen::Vector3d& g) const {
  MinJerkPrimitive p;
  const Eigen::Vector3d v = finite(s.velocity_mps) ? s.velocity_mps : Eigen::Vector3d::Zero();
  const Eigen::Vector3d a = finite(s.acceleration_mps2) ? s.acceleration_mps2 : Eigen::Vector3d::Zero();
  const Eigen::Vector3d pos = finite(s.position_m) ? s.position_m : Eigen::Vector3d::Zero();
  p.reset(pos, v, a, finite(g) ? g : Eigen::Vector3d(0, 0, 0));
  p.setGoalVelocity(Eigen::Vector3d::Zero());
  p.setGoalAcceleration(Eigen::Vector3d::Zero());
  p.generate(std::max(params_.min_brake_duration_s, v.norm() / params_.brake_deceleration_mps2));
  return p;
}

PlanResult DepthPyramidPlanner::plan(const DepthImageView& depth, const PinholeIntrinsics& k,
                                     const PlannerStartState& start, const Eigen::Vector3d& gravity,
                                     const Eigen::Vector3d& goal, std::uint64_t seed, const CandidateCost* cost,
                                     const std::function<bool()>& stop) {
  PlanResult result;
  recorded_.clear();
  std::string why = prepareFrame(depth, k);
  result.stats.valid_pixels = valid_pixels_;
  if (why.empty() && !(finite(start.position_m) && finite(start.velocity_mps) && finite(start.acceleration_mps2)))
    why = "start state is not finite";
  if (why.empty() && !finite(goal)) why = "goal is not finite";
  if (why.empty() && !finite(gravity)) why = "gravity is not finite";
  if (!why.empty()) {
    result.trajectory = brakingTrajectory(start, gravity);
    result.fallback_reason = why;
    return result;
  }
  const ProgressRateCost default_cost(goal);
  const CandidateCost& J = cost ? *cost : default_cost;
  Random rng(seed);
  // Uniform draws straight from the engine's top 53 bits: Random::uniform goes through
  // generate_canonical, which costs several times more, and every candidate takes four draws.
  std::mt19937_64& engine = rng.engine();
  auto uniform = [&engine](double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(engine() >> 11) * 0x1.0p-53); };
  const double inv_fx = 1.0 / k.fx_px, inv_fy = 1.0 / k.fy_px;

  const double f = params_.central_fraction;
  const double u_lo = 0.5 * (1 - f) * k.width_px - 0.5, u_hi = 0.5 * (1 + f) * k.width_px - 0.5;
  const double v_lo = 0.5 * (1 - f) * k.height_px - 0.5, v_hi = 0.5 * (1 + f) * k.height_px - 0.5;
  bool goal_reachable = (goal - start.position_m).norm() < params_.goal_reach_distance_m;
  if (!goal_reachable && goal.z() > 0 && goal.z() <= params_.max_end_depth_m) {
    const double gu = k.fx_px * goal.x() / goal.z() + k.cx_px, gv = k.fy_px * goal.y() / goal.z() + k.cy_px;
    goal_reachable = gu >= -0.5 && gu < k.width_px - 0.5 && gv >= -0.5 && gv < k.height_px - 0.5;
  }
  const double goal_fraction = goal_reachable ? params_.goal_sample_fraction : 0.0;
  // A start faster than the bound (a gust, a lowered waypoint speed) must still find plans that
  // slow down.
  const double speed_bound =
      params_.max_speed_mps > 0 ? std::max(params_.max_speed_mps, 1.001 * start.velocity_mps.norm()) : 0.0;
  const double speed_reference = params_.max_speed_mps > 0 ? params_.max_speed_mps : params_.max_speed_per_axis_mps;
  const bool adaptive = params_.adaptive_sampling && speed_reference > 0;

  MinJerkPrimitive candidate;
  double best_cost = std::numeric_limits<double>::infinity();
  bool found = false;
  PlanStatistics& st = result.stats;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (int n = 0; n < params_.max_candidates; ++n) {
    if (stop && n % params_.stop_check_interval == 0 && stop()) break;
    ++st.candidates;
    Eigen::Vector3d end;
    double T = 0;
    if (goal_fraction > 0 && uniform(0.0, 1.0) < goal_fraction) {
      end = goal + rng.gaussian3(params_.goal_sample_stddev_m);
    } else {
      const double u = uniform(u_lo, u_hi), v = uniform(v_lo, v_hi);
      if (adaptive) {
        T = uniform(params_.min_duration_s, params_.max_duration_s);
        const Eigen::Vector3d ray((u - k.cx_px) * inv_fx, (v - k.cy_px) * inv_fy, 1.0);
        const double range = std::max(params_.min_end_range_m,
                                      uniform(params_.min_speed_fraction, params_.max_speed_fraction) * speed_reference * T);
        double d = range / ray.norm();
        // No deeper than the image shows free at that pixel (the end must fit in a pyramid).
        int cu, cv;
        if (cellOf(ray.x(), ray.y(), 1.0, cu, cv)) {
          const double free_d = depth_[static_cast<std::size_t>(cv) * grid_w_ + cu] - params_.vehicle_radius_m - 0.05;
          if (d > free_d) d = std::max(free_d, params_.min_end_range_m / ray.norm());
        }
        end = ray * d;
      } else {
        const double d = uniform(params_.min_end_depth_m, params_.max_end_depth_m);
        end = Eigen::Vector3d((u - k.cx_px) * d * inv_fx, (v - k.cy_px) * d * inv_fy, d);
      }
    }
    if (!(T > 0)) T = uniform(params_.min_duration_s, params_.max_duration_s);
    const bool record = static_cast<int>(recorded_.size()) < params_.recorded_candidates;
    const double c = J.evaluate(start.position_m, end, T);
    if (params_.prune_by_cost && !(c < best_cost)) {
      ++st.rejected_cost;
      if (record) recorded_.push_back({end, T, 0});
      continue;
    }
    candidate.reset(start.position_m, start.velocity_mps, start.acceleration_mps2, gravity);
    candidate.setGoalPosition(end);
    candidate.setGoalVelocity(zero);
    candidate.setGoalAcceleration(zero);
    candidate.generate(T);
    if ((params_.max_speed_per_axis_mps > 0 && !candidate.velocityWithin(params_.max_speed_per_axis_mps)) ||
        (speed_bound > 0 && !candidate.speedWithin(speed_bound))) {
      ++st.rejected_speed;
      if (record) recorded_.push_back({end, T, 1});
      continue;
    }
    if (candidate.checkInputFeasibility(params_.limits) != InputFeasibility::Feasible) {
      ++st.rejected_input;
      if (record) recorded_.push_back({end, T, 1});
      continue;
    }
    ++st.collision_checked;
    if (!checkCollision(candidate)) {
      ++st.rejected_collision;
      if (record) recorded_.push_back({end, T, 2});
      continue;
    }
    if (record) recorded_.push_back({end, T, 3});
    ++st.collision_free;
    if (!(c < best_cost)) continue;
    ++st.improved;
    best_cost = c;
    result.trajectory = candidate;
    found = true;
  }
  st.pyramids = static_cast<int>(pyramids_.size());
  if (found) {
    result.fallback = false;
    result.cost = best_cost;
  } else {
    result.trajectory = brakingTrajectory(start, gravity);
    std::ostringstream s;
    s << "no collision-free candidate among " << st.candidates << " (" << st.rejected_speed << " over the speed bound, "
      << st.rejected_input << " not input-feasible, " << st.rejected_collision << " in collision)";
    result.fallback_reason = s.str();
  }
  return result;
}

PolynomialSegment transformedSegment(const MinJerkPrimitive& p, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  PolynomialSegment seg;
  seg.duration_s = p.duration();
  double c[3][6];
  for (int axis = 0; axis < 3; ++axis) p.positionCoefficients(axis, c[axis]);
  for (int row = 0; row < 3; ++row) {
    seg.position_coefficients[row].assign(6, 0.0);
    for (int k = 0; k < 6; ++k)
      seg.position_coefficients[row][k] = R(row, 0) * c[0][k] + R(row, 1) * c[1][k] + R(row, 2) * c[2][k];
    seg.position_coefficients[row][0] += t[row];
  }
  return seg;
}

}  // namespace agri_fly
