#pragma once
// Simulated time in integer ticks. Every periodic activity (physics, IMU, control, GPS, cameras)
// fires on a tick computed by the same integer rule in every node, so schedules never drift and
// a frame's stamp is known to the simulator before the frame exists.
#include <cstdint>
#include <string>

namespace agri_fly {

class TickClock {
 public:
  /// tick_s: the base tick (the physics step) in seconds, e.g. 0.001.
  explicit TickClock(double tick_s = 0.001) : tick_s_(tick_s) {}

  double tickSeconds() const { return tick_s_; }
  double toSeconds(std::int64_t tick) const { return static_cast<double>(tick) * tick_s_; }
  /// The tick nearest to t_s.
  std::int64_t toTick(double t_s) const;

  /// The tick of the n-th event of a periodic activity at rate_hz (n = 0, 1, ...): round(n / (rate * tick)).
  std::int64_t eventTick(double rate_hz, std::int64_t n) const;
  /// Whether a periodic activity at rate_hz fires on `tick`.
  bool fires(double rate_hz, std::int64_t tick) const;
  /// The first tick >= `tick` on which the activity fires.
  std::int64_t nextEventTick(double rate_hz, std::int64_t tick) const;

  /// "" if usable, else the reason.
  std::string validate() const;

 private:
  double tick_s_;
};

}  // namespace agri_fly
