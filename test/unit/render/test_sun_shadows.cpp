// The sun's shadow map against closed-form shadows: a plate over the ground shadows exactly the
// ground points whose ray to the sun meets it, lit faces do not shadow themselves, and shadows
// change the colour image only.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "agri_fly/render/osmesa_renderer.h"
#include "analytic_meshes.h"

namespace agri_fly {
namespace {

constexpr PartId kGroundId = 1, kPlateId = 2;
const Eigen::Vector3f kSun = Eigen::Vector3f(0.3f, 0.2f, 0.9f).normalized();
// The plate: [-1, 1] x [-0.75, 0.75] x [2.0, 2.05] m.
const Eigen::Vector3f kPlateLo(-1.0f, -0.75f, 2.0f), kPlateHi(1.0f, 0.75f, 2.05f);

PinholeCameraParams camera() {
  PinholeCameraParams c;
  c.name = "shadow_test";
  c.width_px = 320;
  c.height_px = 240;
  EXPECT_TRUE(c.setHorizontalFov(70.0));
  c.far_m = c.view_distance_m;
  return c;
}

std::unique_ptr<OsmesaRenderer> plateOverGround(int shadow_map_size_px) {
  RendererParams p;
  p.sun_direction = kSun;
  p.shadow_map_size_px = shadow_map_size_px;
  auto r = std::make_unique<OsmesaRenderer>(p);
  r->setPartTypes({PartType::kGround, PartType::kGround, PartType::kStructure});
  r->addMesh(test::horizontalPlane(0.0f, 40.0f, kGroundId, {120, 120, 120}));
  r->addMesh(test::box(kPlateLo, kPlateHi, kPlateId, {200, 200, 200}));
  return r;
}

// Looking down at the plate's shadow (centred near (-0.67, -0.44, 0)) and the plate.
Eigen::Isometry3d downView() { return test::lookAt({-0.4, -6.0, 6.5}, {-0.4, -0.3, 0.0}); }

// Signed distance [m] of the ground point p's ray to the sun from the plate's edge, measured
// across the plate at its mid height: > 0 inside (shadowed), < 0 outside.
double shadowMargin(const Eigen::Vector3d& p) {
  const double mid_z = 0.5 * (kPlateLo.z() + kPlateHi.z());
  const Eigen::Vector3d q = p + (mid_z - p.z()) / kSun.z() * kSun.cast<double>();
  const double dx = std::min(q.x() - kPlateLo.x(), kPlateHi.x() - q.x());
  const double dy = std::min(q.y() - kPlateLo.y(), kPlateHi.y() - q.y());
  return std::min(dx, dy);
}

// One frame, two truths: the ground is dark exactly where its ray to the sun meets the plate, and
// the plate's sunlit top, which the map also holds, does not shadow itself.
TEST(SunShadows, TheGroundIsDarkWhereItsRayToTheSunMeetsThePlateAndTheLitTopIsNot) {
  const auto r = plateOverGround(2048);
  const PinholeCameraParams c = camera();
  const Eigen::Isometry3d pose = downView();
  const RenderedFrame f = r->render(c, pose);
  const RendererParams defaults;
  const double lit = 120.0 * (defaults.ambient + defaults.diffuse * kSun.z());
  const double shade = 120.0 * defaults.ambient;
  const double lit_top = std::min(255.0, 200.0 * (defaults.ambient + defaults.diffuse * kSun.z()));
  int shadowed = 0, open = 0, wrong = 0, top = 0, wrong_top = 0;
  for (int v = 0; v < c.height_px; ++v)
    for (int u = 0; u < c.width_px; ++u) {
      const std::size_t i = f.index(u, v);
      const Eigen::Vector3d p = pose * c.deproject(u, v, f.depth_m[i]);
      if (f.instance[i] == kPlateId && std::abs(p.z() - kPlateHi.z()) < 1e-3) {  // the top face
        ++top;
        if (std::abs(f.rgb[3 * i] - lit_top) > 2.0) ++wrong_top;
      }
      if (f.instance[i] != kGroundId) continue;
      const double margin = shadowMargin(p);
      // The plate's thickness and the filter's few millimetres blur the edge: judge only pixels
      // clearly on one side (the ray's crossing of the 5 cm slab moves 2 cm across).
      if (std::abs(margin) < 0.03) continue;
      const double expected = margin > 0 ? shade : lit;
      (margin > 0 ? shadowed : open)++;
      if (std::abs(f.rgb[3 * i] - expected) > 2.0) ++wrong;
    }
  EXPECT_GT(shadowed, 1000);
  EXPECT_GT(open, 10000);
  EXPECT_EQ(wrong, 0) << "of " << shadowed << " shadowed and " << open << " open ground pixels";
  EXPECT_GT(top, 1000);
  EXPECT_EQ(wrong_top, 0) << "of " << top << " pixels of the plate's top";
}

TEST(SunShadows, WithoutTheMapNothingIsShadowedAndDepthAndIdsNeverChange) {
  const auto shadowed = plateOverGround(2048), flat = plateOverGround(0);
  const PinholeCameraParams c = camera();
  const RenderedFrame a = shadowed->render(c, downView()), b = flat->render(c, downView());
  EXPECT_EQ(a.depth_m, b.depth_m);
  EXPECT_EQ(a.instance, b.instance);
  const RendererParams defaults;
  const double lit = 120.0 * (defaults.ambient + defaults.diffuse * kSun.z());
  int dark_a = 0, dark_b = 0;
  for (std::size_t i = 0; i < b.instance.size(); ++i) {
    if (b.instance[i] != kGroundId) continue;
    dark_a += a.rgb[3 * i] < lit - 10.0;
    dark_b += b.rgb[3 * i] < lit - 10.0;
  }
  EXPECT_GT(dark_a, 1000);
  EXPECT_EQ(dark_b, 0);
  // A pass for depth and ids alone (the navigation camera) draws no shadows and the same images.
  RenderRequest no_rgb;
  no_rgb.rgb = false;
  const RenderedFrame d = shadowed->render(c, downView(), no_rgb);
  EXPECT_EQ(d.depth_m, a.depth_m);
  EXPECT_EQ(d.instance, a.instance);
}

// A vertical quad between the camera and the sun, seen from its shaded side: a leaf takes
// diffuse x transmittance x |cos| of the sun on top of the ambient light, an opaque face none.
TEST(Lighting, ABacklitLeafTransmitsItsShareOfTheSunAndAnOpaqueFaceNone) {
  const Eigen::Vector3f sun = Eigen::Vector3f(1.0f, 0.0f, 1.0f).normalized();  // 45 deg up, along +x
  for (PartType type : {PartType::kLeaf, PartType::kStructure}) {
    RendererParams p;
    p.sun_direction = sun;
    p.shadow_map_size_px = 2048;
    OsmesaRenderer r(p);
    r.setPartTypes({PartType::kGround, type});
    TriangleMesh quad;  // the plane x = 3, its normal towards the sun's side (+x)
    test::addQuad(&quad, {3, -1, 0}, {3, 1, 0}, {3, 1, 2}, {3, -1, 2}, 1, {100, 180, 60});
    r.addMesh(quad);
    PinholeCameraParams c = camera();
    c.width_px = 64;
    c.height_px = 48;
    ASSERT_TRUE(c.setHorizontalFov(70.0));
    const RenderedFrame f = r.render(c, test::lookAt({0, 0, 1}, {3, 0, 1}));  // from -x: the shaded side
    const double transmitted = type == PartType::kLeaf ? p.leaf_transmittance * std::abs(sun.x()) : 0.0;
    const double expected_g = 180.0 * (p.ambient + p.diffuse * transmitted);
    const std::size_t centre = f.index(c.width_px / 2, c.height_px / 2);
    ASSERT_EQ(f.instance[centre], 1u);
    EXPECT_NEAR(f.rgb[3 * centre + 1], expected_g, 1.5) << (type == PartType::kLeaf ? "leaf" : "opaque");
  }
}

// The map holds the rest pose: a canopy that moves (any rig installed, here an idle one) is drawn
// without shadows, the same colour as with no map at all.
TEST(SunShadows, ASwayingSceneIsDrawnWithoutShadows) {
  const auto shadowed = plateOverGround(2048), flat = plateOverGround(0);
  PartRigTable rig;
  rig.slot_by_part_id = {0, 0, 1};  // the plate on slot 1
  shadowed->setPartRig(rig);
  shadowed->setPartMotion({Eigen::Isometry3f::Identity()}, 0.0);
  const PinholeCameraParams c = camera();
  EXPECT_EQ(shadowed->render(c, downView()).rgb, flat->render(c, downView()).rgb);
  shadowed->setPartRig(PartRigTable());  // no rig: shadows again
  const RenderedFrame still = shadowed->render(c, downView()), none = flat->render(c, downView());
  EXPECT_NE(still.rgb, none.rgb);
}

TEST(SunShadows, AMapSizeOutsideItsRangeIsAClearError) {
  RendererParams p;
  p.shadow_map_size_px = 16;
  EXPECT_NE(p.validate().find("shadow_map_size_px"), std::string::npos);
  p.shadow_map_size_px = 0;
  EXPECT_EQ(p.validate(), "");
  p.leaf_transmittance = 1.5f;
  EXPECT_NE(p.validate().find("leaf_transmittance"), std::string::npos);
}

}  // namespace
}  // namespace agri_fly
