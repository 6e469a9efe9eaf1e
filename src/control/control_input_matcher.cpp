#include "agri_fly/control/control_input_matcher.h"

namespace agri_fly {

ControlInputStatus ControlInputMatcher::classify(std::uint64_t stamp_ns) const {
  if (!has_answered_ || stamp_ns > last_answered_ns_) return ControlInputStatus::kPending;
  return stamp_ns == last_answered_ns_ ? ControlInputStatus::kRepeat : ControlInputStatus::kStale;
}

ControlInputStatus ControlInputMatcher::addState(std::uint64_t stamp_ns, const RigidBodyState& state,
                                                 MatchedControlInput* matched) {
  const ControlInputStatus status = classify(stamp_ns);
  if (status != ControlInputStatus::kPending) return status;
  states_[stamp_ns] = state;
  return tryMatch(stamp_ns, matched);
}

ControlInputStatus ControlInputMatcher::addGyro(std::uint64_t stamp_ns, const Eigen::Vector3d& gyro_radps,
                                                MatchedControlInput* matched) {
  const ControlInputStatus status = classify(stamp_ns);
  if (status != ControlInputStatus::kPending) return status;
  gyros_[stamp_ns] = gyro_radps;
  return tryMatch(stamp_ns, matched);
}

ControlInputStatus ControlInputMatcher::tryMatch(std::uint64_t stamp_ns, MatchedControlInput* matched) {
  const auto state = states_.find(stamp_ns);
  const auto gyro = gyros_.find(stamp_ns);
  if (state == states_.end() || gyro == gyros_.end()) return ControlInputStatus::kPending;
  if (matched) {
    matched->stamp_ns = stamp_ns;
    matched->state = state->second;
    matched->state.angular_velocity_radps = gyro->second;
  }
  // Halves of older stamps can never complete a command that is still wanted.
  states_.erase(states_.begin(), states_.upper_bound(stamp_ns));
  gyros_.erase(gyros_.begin(), gyros_.upper_bound(stamp_ns));
  last_answered_ns_ = stamp_ns;
  has_answered_ = true;
  return ControlInputStatus::kReady;
}

}  // namespace agri_fly
