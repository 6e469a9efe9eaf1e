#pragma once
// The local near field of DepthPyramidPlanner: distance bounds between a trajectory section and
// the observed points of a depth image, by image tile. Every observed point of a tile lies in a
// circular cone around the tile's centre ray, at depth >= the tile's nearest depth and at range >=
// the tile's nearest range; a section whose bounding ball keeps the vehicle radius from that
// region of every tile cannot touch anything the image shows. Tiles are grouped (4 x 4) under
// cones that hold all of theirs, so a ball far from a group skips its tiles in one test.
// Everything is in the camera optical frame [m] (x right, y down, z forward).
#include <Eigen/Core>
#include <vector>

#include "agri_fly/common/pinhole_intrinsics.h"

namespace agri_fly {

class NearFieldTiles {
 public:
  static constexpr int kTilesU = 16;  ///< tiles across the image
  static constexpr int kTilesV = 12;  ///< tiles down the image
  static constexpr int kGroup = 4;    ///< tiles per group side

  /// Rebuilds the tiles from a grid of block minima: `depth_grid` holds grid_w x grid_h cells
  /// (row-major), cell (c, r) the nearest depth [m] of the stride_px x stride_px pixel block at
  /// (c stride, r stride) of an image with intrinsics k. Only tiles with a point nearer than
  /// reach_m are kept: a ball within reach_m of the camera cannot touch the others.
  void build(const float* depth_grid, int grid_w, int grid_h, int stride_px, const PinholeIntrinsics& k,
             double reach_m);
  void clear();
  /// Tiles kept by the last build [count].
  int size() const { return static_cast<int>(tiles_.size()); }

  /// True when every point of the convex hull of the quintic Bernstein control points b[axis][k]
  /// (camera frame [m]) is at least radius_m from every point of every kept tile's region. The
  /// curve is split in halves up to max_subdivisions times (only the tiles a half still fails go
  /// on), so a curve passing near a tile is proven by its own extent, not its hull's.
  bool sectionClear(const double (&b)[3][6], double radius_m, int max_subdivisions) const;

  /// True when the point p (camera frame [m]) is at least radius_m from every kept tile's
  /// region. The bounds are 1-Lipschitz in the centre, so a point that fails fails every
  /// section through it: sectionClear of such a section is false.
  bool pointClear(const Eigen::Vector3d& p, double radius_m) const;

 private:
  /// A region holding observed points: the cone (axis, half-angle) beyond range_m, and z >= depth_m.
  struct Region {
    Eigen::Vector3d axis;  ///< unit
    double cos_half_angle, sin_half_angle;
    double depth_m, range_m;
  };
  struct Ball {
    Ball(const Eigen::Vector3d& centre_m, double radius);
    Eigen::Vector3d centre;     ///< [m]
    double centre_norm;         ///< |centre| [m]
    Eigen::Vector3d direction;  ///< centre / |centre| (zero at the origin)
    double radius_m;
  };
  /// A ball holding the hull of b (hence the curve), grown by radius_m.
  static Ball hullBall(const double (&b)[3][6], double radius_m);
  /// True when the ball misses the region (by the depth bound or the cone bound).
  static bool ballClearOf(const Region& region, const Ball& ball);
  /// Writes the kept tiles the ball may reach into out (group by group), at most limit of them;
  /// returns how many.
  int reachedTiles(const Ball& ball, int* out, int limit) const;
  /// The hull b against the regions of `tiles` (indices into tiles_), halving it up to depth times;
  /// `deep_right`: the deep end is control point 5 (that half is tried first).
  bool clearOfTiles(const double (&b)[3][6], double radius_m, const int* tiles, int count, int depth,
                    bool deep_right) const;
  /// True when no tile failed the hull b (count == 0), or when both halves clear the failing ones.
  bool halvesClear(const double (&b)[3][6], double radius_m, const int* failing, int count, int depth,
                   bool deep_right) const;

  std::vector<Region> tiles_;
  std::vector<Region> groups_;      ///< each holds the regions of its tiles
  std::vector<int> group_begin_;    ///< tiles of group g: group_tiles_[group_begin_[g] .. group_begin_[g + 1])
  std::vector<int> group_tiles_;
};

}  // namespace agri_fly
