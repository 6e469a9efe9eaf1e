#pragma once
// The renderer's view of a canopy in the wind (docs/renderer.md, "Moving parts"): the rig that
// lets the vertex shader rebuild every part's motion from CanopySway's modes, and the per-frame
// upload of the modes' motions. Built with the render and sway modules (agri_fly_render_sway).
#include <vector>

#include "agri_fly/render/osmesa_renderer.h"
#include "agri_fly/sway/canopy_sway.h"

namespace agri_fly {

/// Slot k + 1 carries mode k's composed motion (CanopySway::modeTransformsAt); each part rides its
/// carrier mode's slot (CanopySway::rigOf), each leaf flutters as the sway says, and each slot's
/// pivot is its mode's joint (for culling). Still air (sway.moving() false): an empty rig.
/// Throws std::invalid_argument when a part's motion is not one carrier and one flutter.
PartRigTable swayRig(const CanopySway& sway);

/// A canopy's state for a renderer that draws a few views at each instant, evaluated for what the
/// views can show: a plant's modes are evaluated only when the box of what the renderer draws of it
/// at rest, grown by the largest all-time displacement bound of its parts
/// (CanopySway::maxDisplacementM), meets one of the views' frusta.
/// The other plants keep an earlier state (at first the rest pose), which lies within the same
/// bound, so outside every view: the images are those of the full update (test_sway_render).
class SwayMotionForViews {
 public:
  struct View {
    PinholeCameraParams camera;
    Eigen::Isometry3d world_T_optical = Eigen::Isometry3d::Identity();
  };
  /// `parts` are the ones `sway` was built from (the scene's; parts[i].id == i + 1);
  /// `drawn_bounds_by_plant[p]` holds everything the renderer draws of plant p at rest, at any
  /// level of detail (drawnPlantBounds of render/scene_adapter.h) [m].
  SwayMotionForViews(const CanopySway& sway, const std::vector<Part>& parts,
                     const std::vector<Eigen::AlignedBox3f>& drawn_bounds_by_plant);
  /// Uploads the state at t [s] for the next renders of `views`.
  void apply(double t_s, const std::vector<View>& views, OsmesaRenderer* renderer);
  /// Plants whose modes the last apply evaluated, of the plants with modes.
  std::size_t plantsEvaluated() const { return evaluated_; }
  std::size_t plantsMoving() const { return moving_plants_; }

 private:
  const CanopySway* sway_;
  std::vector<Eigen::AlignedBox3f> plant_box_m_;  ///< by plant id; empty: nothing of it moves
  std::vector<std::uint8_t> in_view_;
  std::vector<Eigen::Isometry3f> transforms_;
  std::size_t evaluated_ = 0, moving_plants_ = 0;
};

/// Uploads the canopy's state at t [s] for the next renders (`scratch` keeps the transforms'
/// storage from frame to frame). Nothing to do in still air.
void setSwayMotion(const CanopySway& sway, double t_s, OsmesaRenderer* renderer,
                   std::vector<Eigen::Isometry3f>* scratch);

}  // namespace agri_fly
