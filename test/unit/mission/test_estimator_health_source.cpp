#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "agri_fly/mission/estimator_health_source.h"

using namespace agri_fly;

namespace {

constexpr std::uint64_t kMs = 1000000;  // ns

// The estimator's reports of one flight: a 10 Hz schedule plus the changes between.
std::vector<std::pair<std::uint64_t, EstimatorHealth>> reports() {
  return {{0 * kMs, EstimatorHealth::kInitialising}, {100 * kMs, EstimatorHealth::kInitialising},
          {142 * kMs, EstimatorHealth::kOk},          {200 * kMs, EstimatorHealth::kOk},
          {256 * kMs, EstimatorHealth::kDegraded},    {300 * kMs, EstimatorHealth::kDegraded},
          {318 * kMs, EstimatorHealth::kOk},          {400 * kMs, EstimatorHealth::kOk},
          {404 * kMs, EstimatorHealth::kDiverged},    {500 * kMs, EstimatorHealth::kDiverged}};
}

// Independent truth: the newest report at or before t, by a linear scan.
EstimatorHealth truthAt(std::uint64_t t) {
  EstimatorHealth h = EstimatorHealth::kInitialising;
  for (const auto& [stamp, health] : reports())
    if (stamp <= t) h = health;
  return h;
}

}  // namespace

TEST(EstimatorStatusTrack, WaitsForAReportAtOrAfterTheTick) {
  EstimatorStatusTrack track;
  EXPECT_FALSE(track.healthAt(100 * kMs).has_value());
  track.add(0, EstimatorHealth::kInitialising);
  track.add(142 * kMs, EstimatorHealth::kOk);
  // A change at 142 ms is in, but one between 142 and 200 ms could still come.
  EXPECT_FALSE(track.healthAt(200 * kMs).has_value());
  ASSERT_TRUE(track.healthAt(100 * kMs).has_value());
  EXPECT_EQ(*track.healthAt(100 * kMs), EstimatorHealth::kInitialising);
  EXPECT_EQ(*track.healthAt(142 * kMs), EstimatorHealth::kOk);
  track.add(200 * kMs, EstimatorHealth::kOk);
  EXPECT_EQ(*track.healthAt(200 * kMs), EstimatorHealth::kOk);
  EXPECT_EQ(track.latestAt(1000 * kMs), EstimatorHealth::kOk);
}

TEST(EstimatorStatusTrack, NoReportBeforeTheTickIsInitialising) {
  EstimatorStatusTrack track;
  track.add(50 * kMs, EstimatorHealth::kOk);
  EXPECT_EQ(*track.healthAt(10 * kMs), EstimatorHealth::kInitialising);
  EXPECT_EQ(track.latestAt(10 * kMs), EstimatorHealth::kInitialising);
}

// Lockstep determinism: the reports come in stamp order on their connection, the estimates of the
// ticks on theirs, interleaved at random. Each tick is decided as soon as it can be, and sees the
// same health as the full history says, whatever the interleaving.
TEST(EstimatorStatusTrack, ArrivalOrderAcrossTopicsDoesNotChangeTheTicks) {
  std::mt19937 rng(7);
  const auto all = reports();
  for (int trial = 0; trial < 500; ++trial) {
    EstimatorStatusTrack track;
    std::vector<EstimatorHealth> decided;
    std::size_t next_report = 0, estimates_in = 0;  // ticks at 0, 100, ..., 500 ms
    while (decided.size() < 6) {
      const bool report_next = next_report < all.size() && (estimates_in == 6 || rng() % 2 == 0);
      if (report_next) {
        track.add(all[next_report].first, all[next_report].second);
        ++next_report;
      } else if (estimates_in < 6) {
        ++estimates_in;
      }
      // The node's loop: decide the oldest waiting tick while its health is known.
      while (decided.size() < estimates_in) {
        const std::uint64_t tick = decided.size() * 100 * kMs;
        const auto h = track.healthAt(tick);
        if (!h) break;
        decided.push_back(*h);
        track.dropBefore(tick);
      }
    }
    for (std::size_t k = 0; k < decided.size(); ++k)
      EXPECT_EQ(decided[k], truthAt(k * 100 * kMs)) << "tick " << k << ", trial " << trial;
  }
}

TEST(EstimatorStatusTrack, DroppingOldReportsKeepsTheAnswer) {
  EstimatorStatusTrack track;
  for (const auto& [stamp, health] : reports()) track.add(stamp, health);
  track.dropBefore(330 * kMs);
  for (std::uint64_t t = 330 * kMs; t <= 500 * kMs; t += kMs) EXPECT_EQ(*track.healthAt(t), truthAt(t)) << t;
}

TEST(CovarianceHealthRule, ThresholdsAndTheOkLatch) {
  CovarianceHealthParams p;
  p.ok_position_stddev_m = 1.5;
  p.diverged_position_stddev_m = 10.0;
  CovarianceHealthRule rule(p);
  // Aligning: a huge covariance is not a divergence before the estimate was ever ok.
  EXPECT_EQ(rule.update(50.0), EstimatorHealth::kInitialising);
  EXPECT_EQ(rule.update(1.5), EstimatorHealth::kInitialising);  // the threshold itself is not below it
  EXPECT_EQ(rule.update(1.49), EstimatorHealth::kOk);
  EXPECT_EQ(rule.update(5.0), EstimatorHealth::kInitialising);
  EXPECT_EQ(rule.update(10.0), EstimatorHealth::kInitialising);
  EXPECT_EQ(rule.update(10.01), EstimatorHealth::kDiverged);
  EXPECT_EQ(rule.update(std::numeric_limits<double>::quiet_NaN()), EstimatorHealth::kInitialising);
  EXPECT_EQ(rule.update(0.3), EstimatorHealth::kOk);
}

TEST(CovarianceHealthRule, RefusesThresholdsOutOfOrder) {
  CovarianceHealthParams p;
  EXPECT_EQ(p.validate(), "");
  p.diverged_position_stddev_m = p.ok_position_stddev_m;
  EXPECT_NE(p.validate().find("diverged_position_stddev_m"), std::string::npos);
  EXPECT_THROW(CovarianceHealthRule{p}, std::invalid_argument);
  p = CovarianceHealthParams();
  p.ok_position_stddev_m = 0.0;
  EXPECT_NE(p.validate().find("ok_position_stddev_m"), std::string::npos);
}
