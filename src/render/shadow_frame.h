#pragma once
// The sun's orthographic view for the shadow map: where a world point falls in the map and how
// deep it lies along the sun's rays. Private to the render module; no GL.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace agri_fly {
namespace render_shadow {

struct ShadowFrame {
  /// World -> clip of the sun's view: x, y in [-1, 1] over the map, z in [0, 1] from the side
  /// nearest the sun (glClipControl's zero-to-one depth).
  Eigen::Matrix4f clip = Eigen::Matrix4f::Identity();
  /// World -> (s, t, depth) in [0, 1]: the map's texture coordinates and the depth to compare.
  Eigen::Matrix4f lookup = Eigen::Matrix4f::Identity();
  /// The larger side of a texel, across the sun's rays [m].
  float texel_m = 0.0f;
};

/// The view along `towards_sun` (world frame, normalised here) whose square holds the shadow of
/// everything in `casters` (a point is shadowed only by what lies on its ray to the sun, so the
/// casters' own extent across the rays is all the map needs) and whose depth range reaches from
/// the casters' sunward side to `lowest_receiver_z_m` below them, on a size_px x size_px map with
/// a border of two texels. `casters` must not be empty.
ShadowFrame fitShadowFrame(const Eigen::Vector3f& towards_sun, const Eigen::AlignedBox3f& casters,
                           float lowest_receiver_z_m, int size_px);

}  // namespace render_shadow
}  // namespace agri_fly
