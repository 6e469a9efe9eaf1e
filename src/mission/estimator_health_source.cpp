#include "agri_fly/mission/estimator_health_source.h"

#include <iterator>
#include <stdexcept>

namespace agri_fly {

void EstimatorStatusTrack::add(std::uint64_t stamp_ns, EstimatorHealth health) { reports_[stamp_ns] = health; }

std::optional<EstimatorHealth> EstimatorStatusTrack::healthAt(std::uint64_t stamp_ns) const {
  if (reports_.empty() || reports_.rbegin()->first < stamp_ns) return std::nullopt;
  return latestAt(stamp_ns);
}

EstimatorHealth EstimatorStatusTrack::latestAt(std::uint64_t stamp_ns) const {
  auto it = reports_.upper_bound(stamp_ns);
  if (it == reports_.begin()) return EstimatorHealth::kInitialising;
  return std::prev(it)->second;
}

void EstimatorStatusTrack::dropBefore(std::uint64_t stamp_ns) {
  auto keep = reports_.upper_bound(stamp_ns);
  if (keep == reports_.begin()) return;
  reports_.erase(reports_.begin(), std::prev(keep));
}

std::string CovarianceHealthParams::validate() const {
  if (!(ok_position_stddev_m > 0.0)) return "ok_position_stddev_m: must be positive";
  if (!(diverged_position_stddev_m > ok_position_stddev_m))
    return "diverged_position_stddev_m: must exceed ok_position_stddev_m";
  return "";
}

CovarianceHealthRule::CovarianceHealthRule(const CovarianceHealthParams& params) : params_(params) {
  const std::string reason = params_.validate();
  if (!reason.empty()) throw std::invalid_argument("CovarianceHealthParams: " + reason);
}

EstimatorHealth CovarianceHealthRule::update(double position_stddev_m) {
  // A NaN sigma fails both comparisons: initialising, never ok.
  EstimatorHealth health = EstimatorHealth::kInitialising;
  if (position_stddev_m < params_.ok_position_stddev_m)
    health = EstimatorHealth::kOk;
  else if (position_stddev_m > params_.diverged_position_stddev_m && seen_ok_)
    health = EstimatorHealth::kDiverged;
  seen_ok_ = seen_ok_ || health == EstimatorHealth::kOk;
  return health;
}

}  // namespace agri_fly
