#pragma once
// Which parts (usually fruits) a camera sees and how much of each: the visible pixel count from
// the full instance image, compared with the projected area the part would have with every other
// part type removed (e.g. leaves, branches, trunks).
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "agri_fly/common/part.h"

namespace agri_fly {

class OsmesaRenderer;
struct PinholeCameraParams;
struct RenderedFrame;

struct PartVisibility {
  PartId part_id = kNoPart;
  int visible_px = 0;            ///< pixels showing the part in the full render
  int unoccluded_px = 0;         ///< pixels it covers when only the target part types are drawn
  double visible_fraction = 0.0; ///< visible_px / unoccluded_px, in [0, 1]
  /// Bounding box of the visible pixels (inclusive pixel indices); of the unoccluded pixels if none is visible.
  int bbox_min_u = 0, bbox_min_v = 0, bbox_max_u = -1, bbox_max_v = -1;
  double mean_depth_m = 0.0;     ///< mean optical-axis depth of the visible (else unoccluded) pixels [m]
};

/// Counts per part id in `full` (what the camera sees) and `isolated` (a render drawing only the
/// target types, same camera and pose); returns one entry per part present in `isolated`, sorted by id.
/// Both frames need instance and depth images of the same size.
std::vector<PartVisibility> measureVisibility(const RenderedFrame& full, const RenderedFrame& isolated);

/// Renders the two passes (everything; only `target_type_mask`, e.g. RenderRequest::maskOf(kFruit))
/// and measures. Depth beyond the camera's far_m does not limit visibility: the instance image
/// is used, which sees up to view_distance_m.
std::vector<PartVisibility> computeVisibility(OsmesaRenderer* renderer, const PinholeCameraParams& camera,
                                              const Eigen::Isometry3d& world_T_optical, std::uint32_t target_type_mask);

/// The same from a frame already rendered: `full` must be this camera's full-detail render
/// (RenderRequest::full_detail, every part type) at `world_T_optical`, with an instance image;
/// only the isolated pass is rendered. Visible pixel counts and boxes equal computeVisibility's
/// (the rasterisation is the same); mean depths use `full`'s depth where it is valid (NaN outside
/// the camera's [near_m, far_m]), falling back to the isolated pass's. Throws
/// std::invalid_argument if `full` does not match the camera.
std::vector<PartVisibility> computeVisibility(OsmesaRenderer* renderer, const PinholeCameraParams& camera,
                                              const Eigen::Isometry3d& world_T_optical, std::uint32_t target_type_mask,
                                              const RenderedFrame& full);

}  // namespace agri_fly
