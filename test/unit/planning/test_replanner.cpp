// The receding-horizon layer: sampling for the state, the local near field, the yaw policy and
// the recovery sequence, against closed forms and brute force.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "agri_fly/common/random.h"
#include "agri_fly/planning/depth_pyramid_planner.h"
#include "planning_test_support.h"
#include "agri_fly/planning/line_planner.h"
#include "agri_fly/planning/replanner.h"

namespace agri_fly {
namespace {

using test::backProject;
using test::kGravityCam;
using test::makeCamera;
using test::view;

// The mission configuration's planner (config/planner.yaml) in its struct form.
DepthPyramidPlannerParams missionParams(double max_speed_mps) {
  DepthPyramidPlannerParams p;
  p.vehicle_radius_m = 0.375;
  p.max_speed_per_axis_mps = 0.0;
  p.max_speed_mps = max_speed_mps;
  p.adaptive_sampling = true;
  p.max_candidates = 4000;
  p.near_field_sphere_in_fov = true;
  return p;
}

double peakSpeed(const MinJerkPrimitive& p) {
  double peak = 0;
  for (int i = 0; i <= 400; ++i) peak = std::max(peak, p.velocity(p.duration() * i / 400).norm());
  return peak;
}

TEST(SpeedBound, ProvenSpeedHoldsUnderDenseSampling) {
  Random rng(5);
  int proven = 0, over = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    MinJerkPrimitive p;
    p.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d(rng.symmetric(2), rng.symmetric(2), rng.symmetric(2)),
            Eigen::Vector3d(rng.symmetric(3), rng.symmetric(3), rng.symmetric(3)), kGravityCam);
    p.setGoalPosition(Eigen::Vector3d(rng.symmetric(3), rng.symmetric(3), rng.uniform(0, 5)));
    p.setGoalVelocity(Eigen::Vector3d::Zero());
    p.setGoalAcceleration(Eigen::Vector3d::Zero());
    p.generate(rng.uniform(1.0, 3.0));
    const double bound = rng.uniform(1.0, 4.0);
    const double peak = peakSpeed(p);
    if (p.speedWithin(bound)) {
      ++proven;
      EXPECT_LE(peak, bound + 1e-9) << "trial " << trial;
    }
    if (peak > bound) ++over;
  }
  EXPECT_GT(proven, 300);
  EXPECT_GT(over, 300);
}

// In open space every state from hover to 4 m/s finds plans, and none exceeds the speed bound.
class OpenSpace : public ::testing::TestWithParam<double> {};

TEST_P(OpenSpace, AdaptiveSamplingFindsPlansAtEverySpeed) {
  const double speed = GetParam();
  const PinholeIntrinsics k = makeCamera(160, 120);
  const std::vector<float> depth(k.width_px * k.height_px, 15.0f);
  DepthPyramidPlannerParams params = missionParams(std::max(speed, 0.5));
  params.no_return_depth_m = 20.0;
  DepthPyramidPlanner planner(params);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    PlannerStartState start;
    start.position_m = Eigen::Vector3d(0, 0, -0.1);
    start.velocity_mps = Eigen::Vector3d(0, 0, speed);
    const PlanResult r = planner.plan(view(depth, k), k, start, kGravityCam, Eigen::Vector3d(0, 0, 40), seed);
    ASSERT_FALSE(r.fallback) << "speed " << speed << " seed " << seed << ": " << r.fallback_reason;
    EXPECT_LE(peakSpeed(r.trajectory), std::max(speed, 0.5) * 1.001 + 1e-9);
    // Under way, the plan keeps at least most of the speed (no saturation to a crawl).
    EXPECT_GE(r.trajectory.velocity(0.1).norm(), 0.9 * speed);
  }
}
INSTANTIATE_TEST_SUITE_P(Speeds, OpenSpace, ::testing::Values(0.0, 0.5, 1.0, 2.0, 3.0, 4.0));

// At 3-4 m/s the plans fly faster than the old fixed law allowed (rest within 3 m in >= 2 s).
TEST(AdaptiveSampling, CruisesAboveTheFixedLawsCeiling) {
  const PinholeIntrinsics k = makeCamera(160, 120);
  const std::vector<float> depth(k.width_px * k.height_px, 15.0f);
  DepthPyramidPlannerParams params = missionParams(4.0);
  params.no_return_depth_m = 20.0;
  DepthPyramidPlanner planner(params);
  PlannerStartState start;
  start.velocity_mps = Eigen::Vector3d(0, 0, 3.5);
  const PlanResult r = planner.plan(view(depth, k), k, start, kGravityCam, Eigen::Vector3d(0, 0, 40), 3);
  ASSERT_FALSE(r.fallback);
  EXPECT_GT(peakSpeed(r.trajectory), 3.0);
}

