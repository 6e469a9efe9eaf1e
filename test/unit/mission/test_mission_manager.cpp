#include <gtest/gtest.h>

#include "agri_fly/mission/mission_manager.h"

using namespace agri_fly;

namespace {
// A stand-in for planner + controller + vehicle: follows the mission's own trajectories exactly
// and flies straight to the planner goal at a fixed speed.
struct KinematicFlight {
  RigidBodyState state;
  std::optional<PolynomialTrajectory> trajectory;
  std::optional<Eigen::Vector3d> goal;
  std::vector<MissionPhase> phases;

  void apply(const MissionCommand& c) {
    if (c.trajectory) {
      trajectory = c.trajectory;
      goal.reset();
    } else if (c.goal_m) {
      goal = c.goal_m;
      trajectory.reset();
    }
    if (phases.empty() || phases.back() != c.phase) phases.push_back(c.phase);
  }
  void advance(double t, double dt) {
    if (trajectory) {
      const TrajectoryPoint p = trajectory->evaluate(t);
      state.position_m = p.position_m;
      state.velocity_mps = p.velocity_mps;
    } else if (goal) {
      const Eigen::Vector3d d = *goal - state.position_m;
      const double step = std::min(d.norm(), 1.5 * dt);
      state.velocity_mps = d.norm() > 1e-9 ? Eigen::Vector3d(d.normalized() * 1.5) : Eigen::Vector3d::Zero();
      state.position_m += d.norm() > 1e-9 ? Eigen::Vector3d(d.normalized() * step) : Eigen::Vector3d::Zero();
    }
  }
};

MissionSpec rowMission() {
  MissionSpec m;
  m.waypoints = {{Eigen::Vector3d(5, 0, 2), {}, 0, 0, false}, {Eigen::Vector3d(5, 6, 2), {}, 0, 1.0, true}};
  m.time_limit_s = 120;
  return m;
}

MissionManagerParams params() {
  MissionManagerParams p;
  p.landing_gear_height_m = 0.06;
  return p;
}

// Runs the mission at its 10 Hz tick; `modify` may alter the inputs of each tick.
template <typename Modify>
KinematicFlight fly(MissionManager& mission, Modify modify, double until_s = 200.0) {
  KinematicFlight flight;
  flight.state.position_m = Eigen::Vector3d(0, 0, 0.06);
  for (int k = 0; k * 0.1 < until_s && !mission.finished(); ++k) {
    MissionInputs in;
    in.stamp_s = k * 0.1;
    in.estimate = flight.state;
    in.health = in.stamp_s > 2.0 ? EstimatorHealth::kOk : EstimatorHealth::kInitialising;
    modify(in);
    flight.apply(mission.tick(in));
    for (int i = 0; i < 10; ++i) flight.advance(in.stamp_s + 0.01 * (i + 1), 0.01);
  }
  return flight;
}
}  // namespace

TEST(MissionManager, FliesAllWaypointsAndLands) {
  MissionManager mission(rowMission(), params());
  const KinematicFlight flight = fly(mission, [](MissionInputs&) {});
  EXPECT_TRUE(mission.succeeded()) << mission.abortReason();
  EXPECT_EQ(mission.waypointsReached(), 2);
  const std::vector<MissionPhase> expected{MissionPhase::kWaitingForEstimator, MissionPhase::kTakingOff,
                                           MissionPhase::kFlying, MissionPhase::kLanding, MissionPhase::kLanded};
  EXPECT_EQ(flight.phases, expected);
  // Landed near the last waypoint's ground projection.
  EXPECT_LT((flight.state.position_m.head<2>() - Eigen::Vector2d(5, 6)).norm(), 1.5);
  EXPECT_LT(flight.state.position_m.z(), 0.1);
  EXPECT_GT(mission.startTime(), 3.0);  // waited for the estimator to settle
}

