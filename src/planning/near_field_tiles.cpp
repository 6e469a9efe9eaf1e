#include "agri_fly/planning/near_field_tiles.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "depth_minimum.h"

namespace agri_fly {

void NearFieldTiles::clear() {
  tiles_.clear();
  groups_.clear();
  group_begin_.clear();
}

void NearFieldTiles::build(const float* depth_grid, int grid_w, int grid_h, int stride_px, const PinholeIntrinsics& k,
                           double reach_m) {
  clear();
  const int cells_u = (grid_w + kTilesU - 1) / kTilesU, cells_v = (grid_h + kTilesV - 1) / kTilesV;
  const int tiles_u = (grid_w + cells_u - 1) / cells_u, tiles_v = (grid_h + cells_v - 1) / cells_v;
  auto ray = [&k](double u, double v) { return Eigen::Vector3d((u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px, 1.0); };
  std::vector<double> half_angles;  // of the tiles, for their group's cone
  for (int gv = 0; gv * kGroup < tiles_v; ++gv)
    for (int gu = 0; gu * kGroup < tiles_u; ++gu) {
      const int first = static_cast<int>(tiles_.size());
      for (int tv = gv * kGroup; tv < std::min(tiles_v, (gv + 1) * kGroup); ++tv)
        for (int tu = gu * kGroup; tu < std::min(tiles_u, (gu + 1) * kGroup); ++tu) {
          const int c0 = tu * cells_u, c1 = std::min(grid_w, c0 + cells_u) - 1;
          const int r0 = tv * cells_v, r1 = std::min(grid_h, r0 + cells_v) - 1;
          float dmin = std::numeric_limits<float>::infinity();
          for (int r = r0; r <= r1; ++r) {
            const float* row = depth_grid + static_cast<std::size_t>(r) * grid_w;
            dmin = std::min(dmin, planning_detail::depthMinimum(row + c0, row + c1 + 1));
          }
          if (!(dmin < reach_m)) continue;
          // Pixel edges of the tile.
          const double u0 = c0 * stride_px - 0.5, u1 = std::min((c1 + 1) * stride_px, k.width_px) - 0.5;
          const double v0 = r0 * stride_px - 0.5, v1 = std::min((r1 + 1) * stride_px, k.height_px) - 0.5;
          Region t;
          t.axis = ray(0.5 * (u0 + u1), 0.5 * (v0 + v1)).normalized();
          double cos_half = 1.0;
          for (const Eigen::Vector3d& corner : {ray(u0, v0), ray(u1, v0), ray(u0, v1), ray(u1, v1)})
            cos_half = std::min(cos_half, t.axis.dot(corner.normalized()));
          // The pyramid of the tile lies inside this circular cone; a hair wider for rounding.
          const double half = std::acos(std::clamp(cos_half, -1.0, 1.0)) + 1e-6;
          t.cos_half_angle = std::cos(half);
          t.sin_half_angle = std::sin(half);
          t.depth_m = dmin;
          // The shortest ray (z = 1) through the tile meets the principal point's nearest tile pixel.
          t.range_m = dmin * ray(std::clamp(k.cx_px, u0, u1), std::clamp(k.cy_px, v0, v1)).norm();
          tiles_.push_back(t);
          half_angles.push_back(half);
        }
      const int last = static_cast<int>(tiles_.size());
      if (last == first) continue;
      // The group's cone holds each tile's (angle to the tile's axis plus its half-angle), and
      // its depth and range are the least of its tiles': a ball clear of it is clear of them.
      Region g;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int i = first; i < last; ++i) sum += tiles_[i].axis;
      g.axis = sum.normalized();
      double half = 0;
      g.depth_m = g.range_m = std::numeric_limits<double>::infinity();
      for (int i = first; i < last; ++i) {
        half = std::max(half, std::acos(std::clamp(g.axis.dot(tiles_[i].axis), -1.0, 1.0)) + half_angles[i]);
        g.depth_m = std::min(g.depth_m, tiles_[i].depth_m);
        g.range_m = std::min(g.range_m, tiles_[i].range_m);
      }
      half += 1e-6;
      g.cos_half_angle = std::cos(half);
      g.sin_half_angle = std::sin(half);
      groups_.push_back(g);
      group_begin_.push_back(first);
    }
  group_begin_.push_back(static_cast<int>(tiles_.size()));
}

NearFieldTiles::Ball::Ball(const Eigen::Vector3d& centre_m, double radius)
    : centre(centre_m), centre_norm(centre_m.norm()), radius_m(radius) {
  direction = centre_norm > 0 ? Eigen::Vector3d(centre / centre_norm) : Eigen::Vector3d::Zero();
}

bool NearFieldTiles::ballClearOf(const Region& t, const Ball& ball) {
  const Eigen::Vector3d& c = ball.centre;
  const double c_norm = ball.centre_norm, need = ball.radius_m;
  // Lower bounds on the distance from c to any observed point of the region (or behind it).
  if (t.depth_m - c.z() >= need) return true;
  // The region's points are all in the cone (axis, half-angle) at range >= R: with theta =
  // angle(c, axis) - half-angle (clamped at 0), the nearest such point is at range R on the cone's
  // surface (sqrt(R^2 + |c|^2 - 2 R |c| cos theta)) unless the foot of the perpendicular from c
  // lies beyond R (then |c| sin theta).
  // Hot (millions of calls a frame): the square root of sin(a) only outside the cone, and the
  // distance compared squared.
  const double R = t.range_m;
  if (!(c_norm > 0)) return R >= need;
  const double cos_a = std::clamp(t.axis.dot(ball.direction), -1.0, 1.0);
  double cos_d = 1.0, sin_d = 0.0;
  if (cos_a < t.cos_half_angle) {  // c outside the cone: theta = a - half > 0
    const double sin_a = std::sqrt(1.0 - cos_a * cos_a);
    cos_d = cos_a * t.cos_half_angle + sin_a * t.sin_half_angle;  // cos(a - half)
    sin_d = sin_a * t.cos_half_angle - cos_a * t.sin_half_angle;  // sin(a - half)
    if (sin_d < 0) {  // rounding at the cone's surface
      cos_d = 1.0;
      sin_d = 0.0;
    }
  }
  if (R >= c_norm * cos_d) return R * R + c_norm * c_norm - 2 * R * c_norm * cos_d >= need * need;
  return c_norm * sin_d >= need;
}

namespace {

// De Casteljau at t = 1/2, per axis.
void splitHalves(const double (&b)[3][6], double (&left)[3][6], double (&right)[3][6]) {
  for (int axis = 0; axis < 3; ++axis) {
    double w[6];
    std::copy(b[axis], b[axis] + 6, w);
    for (int r = 0; r < 6; ++r) {
      left[axis][r] = w[0];
      right[axis][5 - r] = w[5 - r];
      for (int k = 0; k < 5 - r; ++k) w[k] = 0.5 * (w[k] + w[k + 1]);
    }
  }
}

}  // namespace

NearFieldTiles::Ball NearFieldTiles::hullBall(const double (&b)[3][6], double radius_m) {
  // A ball around the control points holds the hull, hence the curve.
  Eigen::Vector3d lo(b[0][0], b[1][0], b[2][0]), hi = lo;
  for (int k = 1; k < 6; ++k) {
    const Eigen::Vector3d p(b[0][k], b[1][k], b[2][k]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  double rho2 = 0;  // one square root for the six distances (sqrt is monotone)
  for (int k = 0; k < 6; ++k)
    rho2 = std::max(rho2, (Eigen::Vector3d(b[0][k], b[1][k], b[2][k]) - centre).squaredNorm());
  return Ball(centre, std::sqrt(rho2) + radius_m);
}

int NearFieldTiles::reachedTiles(const Ball& ball, int* out, int limit) const {
  int n = 0;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const int first = group_begin_[g], last = group_begin_[g + 1];
    if (last - first > 1 && ballClearOf(groups_[g], ball)) continue;
    for (int i = first; i < last; ++i)
      if (!ballClearOf(tiles_[i], ball)) {
        out[n++] = i;
        if (n == limit) return n;
      }
  }
  return n;
}

bool NearFieldTiles::sectionClear(const double (&b)[3][6], double radius_m, int max_subdivisions) const {
  if (tiles_.empty()) return true;
  int failing[kTilesU * kTilesV];
  // Both bounds are 1-Lipschitz in the centre: a point of the curve that fails them fails every
  // ball that holds it, down to the last subdivision. The deep end is where sections fail.
  const int deep = b[2][0] > b[2][5] ? 0 : 5;
  if (!pointClear(Eigen::Vector3d(b[0][deep], b[1][deep], b[2][deep]), radius_m)) return false;
  const int n_fail = reachedTiles(hullBall(b, radius_m), failing, kTilesU * kTilesV);
  return halvesClear(b, radius_m, failing, n_fail, max_subdivisions, deep == 5);
}

bool NearFieldTiles::pointClear(const Eigen::Vector3d& p, double radius_m) const {
  if (tiles_.empty()) return true;
  int failing[1];
  return reachedTiles(Ball(p, radius_m), failing, 1) == 0;
}

bool NearFieldTiles::clearOfTiles(const double (&b)[3][6], double radius_m, const int* tiles, int count, int depth,
                                  bool deep_right) const {
  const Ball ball = hullBall(b, radius_m);
  int failing[kTilesU * kTilesV];
  int n_fail = 0;
  for (int i = 0; i < count; ++i)
    if (!ballClearOf(tiles_[tiles[i]], ball)) {
      if (depth == 0) return false;  // no subdivision left to clear it
      failing[n_fail++] = tiles[i];
    }
  return halvesClear(b, radius_m, failing, n_fail, depth, deep_right);
}

bool NearFieldTiles::halvesClear(const double (&b)[3][6], double radius_m, const int* failing, int count, int depth,
                                 bool deep_right) const {
  if (count == 0) return true;
  if (depth == 0) return false;
  double left[3][6], right[3][6];
  splitHalves(b, left, right);
  // The midpoint is a curve point: one that fails a tile fails every ball holding it (as the
  // deep end in sectionClear), so the halves need not be tried.
  const Ball mid(Eigen::Vector3d(left[0][5], left[1][5], left[2][5]), radius_m);
  for (int i = 0; i < count; ++i)
    if (!ballClearOf(tiles_[failing[i]], mid)) return false;
  // The half nearer the deep end first: that is where sections fail.
  const auto& first = deep_right ? right : left;
  const auto& second = deep_right ? left : right;
  return clearOfTiles(first, radius_m, failing, count, depth - 1, deep_right) &&
         clearOfTiles(second, radius_m, failing, count, depth - 1, deep_right);
}

}  // namespace agri_fly