// Branches in two corners of the image with the centre clear: the nearest pixel anywhere must not
// stop the planner (plans reach past 1 m, not only creep within the near field the nearest pixel
// bounds), and whatever it proves free keeps the radius from every observed point.
TEST(LocalNearField, NearBranchesInTheCornersDoNotStopThePlanner) {
  const PinholeIntrinsics k = makeCamera(160, 120);
  std::vector<float> depth(k.width_px * k.height_px, 4.6f);
  for (int v = 0; v < 25; ++v)
    for (int u = 0; u < 30; ++u) {
      depth[v * k.width_px + u] = 0.6f;                                      // top left
      depth[(k.height_px - 1 - v) * k.width_px + (k.width_px - 1 - u)] = 0.6f;     // bottom right
    }
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < k.height_px; ++v)
    for (int u = 0; u < k.width_px; ++u) points.push_back(backProject(k, u, v, depth[v * k.width_px + u]));
  DepthPyramidPlannerParams params = missionParams(1.5);
  params.local_near_field = false;
  // The margin rule: with the whole sphere in view (the missions' rule), branches this near (0.6 m,
  // inside the 0.95 m start region) leave no plan past 1 m; from 0.8 m on, 10 of 10 again
  // (docs/planner.md, "Unseen space").
  params.near_field_sphere_in_fov = false;
  PlannerStartState start;
  start.position_m = Eigen::Vector3d(0, 0, -0.1);
  int global_plans = 0, local_plans = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    DepthPyramidPlanner global(params);
    // Only creeping within the shallow near field is left (0.6 m - radius), no way on.
    const PlanResult g = global.plan(view(depth, k), k, start, kGravityCam, Eigen::Vector3d(0, 0, 20), seed);
    global_plans += !g.fallback && g.trajectory.position(g.trajectory.duration()).z() > 1.0;
  }
  params.local_near_field = true;
  DepthPyramidPlanner local(params);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const PlanResult r = local.plan(view(depth, k), k, start, kGravityCam, Eigen::Vector3d(0, 0, 20), seed);
    if (r.fallback || !(r.trajectory.position(r.trajectory.duration()).z() > 1.0)) continue;
    ++local_plans;
    for (int i = 0; i <= 200; ++i) {
      const Eigen::Vector3d x = r.trajectory.position(r.trajectory.duration() * i / 200);
      for (const Eigen::Vector3d& q : points) ASSERT_GE((x - q).norm(), params.vehicle_radius_m - 1e-9);
    }
  }
  EXPECT_EQ(global_plans, 0) << "the scene no longer shows the problem";
  EXPECT_EQ(local_plans, 10);
}

// Brute force over random clutter near the camera: the local near field is conservative.
TEST(LocalNearField, ConservativeAgainstBruteForce) {
  const PinholeIntrinsics k = makeCamera(40, 30);
  DepthPyramidPlannerParams params = missionParams(2.0);
  DepthPyramidPlanner planner(params);
  Random rng(77);
  int free = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<float> depth(k.width_px * k.height_px, static_cast<float>(rng.uniform(3.0, 8.0)));
    for (int b = rng.uniformInt(1, 3); b > 0; --b) {
      const int u0 = rng.uniformInt(0, k.width_px - 1), v0 = rng.uniformInt(0, k.height_px - 1);
      const int u1 = std::min(k.width_px - 1, u0 + rng.uniformInt(0, 8)), v1 = std::min(k.height_px - 1, v0 + rng.uniformInt(0, 8));
      const float z = static_cast<float>(rng.uniform(0.4, 2.0));
      for (int v = v0; v <= v1; ++v)
        for (int u = u0; u <= u1; ++u) depth[v * k.width_px + u] = std::min(depth[v * k.width_px + u], z);
    }
    ASSERT_EQ(planner.prepareFrame(view(depth, k), k), "");
    MinJerkPrimitive p;
    p.reset(Eigen::Vector3d(0, 0, -0.1), Eigen::Vector3d(rng.symmetric(0.5), rng.symmetric(0.5), rng.uniform(0, 2)),
            Eigen::Vector3d::Zero(), kGravityCam);
    p.setGoalPosition(backProject(k, rng.uniformInt(0, k.width_px - 1), rng.uniformInt(0, k.height_px - 1), rng.uniform(0.5, 2.5)));
    p.setGoalVelocity(Eigen::Vector3d::Zero());
    p.setGoalAcceleration(Eigen::Vector3d::Zero());
    p.generate(rng.uniform(1.0, 3.0));
    if (!planner.checkCollision(p)) continue;
    ++free;
    for (int i = 0; i <= 150; ++i) {
      const Eigen::Vector3d x = p.position(p.duration() * i / 150);
      for (int v = 0; v < k.height_px; ++v)
        for (int u = 0; u < k.width_px; ++u)
          ASSERT_GE((x - backProject(k, u, v, depth[v * k.width_px + u])).norm(), params.vehicle_radius_m - 1e-9)
              << "trial " << trial;
    }
  }
  EXPECT_GT(free, 100);
}

