#include "agri_fly/render/visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "agri_fly/render/camera_model.h"
#include "agri_fly/render/osmesa_renderer.h"

namespace agri_fly {

namespace {
struct Accumulator {
  int count = 0;
  int min_u = std::numeric_limits<int>::max(), min_v = std::numeric_limits<int>::max(), max_u = -1, max_v = -1;
  double depth_sum = 0.0;
  int depth_count = 0;
  void add(int u, int v, float depth) {
    ++count;
    min_u = std::min(min_u, u);
    min_v = std::min(min_v, v);
    max_u = std::max(max_u, u);
    max_v = std::max(max_v, v);
    if (std::isfinite(depth)) {
      depth_sum += depth;
      ++depth_count;
    }
  }
};

std::unordered_map<PartId, Accumulator> accumulate(const RenderedFrame& f) {
  std::unordered_map<PartId, Accumulator> out;
  PartId last_id = kNoPart;
  Accumulator* last = nullptr;  // parts come in runs along a row: one lookup per run
  for (int v = 0; v < f.height_px; ++v) {
    for (int u = 0; u < f.width_px; ++u) {
      const std::size_t i = f.index(u, v);
      const PartId id = f.instance[i];
      if (id == kNoPart) continue;
      if (id != last_id) {
        last_id = id;
        last = &out[id];  // unordered_map references survive rehashing
      }
      last->add(u, v, f.depth_m.empty() ? std::numeric_limits<float>::quiet_NaN() : f.depth_m[i]);
    }
  }
  return out;
}
}  // namespace

std::vector<PartVisibility> measureVisibility(const RenderedFrame& full, const RenderedFrame& isolated) {
  if (full.width_px != isolated.width_px || full.height_px != isolated.height_px) {
    throw std::invalid_argument("visibility: full and isolated renders differ in size");
  }
  const std::size_t n = static_cast<std::size_t>(full.width_px) * full.height_px;
  if (full.instance.size() != n || isolated.instance.size() != n) {
    throw std::invalid_argument("visibility: both renders need an instance image");
  }
  const auto seen = accumulate(full);
  const auto alone = accumulate(isolated);
  std::vector<PartVisibility> out;
  out.reserve(alone.size());
  for (const auto& kv : alone) {
    PartVisibility p;
    p.part_id = kv.first;
    p.unoccluded_px = kv.second.count;
    auto it = seen.find(kv.first);
    const Accumulator& box = (it != seen.end()) ? it->second : kv.second;
    p.visible_px = (it != seen.end()) ? it->second.count : 0;
    // Rasterisation of the same triangles is identical in both passes, so visible <= unoccluded; the
    // clamp only guards against a caller passing mismatched frames.
    p.visible_fraction = std::min(1.0, static_cast<double>(p.visible_px) / p.unoccluded_px);
    p.bbox_min_u = box.min_u;
    p.bbox_min_v = box.min_v;
    p.bbox_max_u = box.max_u;
    p.bbox_max_v = box.max_v;
    p.mean_depth_m = box.depth_count > 0 ? box.depth_sum / box.depth_count : std::numeric_limits<double>::quiet_NaN();
    out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [](const PartVisibility& a, const PartVisibility& b) { return a.part_id < b.part_id; });
  return out;
}

namespace {
// Depth validity must not hide parts: measure depth over the whole view distance.
PinholeCameraParams wideDepth(const PinholeCameraParams& camera) {
  PinholeCameraParams wide = camera;
  wide.near_m = camera.clip_near_m;
  wide.far_m = camera.view_distance_m;
  return wide;
}

RenderRequest instancePass(std::uint32_t type_mask) {
  RenderRequest r;
  r.rgb = false;
  r.full_detail = true;  // labels come from the geometry the scene's ray caster sees
  r.part_type_mask = type_mask;
  return r;
}
}  // namespace

std::vector<PartVisibility> computeVisibility(OsmesaRenderer* renderer, const PinholeCameraParams& camera,
                                              const Eigen::Isometry3d& world_T_optical, std::uint32_t target_type_mask) {
  const RenderedFrame full = renderer->render(wideDepth(camera), world_T_optical, instancePass(0xFFFFFFFFu));
  return computeVisibility(renderer, camera, world_T_optical, target_type_mask, full);
}

std::vector<PartVisibility> computeVisibility(OsmesaRenderer* renderer, const PinholeCameraParams& camera,
                                              const Eigen::Isometry3d& world_T_optical, std::uint32_t target_type_mask,
                                              const RenderedFrame& full) {
  if (full.width_px != camera.width_px || full.height_px != camera.height_px) {
    throw std::invalid_argument("visibility: the given frame is not of camera '" + camera.name + "'");
  }
  return measureVisibility(full, renderer->render(wideDepth(camera), world_T_optical, instancePass(target_type_mask)));
}

}  // namespace agri_fly
