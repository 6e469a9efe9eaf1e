// A swaying almond tree as the renderer draws it: at several instants of a gust, the instance id
// under each fruit's moved centre (the pose the scene's ground truth gives, CanopySway::transformOf)
// is that fruit, and most fruit have left their rest pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "agri_fly/plants/plant_factory.h"
#include "agri_fly/render/scene_adapter.h"
#include "agri_fly/render/sway_rig.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/sway/canopy_sway.h"
#include "analytic_meshes.h"

namespace agri_fly {
namespace {

// A row of `count` almond trees on a ground `ground_m` across.
Scene almondRow(int count, float ground_m) {
  PlantFactory factory(std::string(AGRI_FLY_SOURCE_DIR) + "/models");
  SceneParams params;
  params.name = "almond_row";
  PlantBlockParams block;
  block.species = {{"almond", 1.0}};
  block.plants_per_row = count;
  params.blocks = {block};
  params.ground.size_m = {ground_m, ground_m};
  return Scene(params, factory);
}

// 6 m/s toward +y with 30 % turbulence and one gust of 5 m/s from `gust_start_s` for 4 s.
WindParams gustyWind(double gust_start_s) {
  WindParams wind;
  wind.speed_mps = 6.0;
  wind.direction_deg = 90.0;
  wind.canopy_height_m = 4.0;
  wind.turbulence_intensity = 0.3;
  wind.gusts.push_back(WindGust{gust_start_s, 4.0, 5.0, 0.0, true});
  return wind;
}

TEST(SwayRender, FruitIdsFollowTheirMovedPosesThroughAGust) {
  const Scene scene = almondRow(1, 12.0f);
  // Across the camera's view: the fruit swing sideways in the image.
  const CanopySway sway(scene.parts(), SwayParams(), gustyWind(2.0), 7);
  ASSERT_TRUE(sway.moving());

  OsmesaRenderer renderer;
  uploadScene(scene, &renderer);
  renderer.setPartRig(swayRig(sway));
  PinholeCameraParams camera;
  camera.name = "test";
  camera.width_px = 640;
  camera.height_px = 480;
  ASSERT_TRUE(camera.setHorizontalFov(87.0));
  // 2.5 m from the trunk at crown height, looking at it.
  const Eigen::Isometry3d pose = test::lookAt({-2.5, 0.0, 2.2}, {0.0, 0.0, 2.3});
  RenderRequest fruit_only;
  fruit_only.part_type_mask = RenderRequest::maskOf(PartType::kFruit);
  fruit_only.full_detail = true;
  const Eigen::Isometry3d optical_T_world = pose.inverse();
  std::vector<Eigen::Isometry3f> scratch;
  int checked_total = 0;
  for (const double t : {3.0, 4.1, 5.3}) {
    setSwayMotion(sway, t, &renderer, &scratch);
    const RenderedFrame frame = renderer.render(camera, pose, fruit_only);
    int in_view = 0, matched = 0, left_rest_pixel = 0, matched_after_leaving = 0;
    for (const Part& p : scene.parts()) {
      if (p.type != PartType::kFruit) continue;
      const Eigen::Vector3f moved = sway.transformOf(p.id, t) * p.position_m;
      const Eigen::Vector3d c = optical_T_world * moved.cast<double>(), r = optical_T_world * p.position_m.cast<double>();
      if (c.z() < 0.5) continue;
      const int u = static_cast<int>(std::lround(camera.fx_px * c.x() / c.z() + camera.cx_px));
      const int v = static_cast<int>(std::lround(camera.fy_px * c.y() / c.z() + camera.cy_px));
      const int ur = static_cast<int>(std::lround(camera.fx_px * r.x() / r.z() + camera.cx_px));
      const int vr = static_cast<int>(std::lround(camera.fy_px * r.y() / r.z() + camera.cy_px));
      if (u < 0 || v < 0 || u >= camera.width_px || v >= camera.height_px) continue;
      ++in_view;
      const bool here = frame.instance[frame.index(u, v)] == p.id;
      matched += here;
      // Moved farther than a fruit's image radius (~3 px): only a moved render puts it here.
      if (std::hypot(u - ur, v - vr) > 4.0) {
        ++left_rest_pixel;
        matched_after_leaving += here;
      }
    }
    checked_total += in_view;
    ASSERT_GT(in_view, 20) << "t " << t;
    // A fruit nearer the camera can cover another's centre: nearly all, not all.
    EXPECT_GT(matched, 0.9 * in_view) << "t " << t << ": " << matched << " of " << in_view;
    std::printf("t %.1f s: %d fruit in view, %d under their moved centres, %d moved > 4 px\n", t, in_view, matched,
                left_rest_pixel);
    EXPECT_GT(left_rest_pixel, in_view / 10) << "t " << t << ": the gust moves the fruit";
    EXPECT_GT(matched_after_leaving, 0.9 * left_rest_pixel) << "t " << t;
  }
  EXPECT_GT(checked_total, 60);
}

// Evaluating only the plants a view can show gives the images of the full update: three almond
// trees in a row and a camera turning round beside them through a gust, some trees out of view at
// times (their modes keep an earlier state).
TEST(SwayRender, EvaluatingOnlyThePlantsInViewChangesNoPixel) {
  const Scene scene = almondRow(3, 30.0f);
  ASSERT_EQ(scene.plants().size(), 3u);
  const CanopySway sway(scene.parts(), SwayParams(), gustyWind(1.0), 11);
  ASSERT_TRUE(sway.moving());
  OsmesaRenderer full, lazy;
  uploadScene(scene, &full);
  uploadScene(scene, &lazy);
  const PartRigTable rig = swayRig(sway);
  full.setPartRig(rig);
  lazy.setPartRig(rig);
  const std::vector<Eigen::AlignedBox3f> drawn = drawnPlantBounds(scene, lazy);
  for (const SceneChunk& chunk : scene.chunks())
    EXPECT_TRUE(drawn.at(chunk.plant_id).contains(chunk.bounds)) << "plant " << chunk.plant_id;
  EXPECT_THROW(lazy.chunkBounds(scene.chunks().size()), std::out_of_range);
  SwayMotionForViews for_views(sway, scene.parts(), drawn);
  EXPECT_EQ(for_views.plantsMoving(), 3u);
  PinholeCameraParams camera;
  camera.name = "test";
  camera.width_px = 320;
  camera.height_px = 240;
  ASSERT_TRUE(camera.setHorizontalFov(87.0));
  const Eigen::Vector3d first = scene.plants().front().world_bounds.center().cast<double>();
  const Eigen::Vector3d last = scene.plants().back().world_bounds.center().cast<double>();
  std::vector<Eigen::Isometry3f> scratch;
  int fewer = 0;
  for (int i = 0; i < 8; ++i) {
    const double t = 0.6 * i;
    // Beside the row's first tree, 3 m to its side, turning round once: looking away from the
    // row, the other trees are behind the camera.
    const Eigen::Vector3d along = (last - first).normalized(), side(-along.y(), along.x(), 0.0);
    const Eigen::Vector3d eye = first - 1.0 * along + 3.0 * side + Eigen::Vector3d(0, 0, 0.2);
    const double turn = 2.0 * M_PI * i / 8.0;
    const Eigen::Vector3d look = std::cos(turn) * along - std::sin(turn) * side;
    const Eigen::Isometry3d pose = test::lookAt(eye, eye + look);
    setSwayMotion(sway, t, &full, &scratch);
    for_views.apply(t, {{camera, pose}}, &lazy);
    fewer += for_views.plantsEvaluated() < for_views.plantsMoving();
    std::printf("frame %d: %zu of %zu plants evaluated\n", i, for_views.plantsEvaluated(), for_views.plantsMoving());
    const RenderedFrame a = full.render(camera, pose), b = lazy.render(camera, pose);
    ASSERT_EQ(a.instance, b.instance) << "frame " << i;
    EXPECT_EQ(a.rgb, b.rgb) << "frame " << i;
  }
  EXPECT_GE(fewer, 2) << "some frames must leave a plant out, or nothing is tested";
}

}  // namespace
}  // namespace agri_fly
