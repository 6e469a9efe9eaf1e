#include "agri_fly/mission/flight_log.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "agri_fly/common/config_error.h"

namespace agri_fly {

TrackingStats trackingStats(const std::vector<FlightSample>& samples, const PolynomialTrajectory& reference,
                            double from_s, double to_s) {
  TrackingStats stats;
  double sum_sq = 0.0;
  for (const auto& s : samples) {
    if (s.stamp_s < from_s || s.stamp_s > to_s) continue;
    const double e = (reference.evaluate(s.stamp_s).position_m - s.state.position_m).norm();
    sum_sq += e * e;
    stats.max_error_m = std::max(stats.max_error_m, e);
    ++stats.samples;
  }
  if (stats.samples > 0) stats.rmse_m = std::sqrt(sum_sq / stats.samples);
  return stats;
}

double pathLength_m(const std::vector<FlightSample>& samples) {
  double length = 0.0;
  for (std::size_t i = 1; i < samples.size(); ++i)
    length += (samples[i].state.position_m - samples[i - 1].state.position_m).norm();
  return length;
}

void writeFlightCsv(const std::string& path, const std::vector<FlightSample>& samples) {
  std::string text = "stamp_s,x_m,y_m,z_m,qw,qx,qy,qz,vx_mps,vy_mps,vz_mps\n";
  text.reserve(samples.size() * 200);
  char line[512];
  for (const auto& s : samples) {
    const auto& p = s.state.position_m;
    const auto& q = s.state.attitude;
    const auto& v = s.state.velocity_mps;
    std::snprintf(line, sizeof(line), "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", s.stamp_s,
                  p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z(), v.x(), v.y(), v.z());
    text += line;
  }
  writeFileAtomically(path, text);
}

std::vector<FlightSample> readFlightCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", "cannot open file");
  std::vector<FlightSample> out;
  std::string line;
  std::getline(in, line);  // header
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    double v[11];
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4],
                    &v[5], &v[6], &v[7], &v[8], &v[9], &v[10]) != 11)
      throw ConfigError(path, "line " + std::to_string(number), "expected 11 comma-separated numbers");
    FlightSample s;
    s.stamp_s = v[0];
    s.state.position_m = Eigen::Vector3d(v[1], v[2], v[3]);
    s.state.attitude = Eigen::Quaterniond(v[4], v[5], v[6], v[7]);
    s.state.velocity_mps = Eigen::Vector3d(v[8], v[9], v[10]);
    out.push_back(s);
  }
  return out;
}

}  // namespace agri_fly
