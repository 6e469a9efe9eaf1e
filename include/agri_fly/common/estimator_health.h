#pragma once
// Health of the state estimate: the estimator reports it (estimator/status), the mission manager
// decides on it. One definition so that both sides agree on the values sent over the wire.
#include <cstdint>

namespace agri_fly {

/// Health of the estimate; the values are the `status` field of estimator/status.
enum class EstimatorHealth : std::uint8_t { kInitialising = 0, kOk = 1, kDegraded = 2, kDiverged = 3 };

/// "initialising", "ok", "degraded", "diverged".
inline const char* estimatorHealthName(EstimatorHealth health) {
  switch (health) {
    case EstimatorHealth::kInitialising: return "initialising";
    case EstimatorHealth::kOk: return "ok";
    case EstimatorHealth::kDegraded: return "degraded";
    case EstimatorHealth::kDiverged: return "diverged";
  }
  return "unknown";
}

}  // namespace agri_fly
