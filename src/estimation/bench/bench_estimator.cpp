// Throughput of the estimator on one core: raw filter predictions, GPS position updates, and the
// full estimator path (stamp-ordered queue, gating, health) at 500 Hz IMU / 10 Hz GPS.
// Usage: bench_estimator [repeats]. Prints medians; the last line is the headline figure.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "agri_fly/common/random.h"
#include "agri_fly/common/rigid_body_state.h"
#include "agri_fly/estimation/imu_gps_estimator.h"

using namespace agri_fly;

namespace {
double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
volatile double g_sink = 0.0;  // keeps the optimiser from discarding the work
}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const int n_imu = 1000000, n_gps = 100000;
  Random rng(42);
  std::vector<Eigen::Vector3d> forces(1024), rates(1024), fixes(1024);
  for (int i = 0; i < 1024; ++i) {
    forces[i] = Eigen::Vector3d(0, 0, kGravity) + rng.gaussian3(1.0);
    rates[i] = rng.gaussian3(0.5);
    fixes[i] = rng.gaussian3(0.3);
  }
  ErrorStateCovariance p0 = ErrorStateCovariance::Identity() * 0.01;
  std::vector<double> predict_rate, update_rate, pipeline_rate;
  for (int rep = 0; rep < repeats; ++rep) {
    ErrorStateFilter filter;
    filter.reset(NavState(), p0);
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n_imu; ++i) {
      const int a = i & 1023, b = (i + 1) & 1023;
      filter.predict(forces[a], rates[a], forces[b], rates[b], 0.002);
      if ((i & 4095) == 0) filter.reset(NavState(), p0);  // keep the numbers in range
    }
    auto t1 = std::chrono::steady_clock::now();
    predict_rate.push_back(n_imu / seconds(t0, t1));
    g_sink = g_sink + filter.covariance()(0, 0);

    filter.reset(NavState(), p0);
    const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * 0.0625;
    t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n_gps; ++i) {
      const InnovationCheck c = filter.checkPosition(fixes[i & 1023], r);
      if (c.nis < 36.0) filter.updatePosition(fixes[i & 1023], r);
      if ((i & 63) == 0) filter.reset(NavState(), p0);
    }
    t1 = std::chrono::steady_clock::now();
    update_rate.push_back(n_gps / seconds(t0, t1));
    g_sink = g_sink + filter.covariance()(0, 0);

    // Full path: 500 Hz IMU, a fix every 50 samples, a still vehicle.
    ImuGpsEstimator estimator((ImuGpsEstimatorParams()));
    ImuSample sample;
    GpsFix fix;
    fix.horizontal_stddev_m = fix.vertical_stddev_m = 0.25;
    t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n_imu / 2; ++i) {
      sample.stamp_s = i * 0.002;
      sample.specific_force_mps2 = Eigen::Vector3d(0, 0, kGravity) + 0.2 * rates[i & 1023];
      sample.angular_velocity_radps = 0.1 * rates[(i + 7) & 1023];
      const StateEstimate e = estimator.addImu(sample);
      g_sink = g_sink + e.state.position_m.x();
      if (i % 50 == 0) {
        fix.stamp_s = sample.stamp_s;
        fix.position = estimator.tangentPlane().toGeodetic(0.25 * fixes[i & 1023]);
        estimator.addGpsFix(fix);
      }
    }
    t1 = std::chrono::steady_clock::now();
    pipeline_rate.push_back((n_imu / 2) / seconds(t0, t1));
  }
  std::printf("filter predictions: %.0f /s (median of %d x %d)\n", median(predict_rate), repeats, n_imu);
  std::printf("GPS position updates (gate + Joseph update): %.0f /s (median of %d x %d)\n", median(update_rate),
              repeats, n_gps);
  std::printf("full estimator, 500 Hz IMU + 10 Hz GPS: %.0f IMU samples/s = %.0fx real time\n",
              median(pipeline_rate), median(pipeline_rate) / 500.0);
  std::printf("bench_estimator: %.0f predictions/s\n", median(predict_rate));
  return 0;
}
