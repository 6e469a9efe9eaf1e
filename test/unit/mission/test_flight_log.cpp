#include <gtest/gtest.h>

#include <filesystem>

#include "agri_fly/common/config_error.h"
#include "agri_fly/mission/flight_log.h"

using namespace agri_fly;

TEST(FlightLog, CsvRoundTripIsBitExact) {
  std::vector<FlightSample> samples;
  for (int i = 0; i < 50; ++i) {
    FlightSample s;
    s.stamp_s = i * 0.002;
    s.state.position_m = Eigen::Vector3d(std::sin(i * 0.1) / 3.0, 1.0 / (i + 1), M_PI * i);
    s.state.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    s.state.velocity_mps = Eigen::Vector3d(1e-300, -7.123456789012345, i);
    samples.push_back(s);
  }
  const std::string path = (std::filesystem::temp_directory_path() / "agri_fly_test_flight.csv").string();
  writeFlightCsv(path, samples);
  const auto back = readFlightCsv(path);
  ASSERT_EQ(back.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(back[i].stamp_s, samples[i].stamp_s);
    EXPECT_EQ(back[i].state.position_m, samples[i].state.position_m);
    EXPECT_EQ(back[i].state.attitude.coeffs(), samples[i].state.attitude.coeffs());
    EXPECT_EQ(back[i].state.velocity_mps, samples[i].state.velocity_mps);
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::filesystem::remove(path);
}

TEST(FlightLog, TrackingStatsAgainstAConstantOffset) {
  const PolynomialTrajectory ref(0.0, {PolynomialTrajectory::quinticRestToRest({0, 0, 0}, {4, 0, 0}, 0, 0, 4.0)});
  std::vector<FlightSample> samples;
  for (int i = 0; i <= 400; ++i) {
    FlightSample s;
    s.stamp_s = i * 0.01;
    s.state.position_m = ref.evaluate(s.stamp_s).position_m + Eigen::Vector3d(0, 0.03, 0.04);
    samples.push_back(s);
  }
  const TrackingStats stats = trackingStats(samples, ref, 1.0, 3.0);
  EXPECT_NEAR(stats.rmse_m, 0.05, 1e-12);
  EXPECT_NEAR(stats.max_error_m, 0.05, 1e-12);
  EXPECT_EQ(stats.samples, 201u);
  EXPECT_NEAR(pathLength_m(samples), 4.0, 1e-6);
}

TEST(FlightLog, MalformedCsvNamesTheLine) {
  const std::string path = (std::filesystem::temp_directory_path() / "agri_fly_bad.csv").string();
  writeFileAtomically(path, "header\n0,1,2,3,1,0,0,0,0,0,0\n0,1,oops\n");
  try {
    readFlightCsv(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "line 3");
  }
  std::filesystem::remove(path);
}
