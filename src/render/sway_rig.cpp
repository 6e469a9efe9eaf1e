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

SwayMotionForViews::SwayMotionForViews(const CanopySway& sway, const std::vector<Part>& parts,
                                       const std::vector<Eigen::AlignedBox3f>& drawn_bounds_by_plant)
    : sway_(&sway) {
  if (!sway.moving()) return;
  std::vector<float> bound_by_plant;  // the largest displacement bound of each plant's parts
  for (const Part& p : parts) {
    const float bound = sway.maxDisplacementM(p.id);
    if (!(bound > 0.0f) || p.plant_id == 0) continue;
    if (bound_by_plant.size() <= p.plant_id) bound_by_plant.resize(p.plant_id + 1, 0.0f);
    bound_by_plant[p.plant_id] = std::max(bound_by_plant[p.plant_id], bound);
  }
  plant_box_m_.resize(bound_by_plant.size());
  for (std::size_t plant = 0; plant < bound_by_plant.size(); ++plant) {
    if (!(bound_by_plant[plant] > 0.0f)) continue;
    // Nothing drawn of a moving plant: an unbounded box, so that it is always evaluated.
    Eigen::AlignedBox3f box(Eigen::Vector3f::Constant(-1e30f), Eigen::Vector3f::Constant(1e30f));
    if (plant < drawn_bounds_by_plant.size() && !drawn_bounds_by_plant[plant].isEmpty()) {
      const Eigen::Vector3f grow = Eigen::Vector3f::Constant(bound_by_plant[plant]);
      box = Eigen::AlignedBox3f(drawn_bounds_by_plant[plant].min() - grow, drawn_bounds_by_plant[plant].max() + grow);
    }
    plant_box_m_[plant] = box;
    ++moving_plants_;
  }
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