// --- The replanner ---------------------------------------------------------------------------

// The depth camera of the large airframe: 0.1 m ahead, optical z along body x.
Eigen::Isometry3d baseFromCamera() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5).toRotationMatrix();
  t.translation() = Eigen::Vector3d(0.1, 0, 0);
  return t;
}

struct Harness {
  PinholeIntrinsics k = makeCamera(160, 120);
  std::vector<float> depth = std::vector<float>(160 * 120, 12.0f);
  Replanner planner;
  std::uint64_t stamp_ns = 1'000'000'000;

  explicit Harness(double speed = 1.5, const ReplannerParams& params = {}) {
    DepthPyramidPlannerParams p = missionParams(speed);
    p.no_return_depth_m = 20.0;
    planner.configure(p, params, baseFromCamera(), 1);
  }
  ReplannerOutput frame(const RigidBodyState& body) {
    ReplannerFrame f;
    f.stamp_ns = stamp_ns;
    f.body = body;
    f.depth = view(depth, k);
    f.intrinsics = k;
    stamp_ns += 33'333'333;
    return planner.plan(f);
  }
};

RigidBodyState hoverAt(const Eigen::Vector3d& p, double yaw) {
  RigidBodyState s;
  s.position_m = p;
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return s;
}

TEST(YawPolicy, TurnsToTheGoalsBearingWithinTheRateLimit) {
  Harness h;
  double T = 0;
  const std::vector<double> yaw = h.planner.yawTurn(0.2, 0.0, 0.0, 2.0, T);
  EXPECT_NEAR(evaluatePolynomial(yaw, T, 0), 2.0, 1e-9);
  EXPECT_NEAR(evaluatePolynomial(yaw, T, 1), 0.0, 1e-9);
  double peak = 0;
  for (int i = 0; i <= 200; ++i) peak = std::max(peak, std::abs(evaluatePolynomial(yaw, T * i / 200, 1)));
  EXPECT_LE(peak, ReplannerParams().yaw.max_yaw_rate_radps + 1e-9);
  EXPECT_GT(peak, 0.9 * ReplannerParams().yaw.max_yaw_rate_radps);  // not slower than it must be
  // The shortest way round: from 3 rad to -3 rad is 0.28 rad through pi.
  h.planner.yawTurn(3.0, 0.0, 0.0, -3.0, T);
  EXPECT_NEAR(T, ReplannerParams().yaw.min_turn_duration_s, 1e-9);
}

TEST(YawPolicy, GoalBehindTurnsInPlaceThenFlies) {
  Harness h;
  h.planner.addGoal(0, Eigen::Vector3d(-10, 0, 1.5));
  RigidBodyState body = hoverAt(Eigen::Vector3d(0, 0, 1.5), 0.0);
  ReplannerOutput out = h.frame(body);
  ASSERT_TRUE(out.has_goal);
  EXPECT_EQ(out.behaviour, "turn_in_place");
  // Turns at a hover: the position stays put, the yaw heads for pi.
  for (double t = out.trajectory.startTime(); t <= out.trajectory.endTime(); t += 0.05)
    EXPECT_LT((out.trajectory.evaluate(t).position_m - body.position_m).norm(), 0.02);
  EXPECT_NEAR(std::abs(out.trajectory.evaluate(out.trajectory.endTime()).yaw_rad), M_PI, 1e-6);
  // Follow the reference's yaw frame by frame: once the goal is in view, it plans.
  for (int i = 0; i < 200 && out.behaviour == "turn_in_place"; ++i) {
    const double t = h.stamp_ns * 1e-9;
    body = hoverAt(body.position_m, out.trajectory.evaluate(t).yaw_rad);
    out = h.frame(body);
  }
  EXPECT_EQ(out.behaviour, "plan");
}

