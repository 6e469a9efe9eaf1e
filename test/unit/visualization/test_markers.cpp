// The marker geometry against closed forms (pinhole back-projection, a rest-to-rest plan) and the
// scene's meshes counted directly.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "../scene/scene_test_support.h"
#include "agri_fly/visualization/part_markers.h"
#include "agri_fly/visualization/planner_markers.h"
#include "agri_fly/visualization/scene_markers.h"

namespace agri_fly {
namespace {

PinholeIntrinsics camera() {
  PinholeIntrinsics k;
  k.fx_px = 100.0;
  k.fy_px = 80.0;
  k.cx_px = 50.0;
  k.cy_px = 40.0;
  k.width_px = 100;
  k.height_px = 80;
  return k;
}

Eigen::Isometry3d cameraPose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.0, -2.0, 3.0);
  return T;
}

DepthPyramid pyramid(int u_min, int u_max, int v_min, int v_max, double depth_m) {
  DepthPyramid p;
  p.u_min = u_min;
  p.u_max = u_max;
  p.v_min = v_min;
  p.v_max = v_max;
  p.base_depth_m = depth_m;
  return p;
}

TEST(PlannerMarkers, PyramidEdgesBackProjectThePixelCorners) {
  const PinholeIntrinsics k = camera();
  const Eigen::Isometry3d T = cameraPose();
  const std::vector<DepthPyramid> pyramids = {pyramid(10, 29, 20, 39, 4.0), pyramid(0, 99, 0, 79, 2.5)};
  const std::vector<Eigen::Vector3d> points = pyramidEdges(T, k, pyramids);
  ASSERT_EQ(points.size(), 32u);
  for (std::size_t n = 0; n < pyramids.size(); ++n) {
    const DepthPyramid& p = pyramids[n];
    // The corners in pixel edges, in order round the base: (u_min, v_min), (u_max, v_min), ...
    const double us[4] = {p.u_min - 0.5, p.u_max + 0.5, p.u_max + 0.5, p.u_min - 0.5};
    const double vs[4] = {p.v_min - 0.5, p.v_min - 0.5, p.v_max + 0.5, p.v_max + 0.5};
    for (int i = 0; i < 4; ++i) {
      const std::size_t at = 16 * n + 4 * i;
      EXPECT_LT((points[at] - T.translation()).norm(), 1e-12);  // apex: the camera centre
      EXPECT_LT((points[at + 1] - points[at + 2]).norm(), 1e-12);  // the edge to the next corner starts here
      // Back in the camera frame the corner projects to its pixel corner, at the base depth.
      for (const Eigen::Vector3d& world : {points[at + 1], points[at + 3]})
        EXPECT_NEAR((T.inverse() * world).z(), p.base_depth_m, 1e-12);
      const Eigen::Vector3d c = T.inverse() * points[at + 1];
      EXPECT_NEAR(k.fx_px * c.x() / c.z() + k.cx_px, us[i], 1e-9);
      EXPECT_NEAR(k.fy_px * c.y() / c.z() + k.cy_px, vs[i], 1e-9);
      EXPECT_LT((points[at + 3] - points[16 * n + 4 * ((i + 1) % 4) + 1]).norm(), 1e-12);
    }
    // The base is a (u_max - u_min + 1) z / fx by (v_max - v_min + 1) z / fy rectangle.
    const double w = (p.u_max - p.u_min + 1) * p.base_depth_m / k.fx_px;
    const double h = (p.v_max - p.v_min + 1) * p.base_depth_m / k.fy_px;
    const double sides[4] = {w, h, w, h};
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR((points[16 * n + 4 * i + 3] - points[16 * n + 4 * i + 2]).norm(), sides[i], 1e-9) << i;
  }
  EXPECT_TRUE(pyramidEdges(T, k, {}).empty());
}

