#pragma once
// The renderer's view of a canopy in the wind (docs/renderer.md, "Moving parts"): the rig that
// lets the vertex shader rebuild every part's motion from CanopySway's modes, and the per-frame
// upload of the modes' motions. Built with the render and sway modules (agri_fly_render_sway).
#include <vector>

#include "agri_fly/render/osmesa_renderer.h"
#include "agri_fly/sway/canopy_sway.h"

namespace agri_fly {

/// Slot k + 1 carries mode k's composed motion (CanopySway::modeTransformsAt); each part rides its
/// carrier mode's slot (CanopySway::rigOf), and each leaf flutters as the sway says, with its reach
/// (the renderer's culling bound of the flutter). Still air (sway.moving() false): an empty rig.
/// Throws std::invalid_argument when a part's motion is not one carrier and one flutter.
PartRigTable swayRig(const CanopySway& sway);

/// Uploads the canopy's state at t [s] for the next renders (`scratch` keeps the transforms'
/// storage from frame to frame). Nothing to do in still air.
void setSwayMotion(const CanopySway& sway, double t_s, OsmesaRenderer* renderer,
                   std::vector<Eigen::Isometry3f>* scratch);

}  // namespace agri_fly