TEST(MissionManager, TakeoffFollowsTheReferenceTiming) {
  MissionManager mission(rowMission(), params());
  MissionInputs in;
  in.health = EstimatorHealth::kOk;
  in.estimate.position_m = Eigen::Vector3d(1, 2, 0.06);
  mission.tick(in);  // starts settling
  in.stamp_s = 1.0;
  const MissionCommand c = mission.tick(in);
  ASSERT_TRUE(c.trajectory);
  // Spool-up 0.5 s after the plan latency, then climb to the take-off altitude and hover 3 s.
  EXPECT_NEAR(c.trajectory->startTime(), 1.0 + 0.02 + 0.5, 1e-12);
  const TrajectoryPoint top = c.trajectory->evaluate(c.trajectory->endTime());
  EXPECT_NEAR((top.position_m - Eigen::Vector3d(1, 2, 2.06)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(c.trajectory->segments().back().duration_s, 3.0, 1e-12);
}

TEST(MissionManager, CollisionAborts) {
  MissionManager mission(rowMission(), params());
  fly(mission, [](MissionInputs& in) {
    if (in.stamp_s > 12.0) {
      in.collisions = 1;
      in.last_collision = "trunk (part 17)";
    }
  });
  EXPECT_EQ(mission.phase(), MissionPhase::kAborted);
  EXPECT_EQ(mission.abortReason(), "collision with trunk (part 17)");
}

TEST(MissionManager, PlannerFailureLandsSafelyAndReportsWhy) {
  MissionManager mission(rowMission(), params());
  const KinematicFlight flight = fly(mission, [](MissionInputs& in) {
    if (in.stamp_s > 9.0) in.consecutive_planner_fallbacks = 100;
  });
  EXPECT_EQ(mission.phase(), MissionPhase::kAborted);
  EXPECT_NE(mission.abortReason().find("planner failure"), std::string::npos);
  EXPECT_LT(flight.state.position_m.z(), 0.1);  // it landed rather than fell
  EXPECT_EQ(flight.phases.back(), MissionPhase::kAborted);
}

TEST(MissionManager, TimeoutAndDivergence) {
  MissionSpec slow = rowMission();
  slow.time_limit_s = 5.0;
  MissionManager timeout(slow, params());
  fly(timeout, [](MissionInputs&) {});
  EXPECT_NE(timeout.abortReason().find("time limit"), std::string::npos);

  MissionManager diverged(rowMission(), params());
  fly(diverged, [](MissionInputs& in) {
    if (in.stamp_s > 10.0) in.health = EstimatorHealth::kDiverged;
  });
  EXPECT_EQ(diverged.abortReason(), "estimator diverged");
}

// The planner may answer frames taken before it learns the goal is gone, and its newest plan
// replaces older ones: so the landing trajectory comes one tick after the goal is withdrawn.
TEST(MissionManager, LandingWithdrawsTheGoalOneTickBeforeItsTrajectory) {
  MissionSpec one;
  one.waypoints = {{Eigen::Vector3d(3, 0, 2), {}, 0, 0, false}};
  MissionManager mission(one, params());
  MissionInputs in;
  in.health = EstimatorHealth::kOk;
  in.estimate.position_m = Eigen::Vector3d(0, 0, 0.06);
  std::optional<MissionCommand> withdrawn, landing;
  double withdrawn_s = -1.0;
  for (int k = 0; k < 400 && !landing; ++k) {
    in.stamp_s = 0.1 * k;
    if (mission.phase() == MissionPhase::kFlying) in.estimate.position_m = Eigen::Vector3d(3, 0, 2);
    const MissionCommand c = mission.tick(in);
    if (c.phase == MissionPhase::kLanding && !withdrawn) {
      withdrawn = c;
      withdrawn_s = in.stamp_s;
    } else if (withdrawn && c.trajectory) {
      landing = c;
      EXPECT_NEAR(in.stamp_s, withdrawn_s + 0.1, 1e-9);  // the very next tick
      EXPECT_NEAR(c.trajectory->startTime(), in.stamp_s + 0.02, 1e-12);
    }
  }
  ASSERT_TRUE(withdrawn && landing);
  EXPECT_FALSE(withdrawn->goal_m);
  EXPECT_FALSE(withdrawn->trajectory);
  EXPECT_FALSE(landing->goal_m);
  // It ends on the ground below the waypoint.
  const TrajectoryPoint end = landing->trajectory->evaluate(landing->trajectory->endTime());
  EXPECT_NEAR((end.position_m.head<2>() - Eigen::Vector2d(3, 0)).norm(), 0.0, 1e-9);
  EXPECT_LT(end.position_m.z(), 0.06);
}

TEST(MissionManager, ExhaustedPlannerRecoveryLandsWithItsCode) {
  MissionManager mission(rowMission(), params());
  const KinematicFlight flight = fly(mission, [](MissionInputs& in) { in.planner_exhausted = in.stamp_s > 9.0; });
  EXPECT_EQ(mission.phase(), MissionPhase::kAborted);
  EXPECT_EQ(mission.endCode(), MissionEndCode::kPlannerExhausted);
  EXPECT_STREQ(missionEndCodeName(mission.endCode()), "planner_exhausted");
  EXPECT_NE(mission.abortReason().find("waypoint 1"), std::string::npos) << mission.abortReason();
  EXPECT_LT(flight.state.position_m.z(), 0.1);
}

TEST(MissionManager, EndCodesNameEveryEnding) {
  MissionManager ok(rowMission(), params());
  fly(ok, [](MissionInputs&) {});
  EXPECT_EQ(ok.endCode(), MissionEndCode::kCompleted);
  MissionManager hit(rowMission(), params());
  fly(hit, [](MissionInputs& in) { in.collisions = in.stamp_s > 12.0 ? 1 : 0; });
  EXPECT_EQ(hit.endCode(), MissionEndCode::kCollision);
  MissionManager stuck(rowMission(), params());
  fly(stuck, [](MissionInputs& in) { in.consecutive_planner_fallbacks = in.stamp_s > 9.0 ? 1000 : 0; });
  EXPECT_EQ(stuck.endCode(), MissionEndCode::kPlannerFailure);
}

// A vehicle that cannot get down (here held 1 m up) ends the mission landing_timeout_s after the
// landing's planned end, with a reason, instead of "landing" for ever; an earlier abort keeps its
// reason and code.
TEST(MissionManager, ALandingThatCannotFinishEndsTheMission) {
  const auto held_up = [](MissionInputs& in) {
    in.estimate.position_m.z() = std::max(in.estimate.position_m.z(), 1.0);
  };
  MissionManager stuck(rowMission(), params());
  double last_s = 0.0;
  fly(stuck, [&](MissionInputs& in) {
    held_up(in);
    last_s = in.stamp_s;
  });
  ASSERT_TRUE(stuck.finished());
  EXPECT_EQ(stuck.phase(), MissionPhase::kAborted);
  EXPECT_EQ(stuck.endCode(), MissionEndCode::kLandingTimeout);
  EXPECT_STREQ(missionEndCodeName(stuck.endCode()), "landing_timeout");
  EXPECT_EQ(stuck.abortReason().rfind("landing not finished 15 s after its planned end (1 m above the ground", 0), 0u)
      << stuck.abortReason();
  // The free flight lands before 40 s (2 waypoints, 2 m up): the stuck one ends 15 s after that.
  MissionManager free_flight(rowMission(), params());
  double landed_s = 0.0;
  fly(free_flight, [&](MissionInputs& in) { landed_s = in.stamp_s; });
  ASSERT_TRUE(free_flight.succeeded());
  EXPECT_GT(last_s, landed_s + 15.0 - 0.5 - 1.0);  // landed = 0.5 s before the trajectory's end at the earliest
  EXPECT_LT(last_s, landed_s + 15.0 + 1.0);

  MissionManager aborted(rowMission(), params());
  fly(aborted, [&](MissionInputs& in) {
    held_up(in);
    if (in.stamp_s > 9.0) in.consecutive_planner_fallbacks = 100;
  });
  ASSERT_TRUE(aborted.finished());
  EXPECT_EQ(aborted.endCode(), MissionEndCode::kPlannerFailure);
  EXPECT_EQ(aborted.abortReason().rfind("planner failure", 0), 0u) << aborted.abortReason();
  EXPECT_NE(aborted.abortReason().find("; landing not finished 15 s"), std::string::npos) << aborted.abortReason();
}

// Under a canopy the height estimate can be off by tens of centimetres (GPS multipath): a vehicle
// at rest on the ground whose estimate reads 0.35 m above it has landed when the estimate says it
// may be that far off (3 sigma), and has not when it claims to be exact.
TEST(MissionManager, ALandingCountsTheHeightEstimatesUncertainty) {
  const auto biased = [](double stddev_m) {
    return [stddev_m](MissionInputs& in) {
      in.estimate.position_m.z() += 0.35;  // the truth rests on the ground; the estimate is above it
      in.height_stddev_m = stddev_m;
    };
  };
  MissionManager uncertain(rowMission(), params());
  fly(uncertain, biased(0.15));
  EXPECT_TRUE(uncertain.succeeded()) << uncertain.abortReason();
  MissionManager overconfident(rowMission(), params());
  fly(overconfident, biased(0.0));
  ASSERT_TRUE(overconfident.finished());
  EXPECT_EQ(overconfident.endCode(), MissionEndCode::kLandingTimeout);
}

// A waypoint with a yaw is reached only once the heading is within the tolerance too.
TEST(MissionManager, WaypointYawMustBeReached) {
  MissionSpec m = rowMission();
  m.waypoints.resize(1);
  m.waypoints[0].yaw_rad = M_PI / 2;
  MissionManager mission(m, params());
  double turned_at = -1;
  fly(mission, [&](MissionInputs& in) {
    // The heading turns to the waypoint's yaw only from t = 30 s on.
    const double yaw = in.stamp_s >= 30.0 ? M_PI / 2 : 0.0;
    in.estimate.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    if (mission.waypointsReached() == 1 && turned_at < 0) turned_at = in.stamp_s;
  });
  EXPECT_TRUE(mission.succeeded()) << mission.abortReason();
  EXPECT_GE(turned_at, 30.0);
}
