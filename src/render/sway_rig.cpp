#include "agri_fly/render/sway_rig.h"

#include <algorithm>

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
      f.reach_m = part.flutter_reach_m;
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

}  // namespace agri_fly
