#include "agri_fly/render/capture_policy.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

namespace agri_fly {

CapturePolicy::CapturePolicy(std::vector<CaptureCamera> cameras, const CapturePolicyParams& params)
    : cameras_(std::move(cameras)), params_(params) {
  if (!(params_.decision_lead_s >= 0.0)) throw std::invalid_argument("CapturePolicyParams: decision_lead_s: must be >= 0");
  lead_ns_ = static_cast<std::uint64_t>(std::llround(params_.decision_lead_s * 1e9));
}

void CapturePolicy::addMissionStatus(std::uint64_t stamp_ns, bool capture, const std::vector<std::string>& cameras,
                                     bool mission_over) {
  Decision& d = decisions_[stamp_ns];
  d.capture = capture;
  d.cameras = capture ? cameras : std::vector<std::string>();
  mission_over_ = mission_over;
}

bool CapturePolicy::decisionSettled(std::uint64_t frame_ns) const {
  if (!params_.capture_from_mission || mission_over_) return true;
  // The governing decision is the newest at or before frame - lead; the mission decides at least
  // every lead, so one newer than (frame - lead) - lead settles which that is.
  const std::uint64_t decided_ns = frame_ns >= lead_ns_ ? frame_ns - lead_ns_ : 0u;
  return !decisions_.empty() && decisions_.rbegin()->first + lead_ns_ > decided_ns;
}

bool CapturePolicy::mayCapture(std::size_t camera) const {
  return cameras_.at(camera).dataset && params_.dataset && !dataset_closed_;
}

bool CapturePolicy::captures(std::size_t camera, std::uint64_t frame_ns) {
  if (!mayCapture(camera)) return false;
  if (!params_.capture_from_mission) return true;
  const std::uint64_t decided_ns = frame_ns >= lead_ns_ ? frame_ns - lead_ns_ : 0u;
  auto it = decisions_.upper_bound(decided_ns);
  if (it == decisions_.begin()) return false;
  --it;
  decisions_.erase(decisions_.begin(), it);  // older decisions can no longer govern a frame
  const Decision& d = it->second;
  return d.capture && std::find(d.cameras.begin(), d.cameras.end(), cameras_[camera].name) != d.cameras.end();
}

bool CapturePolicy::renders(std::size_t camera, bool captured, bool watched) const {
  if (captured) return true;
  const CaptureCamera& c = cameras_.at(camera);
  const bool idle_dataset_camera = c.dataset && params_.dataset && params_.capture_from_mission;
  if (!idle_dataset_camera && !c.on_demand) return true;  // feeds a node: every frame tick (lockstep)
  return watched;
}

}  // namespace agri_fly
