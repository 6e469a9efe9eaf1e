#pragma once
// The benchmark's clocks and the stop callback of a budgeted plan (bench_planner only).
#include <algorithm>
#include <chrono>
#include <ctime>

namespace agri_fly::bench {

/// Thread CPU time: the machine is shared, and "one core" figures should not count time spent
/// descheduled. (On an idle machine steady_clock gives the same.)
struct ThreadCpuClock {
  using duration = std::chrono::nanoseconds;
  using time_point = std::chrono::time_point<ThreadCpuClock, duration>;
  static time_point now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return time_point(duration(static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec));
  }
};

/// The stop callback of a budgeted plan [budget in ms of `Clock`]. Reading the thread CPU clock
/// is a system call on these VMs (~2 us, several candidates' worth), so the clock is read only
/// about halfway to the deadline each time (from the time per poll so far), then at every poll
/// near it: a dozen reads a plan instead of one per poll. Counted are only the candidates
/// finished at the last read that still saw time left: a lower bound on the candidates evaluated
/// within the budget.
template <class Clock>
class BudgetPoll {
 public:
  explicit BudgetPoll(double budget_ms)
      : start_(Clock::now()),
        deadline_(start_ + std::chrono::duration_cast<typename Clock::duration>(
                               std::chrono::duration<double, std::milli>(budget_ms))) {}
  bool operator()() {
    ++calls_;  // the plan polls before candidate (calls_ - 1) * interval
    if (calls_ < next_read_) return false;
    const typename Clock::time_point now = Clock::now();
    if (now >= deadline_) return true;
    last_in_budget_ = calls_;
    if (calls_ == 1) {  // the first poll comes after the frame preparation: time candidates from here
      first_ = now;
      next_read_ = 2;
      return false;
    }
    const double per_call = std::chrono::duration<double>(now - first_).count() / (calls_ - 1);
    const double calls_left = std::chrono::duration<double>(deadline_ - now).count() / per_call;
    next_read_ = calls_ + std::max(1L, static_cast<long>(0.5 * calls_left));
    return false;
  }
  /// Candidates finished at the last clock read within the budget (`interval`: candidates per poll).
  int candidatesWithinBudget(int interval) const { return static_cast<int>(std::max(0L, last_in_budget_ - 1) * interval); }

 private:
  typename Clock::time_point start_, deadline_, first_;
  long calls_ = 0, next_read_ = 0, last_in_budget_ = 0;
};

}  // namespace agri_fly::bench
