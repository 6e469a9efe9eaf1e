#include "agri_fly/simulation/lockstep_gate.h"

#include <algorithm>
#include <cmath>

namespace agri_fly {

LockstepGate::LockstepGate(const TickClock& clock, std::vector<LockstepRequirement> requirements,
                           std::vector<std::string> start_sources)
    : clock_(clock), start_sources_(std::move(start_sources)) {
  for (auto& r : requirements) {
    Tracker t;
    t.latency_ticks = clock_.toTick(r.latency_s);
    const double base = r.schedule_tick_s > 0.0 ? r.schedule_tick_s : clock_.tickSeconds();
    t.schedule = TickClock(base);
    t.ticks_per_schedule_tick = clock_.toTick(base);
    t.requirement = std::move(r);
    t.next_frame = 0;
    while (t.frameTick(t.next_frame) < clock_.toTick(t.requirement.first_frame_s)) ++t.next_frame;
    trackers_.push_back(std::move(t));
  }
}

std::string LockstepGate::validate(const TickClock& clock, const std::vector<LockstepRequirement>& requirements) {
  for (const auto& r : requirements) {
    if (r.source.empty()) return "every lockstep requirement needs a source";
    if (!(r.rate_hz > 0.0) || r.rate_hz * clock.tickSeconds() > 1.0) return r.source + ": rate_hz must be in (0, 1/tick]";
    if (clock.toTick(r.latency_s) < 1) return r.source + ": latency_s must be at least one tick";
    if (!(r.first_frame_s >= 0.0)) return r.source + ": first_frame_s must be >= 0";
    if (r.schedule_tick_s < 0.0) return r.source + ": schedule_tick_s must be >= 0";
    if (r.schedule_tick_s > 0.0) {
      const double ratio = r.schedule_tick_s / clock.tickSeconds();
      if (std::abs(ratio - std::round(ratio)) > 1e-9) return r.source + ": schedule_tick_s must be a multiple of the tick";
    }
  }
  return "";
}

void LockstepGate::acknowledge(const std::string& source, std::int64_t frame_tick) {
  acks_[source].insert(frame_tick);
  started_.insert(source);
}

std::optional<MissingAck> LockstepGate::missingBefore(std::int64_t tick) {
  std::int64_t max_latency = 0;
  for (auto& t : trackers_) {
    max_latency = std::max(max_latency, t.latency_ticks);
    const auto& acked = acks_[t.requirement.source];
    while (true) {
      const std::int64_t frame = t.frameTick(t.next_frame);
      if (frame + t.latency_ticks > tick) break;
      if (!acked.count(frame)) return MissingAck{t.requirement.source, frame};
      ++t.next_frame;
    }
  }
  // Several requirements may share a source (a renderer's cameras at different rates), so acks
  // are kept until no requirement can ask for them any more.
  const std::int64_t oldest_needed = tick - max_latency - 1;
  for (auto& [source, acked] : acks_) acked.erase(acked.begin(), acked.lower_bound(oldest_needed));
  return std::nullopt;
}

std::optional<std::string> LockstepGate::missingForStart() const {
  for (const auto& s : start_sources_) {
    // "controller" is satisfied by "controller" and by "controller/<producer>".
    const auto it = started_.lower_bound(s);
    const bool seen = it != started_.end() && it->compare(0, s.size(), s) == 0 &&
                      (it->size() == s.size() || (*it)[s.size()] == '/');
    if (!seen) return s;
  }
  return std::nullopt;
}

}  // namespace agri_fly
