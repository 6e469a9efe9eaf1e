#include <gtest/gtest.h>

#include "agri_fly/common/geodetic.h"
#include "agri_fly/common/random.h"
#include "agri_fly/common/tick_clock.h"

using namespace agri_fly;

TEST(Geodetic, EnuRoundTripIsExact) {
  const LocalTangentPlane plane({37.7596, -121.9477, 100.0});
  Random rng(7);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d enu(rng.uniform(-2000, 2000), rng.uniform(-2000, 2000), rng.uniform(-50, 300));
    EXPECT_LT((plane.toEnu(plane.toGeodetic(enu)) - enu).norm(), 1e-6);
  }
}

TEST(Geodetic, NorthAndUpMoveLatitudeAndAltitude) {
  const LocalTangentPlane plane({45.0, 10.0, 0.0});
  const auto north = plane.toGeodetic({0, 1000, 0});
  // One degree of latitude at 45 deg is ~111.13 km.
  EXPECT_NEAR((north.latitude_deg - 45.0) * 111132.0, 1000.0, 1.0);
  EXPECT_NEAR(north.longitude_deg, 10.0, 1e-9);
  EXPECT_NEAR(plane.toGeodetic({0, 0, 25}).altitude_m, 25.0, 1e-6);
  const auto east = plane.toGeodetic({1000, 0, 0});
  EXPECT_GT(east.longitude_deg, 10.0);
  EXPECT_NEAR(east.latitude_deg, 45.0, 1e-4);
}

TEST(TickClock, PeriodicEventsFallOnIntegerTicks) {
  const TickClock clock(0.001);
  EXPECT_EQ(clock.validate(), "");
  int count_500 = 0, count_30 = 0, count_10 = 0;
  for (std::int64_t k = 0; k < 3000; ++k) {
    count_500 += clock.fires(500.0, k);
    count_30 += clock.fires(30.0, k);
    count_10 += clock.fires(10.0, k);
  }
  EXPECT_EQ(count_500, 1500);
  EXPECT_EQ(count_30, 90);
  EXPECT_EQ(count_10, 30);
  EXPECT_TRUE(clock.fires(30.0, 0));
  EXPECT_EQ(clock.eventTick(30.0, 1), 33);
  EXPECT_EQ(clock.eventTick(30.0, 2), 67);
  EXPECT_EQ(clock.nextEventTick(30.0, 34), 67);
  EXPECT_EQ(clock.nextEventTick(30.0, 67), 67);
  EXPECT_NE(TickClock(0.0).validate(), "");
  // A coarser schedule base (the 2 ms control period) puts every 30 Hz frame on a control tick.
  const TickClock control(0.002);
  EXPECT_EQ(control.eventTick(30.0, 1), 17);  // 34 ms
}
