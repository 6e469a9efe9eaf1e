#pragma once
// The lockstep timing contract (config/timing.yaml): the control tick, the depth-frame rate and
// the latencies every node of a mission must agree on. It is written once; the other files
// either leave these keys out (and the nodes take the contract's values) or are checked against
// it at start-up, so a disagreement is an error naming both files instead of a simulator that
// waits forever for a frame nobody renders.
#include <string>

namespace agri_fly {

class YamlReader;

struct TimingContract {
  double tick_s = 0.002;            ///< control tick: ground truth, commands, frames fall on it [s]
  double depth_rate_hz = 30.0;      ///< the navigation depth camera, and so the planner [Hz]
  std::string depth_camera = "front";  ///< which camera of the renderer's config that is
  double render_latency_s = 0.002;  ///< a frame stamped t is rendered before the tick at t + this [s]
  double plan_latency_s = 0.02;     ///< a plan (or take-off/landing trajectory) for t starts at t + this [s]
  double mission_rate_hz = 10.0;    ///< mission-manager decisions (goals) [Hz]
  double goal_latency_s = 0.05;     ///< a goal stamped t applies to depth frames from t + this [s]
  std::string file = "<built-in timing contract>";  ///< where it was read, for error messages

  /// Empty when usable, else "key: reason".
  std::string validate() const;
  /// A number of the contract by its key in timing.yaml ("plan_latency_s"); std::logic_error for
  /// a key the contract does not have.
  double value(const std::string& key) const;
  /// Throws ConfigError naming `file`: `file_key` and this contract's file and `key` unless
  /// `value` agrees with the contract (to 1e-9 relative).
  void require(const std::string& key, double value, const std::string& file, const std::string& file_key) const;
  /// The contract's `key`, after require() on `reader`'s `file_key` when the file sets it.
  double agreed(const std::string& key, const YamlReader& reader, const std::string& file_key) const;
};

/// Reads timing.yaml (every key required: the file is the contract). Throws ConfigError.
TimingContract loadTimingContract(const YamlReader& reader);
TimingContract loadTimingContractFile(const std::string& path);
/// The contract at `path`, or the package's config/timing.yaml when `path` is empty.
TimingContract loadTimingContractOrDefault(const std::string& path);

}  // namespace agri_fly
