#include <gtest/gtest.h>

#include "agri_fly/simulation/lockstep_gate.h"

using namespace agri_fly;

TEST(LockstepGate, WaitsForEachFrameBeforeItsDeadline) {
  const TickClock clock(0.001);
  // A 30 Hz planner whose answer must be in 20 ms after its frame.
  LockstepGate gate(clock, {{"controller", 30.0, 0.02, 0.0}}, {});
  for (std::int64_t k = 0; k < 20; ++k) EXPECT_FALSE(gate.missingBefore(k)) << k;
  auto missing = gate.missingBefore(20);
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->source, "controller");
  EXPECT_EQ(missing->frame_tick, 0);
  gate.acknowledge("controller", 0);
  EXPECT_FALSE(gate.missingBefore(20));
  // Frame 1 is at tick 33 (round(1000/30)); due at 53.
  EXPECT_FALSE(gate.missingBefore(52));
  missing = gate.missingBefore(53);
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->frame_tick, 33);
  // An ack for the wrong frame does not count.
  gate.acknowledge("controller", 34);
  EXPECT_TRUE(gate.missingBefore(53));
  gate.acknowledge("controller", 33);
  EXPECT_FALSE(gate.missingBefore(53));
}

TEST(LockstepGate, StartSourcesAndFirstFrame) {
  const TickClock clock(0.001);
  LockstepGate gate(clock, {{"renderer", 10.0, 0.002, 1.0}}, {"controller", "renderer"});
  EXPECT_EQ(gate.missingForStart().value(), "controller");
  gate.acknowledge("controllers", 0);  // a different source, not a producer of "controller"
  EXPECT_EQ(gate.missingForStart().value(), "controller");
  gate.acknowledge("controller/figure8", 0);
  EXPECT_EQ(gate.missingForStart().value(), "renderer");
  // Frames before first_frame_s are not waited for.
  EXPECT_FALSE(gate.missingBefore(1001));
  EXPECT_EQ(gate.missingBefore(1002)->frame_tick, 1000);
  EXPECT_NE(LockstepGate::validate(clock, {{"x", 30.0, 0.0, 0.0}}), "");
  EXPECT_EQ(LockstepGate::validate(clock, {{"x", 30.0, 0.002, 0.0}}), "");
}

TEST(LockstepGate, RequirementsMayShareASource) {
  const TickClock clock(0.001);
  // One renderer acknowledging a 30 Hz camera and a 7 Hz camera whose frames rarely coincide.
  LockstepGate gate(clock, {{"renderer", 30.0, 0.002, 0.0}, {"renderer", 7.0, 0.002, 0.0}}, {});
  for (std::int64_t k = 0; k <= 2000; ++k) {
    if (clock.fires(30.0, k) || clock.fires(7.0, k)) gate.acknowledge("renderer", k);
    ASSERT_FALSE(gate.missingBefore(k + 2)) << k;
  }
  // A 7 Hz frame (tick 429, no 30 Hz frame there) never acknowledged blocks, though 30 Hz frames go on.
  ASSERT_TRUE(clock.fires(7.0, 429));
  ASSERT_FALSE(clock.fires(30.0, 429));
  LockstepGate strict(clock, {{"renderer", 30.0, 0.002, 0.0}, {"renderer", 7.0, 0.002, 0.0}}, {});
  for (std::int64_t k = 0; k <= 600; ++k)
    if (clock.fires(30.0, k) || (clock.fires(7.0, k) && k != 429)) strict.acknowledge("renderer", k);
  EXPECT_FALSE(strict.missingBefore(430));
  ASSERT_TRUE(strict.missingBefore(431));
  EXPECT_EQ(strict.missingBefore(431)->frame_tick, 429);
}

TEST(LockstepGate, ScheduleOnTheControlGrid) {
  const TickClock clock(0.001);
  LockstepRequirement r{"renderer", 30.0, 0.002, 0.0, 0.002};
  EXPECT_EQ(LockstepGate::validate(clock, {r}), "");
  LockstepGate gate(clock, {r}, {});
  gate.acknowledge("renderer", 0);
  // Frame 1 is at 34 ms (17 control ticks), not 33 ms.
  EXPECT_FALSE(gate.missingBefore(35));
  ASSERT_TRUE(gate.missingBefore(36));
  EXPECT_EQ(gate.missingBefore(36)->frame_tick, 34);
  EXPECT_NE(LockstepGate::validate(clock, {{"x", 30.0, 0.002, 0.0, 0.0015}}), "");
}
