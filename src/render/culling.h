#pragma once
// View-frustum culling of the renderer's chunks and cells, in world coordinates. Private to the
// render module; no GL.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "agri_fly/render/camera_model.h"

namespace agri_fly {
namespace render_cull {

/// Frustum planes in world (n . x + c >= 0 inside): the four sides through the pixel extents, near
/// at clip_near_m, and far at view_distance_m along the optical axis (the GL far clip), so culling
/// never changes a pixel.
std::vector<Eigen::Vector4d> frustumPlanes(const PinholeCameraParams& camera, const Eigen::Isometry3d& world_T_optical);

/// True when `box` lies wholly outside one of `planes` (conservative: a box outside the frustum
/// but not outside any single plane counts as inside).
bool boxOutside(const std::vector<Eigen::Vector4d>& planes, const Eigen::AlignedBox3f& box);

}  // namespace render_cull
}  // namespace agri_fly
