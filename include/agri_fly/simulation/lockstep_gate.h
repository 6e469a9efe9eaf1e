#pragma once
// Which acknowledgements the simulator must hold before it may publish a tick.
//
// Lockstep rule: for a periodic input (a rendered frame, a planned trajectory...) produced from
// the data of frame tick f, the acknowledgement (source, f) must have arrived before the simulator
// publishes the outputs of tick f + latency. Frame ticks come from TickClock, so the simulator
// knows every due stamp in advance and the flight cannot depend on how fast the machine is.
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "agri_fly/common/tick_clock.h"

namespace agri_fly {

struct LockstepRequirement {
  std::string source;      ///< the LockstepAck.source that satisfies it
  double rate_hz = 30.0;   ///< frame rate of the input
  double latency_s = 0.002;  ///< how long after the frame the answer may arrive (>= one tick)
  double first_frame_s = 0.0;  ///< frames before this time are not waited for
  /// The base tick of the input's schedule (0: the simulator's tick). Cameras and planners run on
  /// the 2 ms control grid, so their 30 Hz frames fall on ticks that carry ground truth.
  double schedule_tick_s = 0.0;
};

struct MissingAck {
  std::string source;
  std::int64_t frame_tick = 0;
};

class LockstepGate {
 public:
  /// start_sources: sources that must each acknowledge something before the first step.
  LockstepGate(const TickClock& clock, std::vector<LockstepRequirement> requirements,
               std::vector<std::string> start_sources);

  /// Records an acknowledgement of the data stamped `frame_tick` from `source`.
  void acknowledge(const std::string& source, std::int64_t frame_tick);
  /// The first acknowledgement still missing before the outputs of `tick` may be published.
  /// Satisfied requirements are retired, so call with non-decreasing ticks.
  std::optional<MissingAck> missingBefore(std::int64_t tick);
  /// The first start source that has not acknowledged anything yet; a start source "x" is
  /// satisfied by an acknowledgement from "x" or from "x/<anything>".
  std::optional<std::string> missingForStart() const;

  /// "" if usable, else the reason.
  static std::string validate(const TickClock& clock, const std::vector<LockstepRequirement>& requirements);

 private:
  struct Tracker {
    LockstepRequirement requirement;
    std::int64_t latency_ticks = 0;
    std::int64_t next_frame = 0;  // index n of the next frame not yet satisfied
    TickClock schedule{0.001};
    std::int64_t ticks_per_schedule_tick = 1;
    std::int64_t frameTick(std::int64_t n) const {
      return schedule.eventTick(requirement.rate_hz, n) * ticks_per_schedule_tick;
    }
  };
  TickClock clock_;
  std::vector<Tracker> trackers_;
  std::vector<std::string> start_sources_;
  std::map<std::string, std::set<std::int64_t>> acks_;
  std::set<std::string> started_;
};

}  // namespace agri_fly
