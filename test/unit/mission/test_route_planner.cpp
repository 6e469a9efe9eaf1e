// The route layer on analytic layouts: rows of canopy disks, a gap, a wall.
#include <gtest/gtest.h>

#include <cmath>

#include "agri_fly/mission/mission_spec.h"
#include "agri_fly/mission/route_planner.h"

using namespace agri_fly;

namespace {

// Rows along +x at y = 0, spacing, 2 spacing ...; plants every 5 m from x = 0 to 45, canopy radius
// `radius`, 0-5 m tall; `missing` leaves one plant out of the middle row.
std::vector<LayoutFootprint> orchard(int rows, double spacing, double radius, int missing = -1) {
  std::vector<LayoutFootprint> out;
  for (int r = 0; r < rows; ++r)
    for (int i = 0; i < 10; ++i) {
      if (r == rows / 2 && i == missing) continue;
      LayoutFootprint f;
      f.center_m = Eigen::Vector2d(5.0 * i, spacing * r);
      f.radius_m = radius;
      f.z_min_m = 0.0;
      f.z_max_m = 5.0;
      f.what = "plant";
      out.push_back(f);
    }
  return out;
}

// Every piece of the route keeps the clearance (sampled densely) and the heights stay in range.
void expectClear(const RoutePlanner& planner, const Eigen::Vector3d& a, const std::vector<Eigen::Vector3d>& goals,
                 const Eigen::Vector3d& b) {
  std::vector<Eigen::Vector3d> pts{a};
  pts.insert(pts.end(), goals.begin(), goals.end());
  pts.push_back(b);
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    for (int k = 0; k <= 200; ++k) {
      const Eigen::Vector3d x = pts[i] + (pts[i + 1] - pts[i]) * (k / 200.0);
      EXPECT_GE(planner.clearance(x.head<2>(), x.z()), planner.params().clearance_m - 1e-6) << x.transpose();
    }
}

}  // namespace

TEST(RoutePlanner, StraightAlleyNeedsNoInsertedGoals) {
  const RoutePlanner planner(orchard(3, 6.7, 2.5), RoutePlannerParams());
  const auto r = planner.route(Eigen::Vector3d(-4, 3.35, 1.5), Eigen::Vector3d(40, 3.35, 1.5));
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->empty());
}

TEST(RoutePlanner, RowSwitchGoesRoundTheRowEnd) {
  const RoutePlanner planner(orchard(3, 6.7, 2.5), RoutePlannerParams());
  const Eigen::Vector3d a(40, 3.35, 1.5), b(40, 10.05, 1.5);  // across the middle row at x = 40
  const auto r = planner.route(a, b);
  ASSERT_TRUE(r);
  ASSERT_FALSE(r->empty());
  // Past the row's last plant (x = 45, canopy to 47.5, plus clearance).
  double max_x = 0;
  for (const Eigen::Vector3d& g : *r) max_x = std::max(max_x, g.x());
  EXPECT_GT(max_x, 47.5 + 0.6 - 0.2);
  expectClear(planner, a, *r, b);
}

TEST(RoutePlanner, CrossesThroughAGapWhereOneIs) {
  // The middle row misses its plant at x = 20: a 5 m gap between canopies.
  const RoutePlanner planner(orchard(3, 6.7, 2.5, 4), RoutePlannerParams());
  const Eigen::Vector3d a(20, 3.35, 1.5), b(20, 10.05, 1.5);
  const auto r = planner.route(a, b);
  ASSERT_TRUE(r);
  for (const Eigen::Vector3d& g : *r) EXPECT_LT(std::abs(g.x() - 20.0), 3.0) << "went round the row instead";
  expectClear(planner, a, *r, b);
}

TEST(RoutePlanner, HeightsFollowTheLegAndBandsFilterFootprints) {
  std::vector<LayoutFootprint> layout = orchard(3, 6.7, 2.5);
  const RoutePlanner planner(layout, RoutePlannerParams());
  const auto r = planner.route(Eigen::Vector3d(40, 3.35, 1.0), Eigen::Vector3d(40, 10.05, 2.0));
  ASSERT_TRUE(r && !r->empty());
  for (const Eigen::Vector3d& g : *r) {
    EXPECT_GE(g.z(), 1.0);
    EXPECT_LE(g.z(), 2.0);
  }
  // Plants 0-5 m tall do not block a leg flown at 8 m.
  EXPECT_TRUE(planner.route(Eigen::Vector3d(40, 3.35, 8), Eigen::Vector3d(40, 10.05, 8))->empty());
}

TEST(RoutePlanner, ImpossibleLegIsRefusedNamingTheWaypoint) {
  std::vector<LayoutFootprint> layout = orchard(3, 6.7, 2.5);
  LayoutFootprint shed;  // a building standing where waypoint 1 is
  shed.shape = LayoutFootprint::Shape::kBox;
  shed.center_m = Eigen::Vector2d(10, 10.05);
  shed.half_size_m = Eigen::Vector2d(5, 5);
  shed.z_max_m = 5;
  shed.what = "shed";
  layout.push_back(shed);
  const RoutePlanner planner(layout, RoutePlannerParams());
  MissionSpec m;
  m.waypoints = {{Eigen::Vector3d(10, 3.35, 1.5), {}, 0, 0, false}, {Eigen::Vector3d(10, 10.05, 1.5), {}, 0, 0, false}};
  const MissionRoute route = planner.routeMission(m, Eigen::Vector3d(-4, 3.35, 1.5));
  EXPECT_EQ(route.problem.rfind("waypoints[1]: no route", 0), 0u) << route.problem;
  // An alley narrower than the vehicle plus margin: canopies leave 0.8 m, the clearance needs 1.2 m.
  const RoutePlanner narrow(orchard(3, 6.7, 2.95), RoutePlannerParams());
  std::string why;
  EXPECT_FALSE(narrow.route(Eigen::Vector3d(-8, 3.35, 1.5), Eigen::Vector3d(40, 3.35, 1.5), &why));
  EXPECT_NE(why.find("narrower than the vehicle"), std::string::npos) << why;
}

TEST(RoutePlanner, InvalidParamsAreRejected) {
  RoutePlannerParams p;
  p.clearance_m = -1;
  EXPECT_THROW(RoutePlanner({}, p), std::invalid_argument);
}