TEST(PlannerMarkers, ChosenPlanAndSampledCandidates) {
  MinJerkPrimitive plan;
  const Eigen::Vector3d start(0.1, -0.2, 0.0), end(1.0, 0.5, 6.0);
  plan.reset(start, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -9.81));
  plan.setGoalPosition(end);
  plan.setGoalVelocity(Eigen::Vector3d::Zero());
  plan.setGoalAcceleration(Eigen::Vector3d::Zero());
  plan.generate(3.0);
  PlannerMarkerInputs in;
  in.world_from_camera = cameraPose();
  in.intrinsics = camera();
  in.pyramids = {pyramid(10, 29, 20, 39, 4.0)};
  in.candidates = {{Eigen::Vector3d(0, 0, 3), 1.0, 0}, {Eigen::Vector3d(1, 0, 3), 1.0, 1},
                   {Eigen::Vector3d(0, 1, 3), 1.0, 2}, {Eigen::Vector3d(1, 1, 3), 1.0, 3}};
  in.start_m = start;
  in.trajectory = &plan;
  in.trajectory_samples = 11;
  const std::vector<MarkerGeometry> markers = plannerMarkers(in);
  ASSERT_EQ(markers.size(), 3u);
  EXPECT_EQ(markers[0].ns, "pyramids");
  EXPECT_EQ(markers[0].shape, MarkerShape::kLineList);
  EXPECT_EQ(markers[0].points.size(), 16u);

  const MarkerGeometry& chosen = markers[1];
  EXPECT_EQ(chosen.ns, "chosen");
  EXPECT_EQ(chosen.shape, MarkerShape::kLineStrip);
  ASSERT_EQ(chosen.points.size(), 11u);
  EXPECT_LT((chosen.points.front() - in.world_from_camera * start).norm(), 1e-9);
  EXPECT_LT((chosen.points.back() - in.world_from_camera * end).norm(), 1e-9);
  // Rest to rest along a line: the minimum-jerk blend s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5.
  const double tau = 0.3, s = 10 * std::pow(tau, 3) - 15 * std::pow(tau, 4) + 6 * std::pow(tau, 5);
  EXPECT_LT((chosen.points[3] - in.world_from_camera * (start + s * (end - start))).norm(), 1e-9);
  EXPECT_GT(chosen.color.g, chosen.color.r);  // green: a real plan

  const MarkerGeometry& sampled = markers[2];
  EXPECT_EQ(sampled.ns, "sampled");
  ASSERT_EQ(sampled.points.size(), 8u);
  ASSERT_EQ(sampled.colors.size(), 8u);
  for (std::size_t i = 0; i < in.candidates.size(); ++i) {
    EXPECT_LT((sampled.points[2 * i] - in.world_from_camera * start).norm(), 1e-12);
    EXPECT_LT((sampled.points[2 * i + 1] - in.world_from_camera * in.candidates[i].end_m).norm(), 1e-12);
    EXPECT_EQ(sampled.colors[2 * i].r, sampled.colors[2 * i + 1].r);
  }
  EXPECT_EQ(sampled.colors[0].r, sampled.colors[2].r);  // cost and input rejections look alike: grey
  EXPECT_EQ(sampled.colors[0].r, sampled.colors[0].g);
  EXPECT_GT(sampled.colors[4].r, sampled.colors[4].g);  // collision: red
  EXPECT_GT(sampled.colors[6].g, sampled.colors[6].r);  // collision-free: green

  in.fallback = true;
  in.pyramids.clear();
  in.candidates.clear();
  const std::vector<MarkerGeometry> fallback = plannerMarkers(in);
  EXPECT_GT(fallback[1].color.r, fallback[1].color.g);  // red: the braking fallback
  EXPECT_TRUE(fallback[0].points.empty());  // nothing to draw: the markers are deleted
  EXPECT_TRUE(fallback[2].points.empty());
}

Scene smallScene(const PlantFactory& factory) { return test_support::smallTrellisScene(factory, "markers"); }

TEST(SceneMarkers, OneTriangleListPerChunkColouredByPartType) {
  test_support::StickModels models;
  const Scene scene = smallScene(models.factory());
  for (const bool leaves : {true, false}) {
    SceneMarkerParams params;
    params.leaves = leaves;
    params.max_triangles = 0;
    const SceneMarkers markers = sceneMarkers(scene, params);
    // Counted directly: the lightest LOD of each chunk, leaves left out when asked.
    long expected = 0;
    for (const SceneChunk& chunk : scene.chunks()) {
      const TriangleMesh& mesh = chunk.lods.back();
      for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
        if (leaves || scene.part(mesh.triangle_part_ids[t]).type != PartType::kLeaf) ++expected;
    }
    EXPECT_EQ(markers.triangles, expected);
    EXPECT_FALSE(markers.truncated);
    long drawn = 0;
    std::set<int> ids;
    bool leaf_colour = false;
    for (const MarkerGeometry& m : markers.markers) {
      EXPECT_EQ(m.shape, MarkerShape::kTriangleList);
      EXPECT_TRUE(m.ns == "plants" || m.ns == "fixtures") << m.ns;
      EXPECT_TRUE(ids.insert(m.id).second);
      ASSERT_EQ(m.points.size() % 3, 0u);
      ASSERT_EQ(m.colors.size(), m.points.size());
      drawn += static_cast<long>(m.points.size() / 3);
      const Rgba leaf = partTypeColor(PartType::kLeaf);
      for (const Rgba& c : m.colors) leaf_colour = leaf_colour || (c.r == leaf.r && c.g == leaf.g && c.b == leaf.b);
    }
    EXPECT_EQ(drawn, expected);
    EXPECT_EQ(leaf_colour, leaves);
    EXPECT_EQ(ids.size(), scene.chunks().size());  // every chunk has triangles here
  }
}

