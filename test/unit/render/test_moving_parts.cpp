// Moving parts on the GPU side: the vertex shader's rig (flutter, then the slot's rigid motion)
// against the same motion applied to the mesh on the CPU and rendered at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "agri_fly/render/osmesa_renderer.h"
#include "analytic_meshes.h"

namespace agri_fly {
namespace {

using test::lookAt;

PinholeCameraParams camera(int w, int h) {
  PinholeCameraParams c;
  c.name = "test";
  c.width_px = w;
  c.height_px = h;
  EXPECT_TRUE(c.setHorizontalFov(87.0));
  return c;
}

// A ground (part 1, at rest), a box on slot 1 (part 2), a leaf quad that flutters on slot 2
// (part 3) and a sphere that only flutters (part 4).
TriangleMesh smallScene() {
  TriangleMesh m = test::horizontalPlane(0.0f, 40.0f, 1);
  m.append(test::box({4.0f, -1.5f, 0.5f}, {4.6f, -0.9f, 1.4f}, 2));
  test::addQuad(&m, {4.0f, 0.2f, 1.0f}, {4.0f, 0.9f, 1.0f}, {4.0f, 0.9f, 1.6f}, {4.0f, 0.2f, 1.6f}, 3, {60, 140, 50});
  m.append(test::uvSphere({5.0f, 1.4f, 1.2f}, 0.3f, 24, 4));
  return m;
}

PartRigTable smallRig() {
  PartRigTable rig;
  rig.slot_by_part_id = {0, 0, 1, 2, 0};
  rig.flutter_by_part_id.resize(5);
  rig.flutter_by_part_id[3] = {{4.0f, 0.2f, 1.0f}, Eigen::Vector3f(0, 0, 1), 0.5f, 9.0f, 0.4f};
  rig.flutter_by_part_id[4] = {{5.0f, 1.4f, 1.6f}, Eigen::Vector3f(1, 0, 0), 0.35f, 5.0f, 1.1f};
  return rig;
}

std::vector<Eigen::Isometry3f> smallMotion() {
  Eigen::Isometry3f a = Eigen::Isometry3f::Identity(), b = Eigen::Isometry3f::Identity();
  a.linear() = Eigen::AngleAxisf(0.3f, Eigen::Vector3f(0, 1, 0)).toRotationMatrix();
  a.translation() = Eigen::Vector3f(0.1f, 0.35f, 0.0f) + Eigen::Vector3f(4.3f, -1.2f, 0.5f) -
                    a.linear() * Eigen::Vector3f(4.3f, -1.2f, 0.5f);
  b.linear() = Eigen::AngleAxisf(-0.4f, Eigen::Vector3f(1, 0, 0)).toRotationMatrix();
  b.translation() = Eigen::Vector3f(0.0f, 0.0f, 0.25f) + Eigen::Vector3f(4.0f, 0.5f, 1.0f) -
                    b.linear() * Eigen::Vector3f(4.0f, 0.5f, 1.0f);
  return {a, b};
}

// The motion of part `id` at t as the rig defines it, applied on the CPU.
TriangleMesh movedOnTheCpu(const TriangleMesh& mesh, const PartRigTable& rig,
                           const std::vector<Eigen::Isometry3f>& slots, float t) {
  TriangleMesh out;
  for (std::size_t tri = 0; tri < mesh.triangleCount(); ++tri) {
    const PartId id = mesh.triangle_part_ids[tri];
    Eigen::Isometry3f motion = Eigen::Isometry3f::Identity();
    if (id < rig.slot_by_part_id.size() && rig.slot_by_part_id[id] > 0) motion = slots[rig.slot_by_part_id[id] - 1];
    if (id < rig.flutter_by_part_id.size() && rig.flutter_by_part_id[id].amplitude_rad > 0.0f) {
      const PartRigTable::Flutter& f = rig.flutter_by_part_id[id];
      Eigen::Isometry3f flutter = Eigen::Isometry3f::Identity();
      flutter.linear() = Eigen::AngleAxisf(f.amplitude_rad * std::sin(f.omega_radps * t + f.phase_rad), f.axis).toRotationMatrix();
      flutter.translation() = f.base_m - flutter.linear() * f.base_m;
      motion = motion * flutter;
    }
    const int base = static_cast<int>(out.vertices_m.size());
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[tri][k];
      out.vertices_m.push_back(motion * mesh.vertices_m[v]);
      out.normals.push_back(motion.linear() * mesh.normals[v]);
      out.colors.push_back(mesh.colors[v]);
    }
    out.triangles.emplace_back(base, base + 1, base + 2);
    out.triangle_part_ids.push_back(id);
  }
  return out;
}

TEST(MovingParts, TheVertexShaderMovesEachPartAsItsRigSays) {
  const TriangleMesh scene = smallScene();
  const PartRigTable rig = smallRig();
  const std::vector<Eigen::Isometry3f> slots = smallMotion();
  PinholeCameraParams c = camera(240, 180);
  c.far_m = c.view_distance_m;
  const auto pose = lookAt({0, 0, 1.2}, {5, 0, 1.1});
  OsmesaRenderer gpu;
  gpu.addMesh(scene);
  const RenderedFrame rest = gpu.render(c, pose);
  gpu.setPartRig(rig);
  for (const float t : {0.0f, 0.37f, 2.9f}) {
    gpu.setPartMotion(slots, t);
    const RenderedFrame moved = gpu.render(c, pose);
    OsmesaRenderer cpu;
    cpu.addMesh(movedOnTheCpu(scene, rig, slots, t));
    const RenderedFrame truth = cpu.render(c, pose);
    int differ = 0, moving_px = 0, changed = 0;
    for (std::size_t i = 0; i < moved.instance.size(); ++i) {
      if (truth.instance[i] > 1) ++moving_px;
      if (moved.instance[i] != truth.instance[i]) {
        ++differ;
      } else if (truth.instance[i] != kNoPart) {
        EXPECT_NEAR(moved.depth_m[i], truth.depth_m[i], 1e-4f) << i;
      }
      changed += moved.instance[i] != rest.instance[i];
    }
    EXPECT_GT(moving_px, 800) << t;
    // Float rounding may flip a pixel on an edge, not more.
    EXPECT_LT(differ, moving_px / 200) << "t " << t;
    EXPECT_GT(changed, moving_px / 10) << "the parts moved (t " << t << ")";
  }
}

TEST(MovingParts, NoRigAnIdleRigAndARemovedRigAreTheRestPoseBitForBit) {
  const TriangleMesh scene = smallScene();
  PinholeCameraParams c = camera(160, 120);
  const auto pose = lookAt({0, 0, 1.2}, {5, 0, 1.1});
  OsmesaRenderer r;
  r.addMesh(scene);
  const RenderedFrame rest = r.render(c, pose);
  PartRigTable idle = smallRig();
  idle.flutter_by_part_id.clear();
  r.setPartRig(idle);  // every slot at rest until setPartMotion
  const RenderedFrame a = r.render(c, pose);
  r.setPartMotion({Eigen::Isometry3f::Identity(), Eigen::Isometry3f::Identity()}, 12.0);
  const RenderedFrame b = r.render(c, pose);
  r.setPartRig(PartRigTable());
  const RenderedFrame after = r.render(c, pose);
  for (const RenderedFrame* f : {&a, &b, &after}) {
    EXPECT_EQ(f->instance, rest.instance);
    EXPECT_EQ(f->rgb, rest.rgb);
    EXPECT_EQ(0, std::memcmp(f->depth_m.data(), rest.depth_m.data(), rest.depth_m.size() * sizeof(float)));
  }
}

int pixelsOf(const RenderedFrame& f, PartId id) {
  int n = 0;
  for (const PartId p : f.instance) n += p == id;
  return n;
}

// A part whose rest cell is outside the view but whose motion brings it in is drawn: culling
// bounds how far each state moves the cells' parts.
TEST(MovingParts, APartMovedIntoViewFromACulledCellIsDrawn) {
  OsmesaRenderer r;
  r.addMesh(test::horizontalPlane(0.0f, 40.0f, 1));
  r.addMesh(test::box({4.0f, 5.0f, 0.8f}, {4.4f, 5.4f, 1.2f}, 2));  // far left of a 87 deg view along +x
  PinholeCameraParams c = camera(160, 120);
  const auto pose = lookAt({0, 0, 1.0}, {5, 0, 1.0});
  EXPECT_EQ(pixelsOf(r.render(c, pose), 2), 0);
  PartRigTable rig;
  rig.slot_by_part_id = {0, 0, 1};
  r.setPartRig(rig);
  const std::size_t rest_triangles = r.render(c, pose).stats.triangles_drawn;
  Eigen::Isometry3f into_view = Eigen::Isometry3f::Identity();
  into_view.translation() = Eigen::Vector3f(0.0f, -5.2f, 0.0f);
  r.setPartMotion({into_view}, 0.0);
  const RenderedFrame moved = r.render(c, pose);
  EXPECT_GT(pixelsOf(moved, 2), 40);
  EXPECT_GT(moved.stats.triangles_drawn, rest_triangles) << "at rest the box is culled";
  // Turned into view about a joint 5 m away (a long branch's small angle): the same.
  Eigen::Isometry3f turned = Eigen::Isometry3f::Identity();
  turned.linear() = Eigen::AngleAxisf(-0.9f, Eigen::Vector3f::UnitZ()).toRotationMatrix();  // about the origin
  r.setPartMotion({turned}, 0.0);
  EXPECT_GT(pixelsOf(r.render(c, pose), 2), 40);
}

// The culling bound against no culling at all: many small parts on a grid of cells, each on its
// own slot or fluttering, moved by random rigid motions (turns about far joints included). Every
// image must be the unculled one, bit for bit, while culling still leaves cells out.
TEST(MovingParts, CullingUnderMotionDropsNothingVisible) {
  TriangleMesh scene = test::horizontalPlane(0.0f, 60.0f, 1);
  PartRigTable rig;
  rig.slot_by_part_id.assign(2, 0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  PartId id = 2;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j, ++id) {
      const Eigen::Vector3f lo(3.0f * i + 1.0f, 3.0f * j + 1.0f, 0.5f + 2.0f * unit(rng));
      scene.append(test::box(lo, lo + Eigen::Vector3f(0.3f, 0.3f, 0.3f), id));
      rig.slot_by_part_id.push_back(id % 3 == 0 ? 0u : static_cast<std::uint32_t>(id));
    }
  rig.flutter_by_part_id.resize(rig.slot_by_part_id.size());
  for (PartId p = 2; p < id; ++p)
    if (p % 2 == 0) {
      rig.flutter_by_part_id[p] = {Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitZ(), 0.6f, 7.0f, 0.3f * p};
    }
  // Each flutter turns about a corner of its own box.
  for (std::size_t t = 0; t < scene.triangleCount(); ++t) {
    const PartId p = scene.triangle_part_ids[t];
    if (p >= 2 && rig.flutter_by_part_id[p].amplitude_rad > 0.0f) {
      PartRigTable::Flutter& f = rig.flutter_by_part_id[p];
      f.base_m = scene.vertices_m[scene.triangles[t][0]];
    }
  }
  for (const bool pivots : {false, true}) {
  SCOPED_TRACE(pivots ? "pivots given (random points: the bound holds about any)" : "no pivots");
  if (pivots) {
    rig.slot_pivots_m.clear();
    for (std::uint32_t k = 0; k < rig.slotCount(); ++k)
      rig.slot_pivots_m.emplace_back(20.0f * unit(rng) - 10.0f, 20.0f * unit(rng) - 10.0f, 3.0f * unit(rng));
  }
  RendererParams culled_params, unculled_params;
  unculled_params.frustum_culling = false;
  unculled_params.level_of_detail = false;
  culled_params.level_of_detail = false;
  OsmesaRenderer culled(culled_params), unculled(unculled_params);
  culled.addMesh(scene);
  unculled.addMesh(scene);
  culled.setPartRig(rig);
  unculled.setPartRig(rig);
  PinholeCameraParams c = camera(160, 120);
  std::size_t fewer = 0;
  for (int frame = 0; frame < 12; ++frame) {
    std::vector<Eigen::Isometry3f> slots(rig.slotCount(), Eigen::Isometry3f::Identity());
    for (Eigen::Isometry3f& m : slots) {
      // A turn of up to 0.5 rad about a joint up to 8 m away, and a shift of up to 1.5 m.
      const Eigen::Vector3f axis = Eigen::Vector3f(unit(rng) - 0.5f, unit(rng) - 0.5f, unit(rng) - 0.5f).normalized();
      const Eigen::Vector3f joint(16.0f * unit(rng) - 8.0f, 16.0f * unit(rng) - 8.0f, 2.0f * unit(rng));
      m.linear() = Eigen::AngleAxisf(0.5f * unit(rng), axis).toRotationMatrix();
      m.translation() = joint - m.linear() * joint + 1.5f * Eigen::Vector3f(unit(rng) - 0.5f, unit(rng) - 0.5f, 0.0f);
    }
    const double t = 0.37 * frame;
    culled.setPartMotion(slots, t);
    unculled.setPartMotion(slots, t);
    const float yaw = 0.5f * frame;
    const auto pose = lookAt({0, 0, 1.2}, {std::cos(yaw), std::sin(yaw), 1.1});
    const RenderedFrame a = culled.render(c, pose), b = unculled.render(c, pose);
    ASSERT_EQ(a.instance, b.instance) << "frame " << frame;
    EXPECT_EQ(0, std::memcmp(a.depth_m.data(), b.depth_m.data(), a.depth_m.size() * sizeof(float))) << frame;
    fewer += a.stats.triangles_drawn < b.stats.triangles_drawn;
  }
  EXPECT_GE(fewer, 10u) << "culling must still leave cells out under motion";
  }
}

TEST(MovingParts, BadRigsAndMotionsAreClearErrors) {
  OsmesaRenderer r;
  r.addMesh(smallScene());
  PartRigTable rig = smallRig();
  rig.flutter_by_part_id.pop_back();
  EXPECT_THROW(r.setPartRig(rig), RenderError);
  rig = smallRig();
  rig.flutter_by_part_id[3].axis = Eigen::Vector3f(0, 0, 2);
  EXPECT_THROW(r.setPartRig(rig), RenderError);
  rig = smallRig();
  rig.flutter_by_part_id[4].base_m.y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(r.setPartRig(rig), RenderError);
  rig = smallRig();
  rig.slot_pivots_m = {Eigen::Vector3f::Zero()};  // two slots
  EXPECT_THROW(r.setPartRig(rig), RenderError);
  rig.slot_pivots_m = {Eigen::Vector3f::Zero(), Eigen::Vector3f(0, std::nanf(""), 0)};
  EXPECT_THROW(r.setPartRig(rig), RenderError);
  r.setPartRig(smallRig());
  EXPECT_THROW(r.setPartMotion({Eigen::Isometry3f::Identity()}, 0.0), RenderError);  // two slots
  std::vector<Eigen::Isometry3f> slots = smallMotion();
  slots[1].translation().x() = std::numeric_limits<float>::infinity();
  EXPECT_THROW(r.setPartMotion(slots, 0.0), RenderError);
  EXPECT_THROW(r.setPartMotion(smallMotion(), std::numeric_limits<double>::quiet_NaN()), RenderError);
}

}  // namespace
}  // namespace agri_fly
