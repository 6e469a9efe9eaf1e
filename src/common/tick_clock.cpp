#include "agri_fly/common/tick_clock.h"

#include <cmath>

namespace agri_fly {

std::int64_t TickClock::toTick(double t_s) const { return static_cast<std::int64_t>(std::llround(t_s / tick_s_)); }

std::int64_t TickClock::eventTick(double rate_hz, std::int64_t n) const {
  // Integer-exact when the period is a whole number of ticks; otherwise the nearest tick.
  return static_cast<std::int64_t>(std::llround(static_cast<double>(n) / (rate_hz * tick_s_)));
}

std::int64_t TickClock::nextEventTick(double rate_hz, std::int64_t tick) const {
  const double events_per_tick = rate_hz * tick_s_;
  auto n = static_cast<std::int64_t>(std::floor(static_cast<double>(tick) * events_per_tick));
  if (n > 0) --n;
  while (eventTick(rate_hz, n) < tick) ++n;
  return eventTick(rate_hz, n);
}

bool TickClock::fires(double rate_hz, std::int64_t tick) const {
  if (rate_hz <= 0.0) return false;
  return nextEventTick(rate_hz, tick) == tick;
}

std::string TickClock::validate() const {
  if (!(tick_s_ > 0.0) || !std::isfinite(tick_s_)) return "tick must be positive";
  return "";
}

}  // namespace agri_fly