TEST(SceneMarkers, TheTriangleBudgetStopsBeforeTheChunkThatWouldPassIt) {
  test_support::StickModels models;
  const Scene scene = smallScene(models.factory());
  ASSERT_GE(scene.chunks().size(), 2u);
  const long first = static_cast<long>(scene.chunks()[0].lods.back().triangleCount());
  const long second = static_cast<long>(scene.chunks()[1].lods.back().triangleCount());
  SceneMarkerParams params;
  params.max_triangles = first + second - 1;
  const SceneMarkers markers = sceneMarkers(scene, params);
  EXPECT_TRUE(markers.truncated);
  ASSERT_EQ(markers.markers.size(), 1u);
  EXPECT_EQ(markers.triangles, first);
}

TEST(SceneMarkers, PartTypesHaveDistinctColours) {
  std::set<std::tuple<float, float, float>> colours;
  for (int t = 0; t < kPartTypeCount; ++t) {
    const Rgba c = partTypeColor(static_cast<PartType>(t));
    EXPECT_EQ(c.a, 1.0f);
    colours.insert({c.r, c.g, c.b});
  }
  EXPECT_EQ(colours.size(), static_cast<std::size_t>(kPartTypeCount));
}

}  // namespace
}  // namespace agri_fly

namespace agri_fly {
namespace {

// Parts at poses of their own: each marker's points lie where the part's pose and size put them.
TEST(PartMarkers, FruitOctahedraBladeRectanglesAndStemSegmentsAtThePartsPoses) {
  const Eigen::Quaternionf turn(Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()));
  Part fruit;
  fruit.type = PartType::kFruit;
  fruit.position_m = {1, 2, 3};
  fruit.orientation = turn;
  fruit.size_m = {0.04f, 0.04f, 0.06f};
  Part leaf;
  leaf.type = PartType::kLeaf;
  leaf.position_m = {-1, 0, 2};
  leaf.orientation = turn;
  leaf.size_m = {0.02f, 0.08f, 0.0f};
  Part branch;
  branch.type = PartType::kBranch;
  branch.position_m = {0, 0, 1};
  branch.orientation = turn;
  branch.size_m = {0.02f, 0.02f, 0.5f};
  const std::vector<MarkerGeometry> m = partMarkers({fruit, leaf, branch});
  ASSERT_EQ(m.size(), 2u);
  const MarkerGeometry &faces = m[0], &lines = m[1];
  EXPECT_EQ(faces.shape, MarkerShape::kTriangleList);
  EXPECT_EQ(lines.shape, MarkerShape::kLineList);
  ASSERT_EQ(faces.points.size(), 8u * 3 + 6);
  ASSERT_EQ(lines.points.size(), 2u);
  const Eigen::Matrix3d R = turn.cast<double>().toRotationMatrix();
  // The octahedron's corners are the fruit's centre plus or minus its half extents along its axes.
  for (int i = 0; i < 24; ++i) {
    const Eigen::Vector3d local = R.transpose() * (faces.points[i] - fruit.position_m.cast<double>());
    const Eigen::Vector3d half = 0.5 * fruit.size_m.cast<double>();
    EXPECT_NEAR(local.cwiseAbs().cwiseQuotient(half).sum(), 1.0, 1e-6);  // one axis at +-1, the others 0
    EXPECT_EQ(faces.colors[i].r, partTypeColor(PartType::kFruit).r);
  }
  // The blade spans its width across and its length along from the attachment point.
  double along_max = 0;
  for (int i = 24; i < 30; ++i) {
    const Eigen::Vector3d local = R.transpose() * (faces.points[i] - leaf.position_m.cast<double>());
    EXPECT_NEAR(std::abs(local.x()), 0.01, 1e-6);
    EXPECT_NEAR(local.z(), 0.0, 1e-6);
    along_max = std::max(along_max, local.y());
  }
  EXPECT_NEAR(along_max, 0.08, 1e-6);
  EXPECT_TRUE(lines.points[0].isApprox(branch.position_m.cast<double>()));
  EXPECT_NEAR((lines.points[1] - lines.points[0]).norm(), 0.5, 1e-6);
  EXPECT_NEAR((lines.points[1] - lines.points[0]).normalized().dot(R.col(2)), 1.0, 1e-9);
  // No parts: both markers empty (publishing them deletes what they drew).
  const std::vector<MarkerGeometry> none = partMarkers({});
  ASSERT_EQ(none.size(), 2u);
  EXPECT_TRUE(none[0].points.empty() && none[1].points.empty());
}

}  // namespace
}  // namespace agri_fly
