#pragma once
// Pairs the state estimate and the gyro sample of one control tick by their stamp, whatever
// order they arrive in: the lockstep simulator waits for the command answering exactly that stamp.
#include <Eigen/Core>
#include <cstdint>
#include <map>

#include "agri_fly/common/rigid_body_state.h"

namespace agri_fly {

/// What a new input did.
enum class ControlInputStatus {
  kPending,  ///< buffered; the other half of its stamp has not arrived yet
  kReady,    ///< completed a stamp: the matched input is returned, older buffers are dropped
  kRepeat,   ///< the stamp was already answered (the simulator re-sent it): answer it again
  kStale,    ///< older than the last answered stamp: useless, ignored
};

struct MatchedControlInput {
  std::uint64_t stamp_ns = 0;
  RigidBodyState state;  ///< the estimate, with angular_velocity_radps replaced by the gyro
};

class ControlInputMatcher {
 public:
  /// State estimate (pose, velocity) stamped stamp_ns [ns]. On kReady, *matched is filled.
  ControlInputStatus addState(std::uint64_t stamp_ns, const RigidBodyState& state, MatchedControlInput* matched);
  /// Gyro body rates [rad/s] stamped stamp_ns [ns]. On kReady, *matched is filled.
  ControlInputStatus addGyro(std::uint64_t stamp_ns, const Eigen::Vector3d& gyro_radps, MatchedControlInput* matched);

  /// Entries waiting for their other half.
  std::size_t buffered() const { return states_.size() + gyros_.size(); }
  bool hasAnswered() const { return has_answered_; }
  std::uint64_t lastAnsweredStamp_ns() const { return last_answered_ns_; }

 private:
  ControlInputStatus classify(std::uint64_t stamp_ns) const;
  ControlInputStatus tryMatch(std::uint64_t stamp_ns, MatchedControlInput* matched);

  std::map<std::uint64_t, RigidBodyState> states_;
  std::map<std::uint64_t, Eigen::Vector3d> gyros_;
  std::uint64_t last_answered_ns_ = 0;
  bool has_answered_ = false;
};

}  // namespace agri_fly
