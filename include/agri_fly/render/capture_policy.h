#pragma once
// Which camera the renderer renders at a frame tick, and which frames go to the dataset. The
// lockstep contract needs every camera that feeds a node (the navigation depth camera) rendered at
// each of its frame ticks; on-demand cameras (the chase camera) and dataset cameras between
// captures feed nothing, so they are rendered only while someone watches their images or the
// frame is captured, and skipping them changes no flight. With capture_from_mission, dataset frames
// are taken only while the mission says so (mission/status), decided from stamps alone.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace agri_fly {

/// What the policy needs to know of one served camera.
struct CaptureCamera {
  std::string name;
  bool dataset = false;    ///< its frames go to the dataset (cameras.yaml `dataset: true`)
  bool on_demand = false;  ///< rendered only while watched (the renderer's ~on_demand_cameras)
};

struct CapturePolicyParams {
  bool dataset = false;               ///< a dataset is being written
  bool capture_from_mission = false;  ///< dataset frames only while the mission captures (else every frame)
  /// A frame follows the mission's decision of the last mission tick at least this long before it
  /// [s]: the simulator has passed that tick + its plan latency only after the status of the tick
  /// was sent, so the status is on its way and waiting for it keeps the dataset deterministic.
  double decision_lead_s = 0.1;
};

class CapturePolicy {
 public:
  CapturePolicy(std::vector<CaptureCamera> cameras, const CapturePolicyParams& params);

  /// Records the mission's decision of the tick stamped `stamp_ns` [ns]: whether it captures and
  /// with which cameras; `mission_over`: the mission has landed or aborted (no decision follows).
  void addMissionStatus(std::uint64_t stamp_ns, bool capture, const std::vector<std::string>& cameras,
                        bool mission_over);
  /// The dataset has been closed: no more frames go to it.
  void closeDataset() { dataset_closed_ = true; }
  bool missionOver() const { return mission_over_; }

  /// Whether the decision for a frame stamped `frame_ns` [ns] is known: a decision newer than the
  /// one that governs it has come, or the mission is over. Always true without capture_from_mission.
  bool decisionSettled(std::uint64_t frame_ns) const;
  /// Whether `camera` can capture at all: a dataset camera while the dataset is open.
  bool mayCapture(std::size_t camera) const;
  /// Whether `camera`'s frame stamped `frame_ns` [ns] goes to the dataset: mayCapture, and (with
  /// capture_from_mission) the governing decision, the newest at least decision_lead_s before the
  /// frame, captures with this camera. Call once decisionSettled (or given up on), frames in time order: older decisions
  /// are forgotten.
  bool captures(std::size_t camera, std::uint64_t frame_ns);
  /// Whether to render `camera` at one of its frame ticks; `captured`: captures() said so,
  /// `watched`: something subscribes to one of its image topics.
  bool renders(std::size_t camera, bool captured, bool watched) const;

 private:
  struct Decision {
    bool capture = false;
    std::vector<std::string> cameras;
  };
  std::vector<CaptureCamera> cameras_;
  CapturePolicyParams params_;
  std::uint64_t lead_ns_;
  std::map<std::uint64_t, Decision> decisions_;  // by mission tick stamp [ns]
  bool mission_over_ = false;
  bool dataset_closed_ = false;
};

}  // namespace agri_fly
