#pragma once
// Recording a flight: ground-truth samples, tracking statistics against a reference, and the
// files a run leaves behind (CSV for bit-exact comparisons, JSON reports). Files are written to a
// temporary name and renamed, so a crash never leaves half a report.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "agri_fly/common/atomic_file.h"
#include "agri_fly/common/polynomial_trajectory.h"
#include "agri_fly/common/rigid_body_state.h"

namespace agri_fly {

struct FlightSample {
  double stamp_s = 0.0;
  RigidBodyState state;
};

/// Root-mean-square and maximum position error of samples against a reference trajectory,
/// over the samples with stamp in [from_s, to_s].
struct TrackingStats {
  double rmse_m = 0.0;
  double max_error_m = 0.0;
  std::size_t samples = 0;
};
TrackingStats trackingStats(const std::vector<FlightSample>& samples, const PolynomialTrajectory& reference,
                            double from_s, double to_s);

/// Length of the flown path [m].
double pathLength_m(const std::vector<FlightSample>& samples);

/// Writes stamp, position, attitude (w x y z) and velocity with 17 significant digits: two runs
/// that flew the same are byte-identical files.
void writeFlightCsv(const std::string& path, const std::vector<FlightSample>& samples);
/// Reads a file written by writeFlightCsv. Throws ConfigError on a malformed line.
std::vector<FlightSample> readFlightCsv(const std::string& path);

}  // namespace agri_fly