TEST(YawPolicy, WaypointYawIsHonouredAtTheGoal) {
  Harness h;
  MissionSpec mission;
  mission.max_speed_mps = 1.5;
  MissionWaypoint w;
  w.position_m = Eigen::Vector3d(0.2, 0, 1.5);
  w.yaw_rad = 1.2;
  mission.waypoints = {w};
  h.planner.setMission(mission);
  h.planner.addGoal(0, w.position_m);
  h.frame(hoverAt(Eigen::Vector3d(0, 0, 1.5), 0.0));  // selects the goal
  EXPECT_NEAR(h.planner.desiredYaw(Eigen::Vector3d(0, 0, 1.5), 0.0), 1.2, 1e-12);
  EXPECT_NEAR(h.planner.desiredYaw(Eigen::Vector3d(-5, 0, 1.5), 0.0), 0.0, 1e-12);  // far: its bearing
}

TEST(Recovery, BrakeScanBackOffThenGiveUp) {
  ReplannerParams params;
  params.recovery.brake_frames = 3;
  params.recovery.scan_frames = 4;
  params.recovery.max_attempts = 2;
  Harness h(1.0, params);
  h.planner.addGoal(0, Eigen::Vector3d(20, 0, 1.5));
  // Lay a flown path: 2 m straight along x.
  for (int i = 0; i <= 20; ++i) h.frame(hoverAt(Eigen::Vector3d(-2.0 + 0.1 * i, 0, 1.5), 0.0));
  // A wall at the camera: nothing can be proven free.
  std::fill(h.depth.begin(), h.depth.end(), 0.3f);
  RigidBodyState body = hoverAt(Eigen::Vector3d(0, 0, 1.5), 0.0);
  std::vector<std::string> seen;
  for (int i = 0; i < 600; ++i) {
    const ReplannerOutput out = h.frame(body);
    // The vehicle follows its reference exactly.
    const TrajectoryPoint next = out.trajectory.evaluate(h.stamp_ns * 1e-9);
    body = hoverAt(next.position_m, 0.0);
    body.velocity_mps = next.velocity_mps;
    ASSERT_TRUE(out.fallback);
    if (seen.empty() || seen.back() != out.behaviour) seen.push_back(out.behaviour);
    if (out.behaviour == "back_off") {
      // Backing off retraces the flown path: behind, on the line it came along.
      const Eigen::Vector3d end = out.trajectory.evaluate(out.trajectory.endTime()).position_m;
      EXPECT_LT(end.x(), -1.0);
      EXPECT_NEAR(end.y(), 0.0, 1e-6);
    }
    if (out.behaviour == "exhausted") break;
  }
  ASSERT_GE(seen.size(), 4u);
  EXPECT_EQ(seen[0], "brake");
  EXPECT_EQ(seen[1], "scan");
  EXPECT_EQ(seen[2], "back_off");
  EXPECT_EQ(seen.back(), "exhausted");
}

TEST(Replanner, SameSeedSameFlight) {
  auto fly = [] {
    Harness h;
    h.planner.addGoal(0, Eigen::Vector3d(10, 0, 1.5));
    std::vector<double> out;
    RigidBodyState body = hoverAt(Eigen::Vector3d(0, 0, 1.5), 0.0);
    for (int i = 0; i < 30; ++i) {
      const ReplannerOutput o = h.frame(body);
      const TrajectoryPoint p = o.trajectory.evaluate(h.stamp_ns * 1e-9);
      body.position_m = p.position_m;
      body.velocity_mps = p.velocity_mps;
      out.push_back(p.position_m.x());
    }
    return out;
  };
  EXPECT_EQ(fly(), fly());
}

// The example C++ planner behind the same interface flies toward the goal in open space and
// brakes in front of a wall.
TEST(LinePlanner, FliesTheLineOrBrakes) {
  LinePlanner planner;
  DepthPyramidPlannerParams p = missionParams(1.5);
  planner.configure(p, ReplannerParams(), baseFromCamera(), 1);
  const PinholeIntrinsics k = makeCamera(160, 120);
  std::vector<float> depth(k.width_px * k.height_px, 12.0f);
  planner.addGoal(0, Eigen::Vector3d(10, 0, 1.5));
  ReplannerFrame f;
  f.stamp_ns = 1'000'000'000;
  f.body = hoverAt(Eigen::Vector3d(0, 0, 1.5), 0.0);
  f.depth = view(depth, k);
  f.intrinsics = k;
  ReplannerOutput out = planner.plan(f);
  ASSERT_FALSE(out.fallback);
  EXPECT_GT(out.trajectory.evaluate(out.trajectory.endTime()).position_m.x(), 1.5);
  std::fill(depth.begin(), depth.end(), 1.0f);
  f.stamp_ns += 33'333'333;
  out = planner.plan(f);
  EXPECT_TRUE(out.fallback);
}

}  // namespace
}  // namespace agri_fly
