#include "agri_fly/render/sway_rig.h"

#include <algorithm>

#include "culling.h"

namespace agri_fly {

PartRigTable swayRig(const CanopySway& sway) {
  PartRigTable rig;
  if (!sway.moving()) return rig;
  const std::size_t n = sway.partCount();
  rig.slot_by_part_id.assign(n + 1, 0);  // index 0 is kNoPart
  rig.flutter_by_part_id.resize(n + 1);
  for (PartId id = 1; id <= n; ++id) {
    const CanopySway::PartRig part = sway.rigOf(id);
    rig.slot_by_part_id[id] = static_cast<std::uint32_t>(part.carrier_mode + 1);
    if (part.flutters) {
      PartRigTable::Flutter& f = rig.flutter_by_part_id[id];
      f.base_m = part.flutter_base_m;
      f.axis = part.flutter_axis;
      f.amplitude_rad = part.flutter_amplitude_rad;
      f.omega_radps = part.flutter_omega_radps;
      f.phase_rad = part.flutter_phase_rad;
    }
  }
  rig.slot_pivots_m.reserve(sway.modes().size());
  for (const SwayMode& mode : sway.modes()) rig.slot_pivots_m.push_back(mode.joint_m);
  return rig;
}

void setSwayMotion(const CanopySway& sway, double t_s, OsmesaRenderer* renderer,
                   std::vector<Eigen::Isometry3f>* scratch) {
  if (!sway.moving()) return;
  sway.modeTransformsAt(t_s, scratch);
  renderer->setPartMotion(*scratch, t_s);
}

SwayMotionForViews::SwayMotionForViews(const CanopySway& sway, const std::vector<Part>& parts) : sway_(&sway) {
  if (!sway.moving()) return;
  for (const Part& p : parts) {
    const float bound = sway.maxDisplacementM(p.id);
    if (!(bound > 0.0f) || p.plant_id == 0) continue;
    if (plant_box_m_.size() <= p.plant_id) plant_box_m_.resize(p.plant_id + 1);
    // A part's triangles lie within |size| of its position (a leaf's base is its position, the
    // blade reaches out one length; tubes and fruit are centred), and they move by at most `bound`.
    const Eigen::Vector3f reach = Eigen::Vector3f::Constant(p.size_m.norm() + bound);
    plant_box_m_[p.plant_id].extend(p.position_m - reach);
    plant_box_m_[p.plant_id].extend(p.position_m + reach);
  }
  for (const Eigen::AlignedBox3f& box : plant_box_m_) moving_plants_ += !box.isEmpty();
  in_view_.assign(plant_box_m_.size(), 0);
}

void SwayMotionForViews::apply(double t_s, const std::vector<View>& views, OsmesaRenderer* renderer) {
  if (!sway_->moving()) return;
  std::vector<std::vector<Eigen::Vector4d>> frusta;
  for (const View& v : views) frusta.push_back(render_cull::frustumPlanes(v.camera, v.world_T_optical));
  evaluated_ = 0;
  for (std::size_t plant = 0; plant < plant_box_m_.size(); ++plant) {
    const Eigen::AlignedBox3f& box = plant_box_m_[plant];
    bool seen = false;
    for (std::size_t i = 0; i < frusta.size() && !seen && !box.isEmpty(); ++i)
      seen = !render_cull::boxOutside(frusta[i], box);
    in_view_[plant] = seen;
    evaluated_ += seen;
  }
  sway_->modeTransformsAt(t_s, in_view_, &transforms_);
  renderer->setPartMotion(transforms_, t_s);
}

}  // namespace agri_fly
