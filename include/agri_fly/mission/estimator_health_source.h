#pragma once
// Where the mission takes the estimator's health from. The estimator publishes its own verdict
// (estimator/status: a report on every change and on a fixed stamp schedule); the mission uses it
// as of each tick's stamp, whatever order the reports and the estimates arrive in. An estimator
// without a status topic (a user's own) is judged by the fallback rule on its pose covariance.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "agri_fly/common/estimator_health.h"

namespace agri_fly {

/// The health reports of an estimator, by stamp: the health at a tick is that of the newest
/// report stamped at or before it, known once a report stamped at or after the tick has come
/// (the estimator reports every change, in stamp order on its one connection, so nothing between
/// the two can still be on its way). The ticks' estimates come on another connection, in any
/// order relative to the reports: the health of a tick does not depend on it.
class EstimatorStatusTrack {
 public:
  /// Records a report stamped `stamp_ns` [ns]; reports come in stamp order.
  void add(std::uint64_t stamp_ns, EstimatorHealth health);
  /// The health at `stamp_ns` [ns], or nothing while a report stamped at or after it is still
  /// due. Initialising when no report precedes the stamp.
  std::optional<EstimatorHealth> healthAt(std::uint64_t stamp_ns) const;
  /// The health of the newest report at or before `stamp_ns` without waiting for later reports
  /// (an estimator that stopped reporting); initialising when there is none.
  EstimatorHealth latestAt(std::uint64_t stamp_ns) const;
  /// Forgets reports older than the newest one at or before `stamp_ns` (ticks only move forward).
  void dropBefore(std::uint64_t stamp_ns);
  bool empty() const { return reports_.empty(); }

 private:
  std::map<std::uint64_t, EstimatorHealth> reports_;
};

/// The fallback rule for an estimator that publishes no estimator/status: the largest 1-sigma of
/// the estimate's position decides. Below `ok_position_stddev_m` the estimate is ok; above
/// `diverged_position_stddev_m`, once it has been ok, it has diverged; otherwise (and before it
/// was ever ok, the large covariance of an estimator still aligning) it is initialising. The rule
/// never reports degraded: the covariance alone cannot tell coasting from converging.
struct CovarianceHealthParams {
  double ok_position_stddev_m = 1.5;         ///< [m] the GPS-aided estimate sits well below this
  double diverged_position_stddev_m = 10.0;  ///< [m] the built-in estimator's health.diverged_position_stddev_m

  /// "" if usable, else "<field>: <reason>".
  std::string validate() const;
};

class CovarianceHealthRule {
 public:
  /// Throws std::invalid_argument when `params` do not validate.
  explicit CovarianceHealthRule(const CovarianceHealthParams& params = {});
  /// The health of the estimate of one tick; `position_stddev_m` [m] is the largest 1-sigma of
  /// its position axes. Call once per tick, in stamp order (the rule remembers "was ok").
  EstimatorHealth update(double position_stddev_m);

 private:
  CovarianceHealthParams params_;
  bool seen_ok_ = false;
};

}  // namespace agri_fly
