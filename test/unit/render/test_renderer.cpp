// Renderer against closed-form geometry and a brute-force ray caster.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "agri_fly/common/random.h"
#include "agri_fly/render/osmesa_renderer.h"
#include "analytic_meshes.h"

namespace agri_fly {
namespace {

using test::lookAt;

PinholeCameraParams camera(int w = 320, int h = 240, double hfov_deg = 87.0) { return test::pinholeCamera(w, h, hfov_deg); }

// Optical-axis depth of the ray through pixel (u, v) hitting the plane z = height (world).
double analyticPlaneDepth(const PinholeCameraParams& c, const Eigen::Isometry3d& pose, double u, double v,
                          double height) {
  const Eigen::Vector3d d_opt = c.deproject(u, v, 1.0);  // z = 1 along the axis
  const Eigen::Vector3d d = pose.linear() * d_opt;
  const double s = (height - pose.translation().z()) / d.z();
  return s > 0 ? s : std::numeric_limits<double>::infinity();
}

TEST(Renderer, CreatesCoreProfileContext) {
  OsmesaRenderer r;
  EXPECT_NE(r.glDescription().find("Core Profile"), std::string::npos) << r.glDescription();
}

TEST(Renderer, PlaneSeenStraightDownHasExactDepthUpTo10m) {
  OsmesaRenderer r;
  r.addMesh(test::horizontalPlane(0.0f, 400.0f, 1));
  PinholeCameraParams c = camera();
  for (double height : {0.4, 1.0, 3.7, 9.99}) {
    const auto pose = lookAt({0, 0, height}, {0.001, 0, 0});  // straight down
    const RenderedFrame f = r.render(c, pose);
    double worst = 0.0;
    for (float z : f.depth_m) {
      ASSERT_TRUE(std::isfinite(z));
      worst = std::max(worst, std::fabs(z - height));
    }
    EXPECT_LT(worst, 1e-3) << "height " << height;
  }
}

TEST(Renderer, ObliquePlaneDepthMatchesRayPlaneIntersectionAndIsInfBeyondRange) {
  OsmesaRenderer r;
  r.addMesh(test::horizontalPlane(0.0f, 400.0f, 7));
  PinholeCameraParams c = camera(256, 192);
  const auto pose = lookAt({0, 0, 1.5}, {4.0, 1.0, 0.2});
  const RenderedFrame f = r.render(c, pose);
  int checked = 0, beyond_checked = 0;
  for (int v = 0; v < c.height_px; ++v) {
    for (int u = 0; u < c.width_px; ++u) {
      const double truth = analyticPlaneDepth(c, pose, u, v, 0.0);
      const float z = f.depth_m[f.index(u, v)];
      if (truth < c.far_m - 0.01 && truth > c.near_m + 0.01) {
        ASSERT_TRUE(std::isfinite(z)) << u << "," << v << " truth " << truth;
        EXPECT_NEAR(z, truth, 1e-3) << u << "," << v;
        ++checked;
      } else if (truth > c.far_m + 0.01) {
        EXPECT_EQ(z, std::numeric_limits<float>::infinity()) << u << "," << v << " truth " << truth;  // REP 117: no return
        ++beyond_checked;
      }
    }
  }
  EXPECT_GT(checked, 10000);
  EXPECT_GT(beyond_checked, 1000);
}

TEST(Renderer, SphereDepthWithin1mmOfClosedForm) {
  OsmesaRenderer r;
  const Eigen::Vector3d center(6.0, 0.3, 1.0);
  const double radius = 1.2;
  r.addMesh(test::uvSphere(center.cast<float>(), static_cast<float>(radius), 384, 3));
  PinholeCameraParams c = camera(200, 150, 60.0);
  const auto pose = lookAt({0, 0, 1.0}, center);
  const RenderedFrame f = r.render(c, pose);
  int checked = 0;
  for (int v = 0; v < c.height_px; ++v) {
    for (int u = 0; u < c.width_px; ++u) {
      const Eigen::Vector3d d = pose.linear() * c.rayDirection(u, v);
      const Eigen::Vector3d oc = pose.translation() - center;
      const double b = oc.dot(d), disc = b * b - (oc.squaredNorm() - radius * radius);
      // Skip the silhouette, where the tessellated outline and the true sphere differ.
      if (disc < 0.05 * radius * radius) continue;
      const double s = -b - std::sqrt(disc);
      const double truth = s * c.rayDirection(u, v).z();
      const float z = f.depth_m[f.index(u, v)];
      ASSERT_TRUE(std::isfinite(z));
      EXPECT_NEAR(z, truth, 1e-3);
      EXPECT_EQ(f.instance[f.index(u, v)], 3u);
      ++checked;
    }
  }
  EXPECT_GT(checked, 2000);
}

TEST(Renderer, BoxDepthMatchesSlabIntersectionNear10m) {
  OsmesaRenderer r;
  const Eigen::Vector3d lo(8.5, -1.0, 0.0), hi(9.5, 1.0, 2.0);
  r.addMesh(test::box(lo.cast<float>(), hi.cast<float>(), 5));
  PinholeCameraParams c = camera(160, 120, 40.0);
  const auto pose = lookAt({0.5, -2.0, 2.5}, (lo + hi) / 2);
  const RenderedFrame f = r.render(c, pose);
  int checked = 0;
  for (int v = 0; v < c.height_px; ++v) {
    for (int u = 0; u < c.width_px; ++u) {
      const Eigen::Vector3d d = pose.linear() * c.rayDirection(u, v);
      const Eigen::Vector3d o = pose.translation();
      double t0 = 0.0, t1 = 1e9;
      for (int k = 0; k < 3; ++k) {
        const double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
        t0 = std::max(t0, std::min(a, b));
        t1 = std::min(t1, std::max(a, b));
      }
      if (t1 - t0 < 0.02) continue;  // misses, or grazes an edge
      const double truth = t0 * c.rayDirection(u, v).z();
      const float z = f.depth_m[f.index(u, v)];
      ASSERT_TRUE(std::isfinite(z)) << u << "," << v;
      EXPECT_NEAR(z, truth, 1e-3);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(Renderer, KnownPointsProjectToThePixelsTheIntrinsicsPredict) {
  // Off-centre principal point and non-square pixels catch any convention slip (half pixel, y flip).
  // Each marker is a square parallel to the image plane, so its image is an exact axis-aligned
  // square around project(center); the pixels covered are exactly those whose centres lie inside.
  PinholeCameraParams c;
  c.width_px = 300;
  c.height_px = 200;
  c.fx_px = 260.0;
  c.fy_px = 240.0;
  c.cx_px = 140.25;
  c.cy_px = 110.75;
  OsmesaRenderer r;
  Random rng(11);
  const Eigen::Isometry3d pose = lookAt({1, 2, 1.5}, {6, 1, 1.2});
  struct Marker {
    Eigen::Vector3d center_w;
    double half_u_px, half_v_px;
  };
  std::vector<Marker> markers;
  PartId id = 1;
  for (int gu = 0; gu < 5; ++gu) {
    for (int gv = 0; gv < 3; ++gv, ++id) {
      const double u = 30 + 60 * gu + rng.uniform(-8, 8), v = 35 + 65 * gv + rng.uniform(-8, 8);
      const double z = rng.uniform(2.0, 8.0), half_m = z * rng.uniform(6.0, 12.0) / c.fx_px;
      const Eigen::Vector3d p = c.deproject(u, v, z);
      TriangleMesh m;
      const Eigen::Vector3d corners[4] = {p + Eigen::Vector3d(-half_m, -half_m, 0), p + Eigen::Vector3d(half_m, -half_m, 0),
                                          p + Eigen::Vector3d(half_m, half_m, 0), p + Eigen::Vector3d(-half_m, half_m, 0)};
      test::addQuad(&m, (pose * corners[0]).cast<float>(), (pose * corners[1]).cast<float>(),
                    (pose * corners[2]).cast<float>(), (pose * corners[3]).cast<float>(), id, {250, 250, 0});
      r.addMesh(m);
      markers.push_back({pose * p, half_m * c.fx_px / z, half_m * c.fy_px / z});
    }
  }
  const RenderedFrame f = r.render(c, pose);
  int exact_edges = 0;
  for (PartId k = 1; k < id; ++k) {
    int min_u = 1 << 20, max_u = -1, min_v = 1 << 20, max_v = -1;
    for (int v = 0; v < c.height_px; ++v) {
      for (int u = 0; u < c.width_px; ++u) {
        if (f.instance[f.index(u, v)] != k) continue;
        min_u = std::min(min_u, u);
        max_u = std::max(max_u, u);
        min_v = std::min(min_v, v);
        max_v = std::max(max_v, v);
      }
    }
    const Marker& m = markers[k - 1];
    const Eigen::Vector2d uv = c.project(pose.inverse() * m.center_w);
    const double edges[4] = {uv.x() - m.half_u_px, uv.x() + m.half_u_px, uv.y() - m.half_v_px, uv.y() + m.half_v_px};
    const int got[4] = {min_u, max_u, min_v, max_v};
    for (int e = 0; e < 4; ++e) {
      const double frac = edges[e] - std::floor(edges[e]);
      if (frac < 0.01 || frac > 0.99) continue;  // a pixel centre on the edge: either answer is right
      const int expected = (e % 2 == 0) ? static_cast<int>(std::ceil(edges[e])) : static_cast<int>(std::floor(edges[e]));
      EXPECT_EQ(got[e], expected) << "marker " << k << " edge " << e << " at " << edges[e];
      ++exact_edges;
    }
  }
  EXPECT_GT(exact_edges, 50);
}

test::BruteHit nearest(const std::vector<TriangleMesh>& meshes, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  test::BruteHit best;
  for (const auto& m : meshes) {
    const auto h = test::bruteRaycast(m, o, d);
    if (h.distance < best.distance) best = h;
  }
  return best;
}

TEST(Renderer, InstanceIdsEqualThePartABruteForceRayCastHits) {
  Random rng(5);
  std::vector<TriangleMesh> meshes;
  meshes.push_back(test::horizontalPlane(0.0f, 60.0f, 1));
  PartId id = 2;
  for (int i = 0; i < 14; ++i, ++id) {
    const Eigen::Vector3f p(rng.uniform(2, 9), rng.uniform(-4, 4), rng.uniform(0.2, 2.5));
    if (i % 2) {
      meshes.push_back(test::uvSphere(p, rng.uniform(0.1, 0.6), 24, id));
    } else {
      const Eigen::Vector3f half(rng.uniform(0.1, 0.5), rng.uniform(0.1, 0.5), rng.uniform(0.1, 0.8));
      meshes.push_back(test::box(p - half, p + half, id));
    }
  }
  OsmesaRenderer r;
  for (const auto& m : meshes) r.addMesh(m);
  PinholeCameraParams c = camera(160, 120);
  const auto pose = lookAt({0, 0, 1.4}, {6, 0, 1.0});
  const RenderedFrame f = r.render(c, pose);
  int mismatches = 0, hits = 0;
  for (int v = 0; v < c.height_px; ++v) {
    for (int u = 0; u < c.width_px; ++u) {
      const Eigen::Vector3d dir_opt = c.rayDirection(u, v);
      const auto hit = nearest(meshes, pose.translation(), pose.linear() * dir_opt);
      const PartId expected = hit.distance <= c.view_distance_m ? hit.part : kNoPart;
      const PartId got = f.instance[f.index(u, v)];
      if (got != expected) {
        ++mismatches;
        continue;
      }
      if (expected != kNoPart) {
        ++hits;
        const double depth = hit.distance * dir_opt.z();
        if (depth >= c.near_m && depth <= c.far_m) {
          EXPECT_NEAR(f.depth_m[f.index(u, v)], depth, 1e-3);
        }
      }
    }
  }
  EXPECT_GT(hits, 8000);
  // Only pixel centres within float rounding of a shared edge may disagree.
  EXPECT_LE(mismatches, 3) << "of " << c.width_px * c.height_px;
}

TEST(Renderer, RgbDepthAndInstanceAreAligned) {
  OsmesaRenderer r;
  r.addMesh(test::box({3, -0.5f, 0}, {4, 0.5f, 1}, 2, {200, 40, 40}));
  r.addMesh(test::uvSphere({5, 1.5f, 1}, 0.5f, 32, 3, {40, 40, 200}));
  PinholeCameraParams c = camera(200, 150);
  c.far_m = c.view_distance_m;
  const auto pose = lookAt({0, 0, 0.8}, {4, 0.5, 0.7});
  const RenderedFrame f = r.render(c, pose);
  const Rgb8 sky = RendererParams().sky_color;
  int object_px = 0;
  for (std::size_t i = 0; i < f.instance.size(); ++i) {
    const bool is_sky = f.rgb[3 * i] == sky.r && f.rgb[3 * i + 1] == sky.g && f.rgb[3 * i + 2] == sky.b;
    EXPECT_EQ(f.instance[i] == kNoPart, is_sky) << i;
    EXPECT_EQ(f.instance[i] == kNoPart, f.depth_m[i] == std::numeric_limits<float>::infinity()) << i;
    if (f.instance[i] == 2) {
      EXPECT_GT(f.rgb[3 * i], f.rgb[3 * i + 2]);  // the red box is red
      ++object_px;
    }
    if (f.instance[i] == 3) {
      EXPECT_GT(f.rgb[3 * i + 2], f.rgb[3 * i]);
    }
  }
  EXPECT_GT(object_px, 500);
}

TEST(Renderer, OutOfRangeDepthIsSignedInfAndStillOccludes) {
  OsmesaRenderer r;
  r.addMesh(test::horizontalPlane(0.0f, 100.0f, 1));  // 0.2 m below the camera: closer than near_m
  r.addMesh(test::horizontalPlane(-5.0f, 100.0f, 2));
  PinholeCameraParams c = camera(64, 48);
  const auto pose = lookAt({0, 0, 0.2}, {0.001, 0, -1});
  const RenderedFrame f = r.render(c, pose);
  for (std::size_t i = 0; i < f.instance.size(); ++i) {
    EXPECT_EQ(f.instance[i], 1u);
    EXPECT_EQ(f.depth_m[i], -std::numeric_limits<float>::infinity());  // REP 117: too near
  }
  // Beyond far_m (10 m) but within view_distance_m: instance and colour, no depth.
  OsmesaRenderer far_renderer;
  far_renderer.addMesh(test::horizontalPlane(0.0f, 100.0f, 4));
  const RenderedFrame g = far_renderer.render(c, lookAt({0, 0, 12.0}, {0.001, 0, 0}));
  for (std::size_t i = 0; i < g.instance.size(); ++i) {
    EXPECT_EQ(g.instance[i], 4u);
    EXPECT_EQ(g.depth_m[i], std::numeric_limits<float>::infinity());  // REP 117: no return within range
  }
}

TEST(Renderer, CullingDrawsFewerTrianglesAndChangesNoPixel) {
  RendererParams culled_params, full_params;
  full_params.frustum_culling = false;
  OsmesaRenderer culled(culled_params), full(full_params);
  PartId id = 1;
  for (int gx = -10; gx <= 10; ++gx) {
    for (int gy = -10; gy <= 10; ++gy, ++id) {
      const auto m = test::uvSphere({gx * 6.0f, gy * 6.0f, 1.0f}, 1.0f, 16, id);
      culled.addMesh(m);
      full.addMesh(m);
    }
  }
  PinholeCameraParams c = camera(160, 120);
  c.view_distance_m = 40.0;
  const auto pose = lookAt({0, 3, 1}, {10, 3, 1});
  const RenderedFrame a = culled.render(c, pose), b = full.render(c, pose);
  EXPECT_EQ(a.instance, b.instance);
  EXPECT_EQ(b.stats.chunks_drawn, 441u);
  EXPECT_LT(a.stats.chunks_drawn, 441u / 4);
  EXPECT_LT(a.stats.triangles_drawn, b.stats.triangles_drawn / 4);
  EXPECT_GT(a.stats.chunks_drawn, 10u);
}

TEST(Renderer, LevelOfDetailSwitchesByDistanceAndKeepsIds) {
  OsmesaRenderer r;
  const Eigen::Vector3f center(0, 0, 1);
  const std::vector<TriangleMesh> lods = {test::uvSphere(center, 0.5f, 64, 9), test::uvSphere(center, 0.5f, 12, 9)};
  r.addChunk(lods[0].bounds(), lods, {5.0f, 1e9f});
  PinholeCameraParams c = camera(96, 72);
  const RenderedFrame near = r.render(c, lookAt({-3, 0, 1}, {0, 0, 1}));
  const RenderedFrame far = r.render(c, lookAt({-12, 0, 1}, {0, 0, 1}));
  EXPECT_EQ(near.stats.triangles_drawn, lods[0].triangleCount());
  EXPECT_EQ(far.stats.triangles_drawn, lods[1].triangleCount());
  int far_px = 0;
  for (PartId id : far.instance) {
    EXPECT_TRUE(id == 9u || id == kNoPart);
    far_px += id == 9u;
  }
  EXPECT_GT(far_px, 10);
}

TEST(Renderer, LevelOfDetailIsChosenPerCellWithinAChunkAndKeepsIds) {
  // One chunk: a row of 12 spheres 1.5 m apart along x, each well inside a 2 m grid cell, with a
  // fine and a coarse LOD switching at 5 m. Seen along the row from beside its start, the spheres
  // whose cell is nearer than 5 m are drawn fine and the others coarse; a per-chunk choice would
  // draw the whole row fine (the chunk's nearest point is about 1 m away).
  std::vector<TriangleMesh> lods(2);
  std::vector<float> x_of_sphere;
  for (int i = 0; i < 12; ++i) {
    const float x = 1.2f + 1.5f * i;
    x_of_sphere.push_back(x);
    lods[0].append(test::uvSphere({x, 0.7f, 1.0f}, 0.3f, 24, 100 + i));
    lods[1].append(test::uvSphere({x, 0.7f, 1.0f}, 0.3f, 8, 100 + i));
  }
  const std::size_t fine = test::uvSphere({0, 0, 0}, 0.3f, 24, 1).triangleCount();
  const std::size_t coarse = test::uvSphere({0, 0, 0}, 0.3f, 8, 1).triangleCount();
  RendererParams params;
  params.thinned_lods.clear();
  OsmesaRenderer r(params);
  r.addChunk(lods[0].bounds(), lods, {5.0f, 1e9f});
  PinholeCameraParams c = camera(160, 120, 60.0);
  c.view_distance_m = 40.0;
  const Eigen::Vector3d eye(-2.0, -1.0, 1.0);
  const auto pose = lookAt(eye, {9, 0.7, 1});
  const RenderedFrame f = r.render(c, pose);
  // Truth: the distance from the eye to each sphere's 2 m grid cube (x, y, z cells of its centre).
  std::size_t expected = 0, fine_spheres = 0;
  for (float x : x_of_sphere) {
    const Eigen::Vector3f lo(2.0f * std::floor(x / 2.0f), 0.0f, 0.0f);
    const Eigen::AlignedBox3f cube(lo, lo + Eigen::Vector3f(2, 2, 2));
    const bool near = cube.exteriorDistance(eye.cast<float>()) <= 5.0f;
    expected += near ? fine : coarse;
    fine_spheres += near;
  }
  EXPECT_EQ(f.stats.triangles_drawn, expected);
  EXPECT_GT(fine_spheres, 1u);
  EXPECT_LT(fine_spheres, 12u);
  std::set<PartId> seen;
  for (PartId id : f.instance) {
    if (id == kNoPart) continue;
    EXPECT_TRUE(id >= 100 && id < 112) << id;
    seen.insert(id);
  }
  EXPECT_GE(seen.size(), 6u);  // near and far spheres are both in the image, with their ids
  // Without level of detail every sphere is fine, with the same ids where visible.
  RenderRequest exact;
  exact.full_detail = true;
  EXPECT_EQ(r.render(c, pose, exact).stats.triangles_drawn, 12 * fine);
}

TEST(Renderer, ACellWhoseGridCubeIsNearerThanItsChunkIsStillDrawn) {
  // The sphere's chunk box starts 0.4 m from the camera, but its 2 m grid cube contains the
  // camera: the cell's LOD (by its cube) is the fine one, nearer than the chunk's own.
  const std::vector<TriangleMesh> lods = {test::uvSphere({1.6f, 0.7f, 1.0f}, 0.3f, 24, 7),
                                          test::uvSphere({1.6f, 0.7f, 1.0f}, 0.3f, 8, 7)};
  RendererParams params;
  params.thinned_lods.clear();
  OsmesaRenderer r(params);
  r.addChunk(lods[0].bounds(), lods, {0.2f, 1e9f});
  const RenderedFrame f = r.render(camera(96, 72), lookAt({0.9, 0.7, 1.0}, {1.6, 0.7, 1.0}));
  EXPECT_EQ(f.stats.triangles_drawn, lods[0].triangleCount());
  int px = 0;
  for (PartId id : f.instance) px += id == 7u;
  EXPECT_GT(px, 1000);
}

TEST(Renderer, FlushingWhileDrawingChangesNoPixel) {
  Random rng(5);
  TriangleMesh m;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3f c(rng.uniform(2, 12), rng.uniform(-3, 3), rng.uniform(0, 3));
    m.append(test::uvSphere(c, static_cast<float>(rng.uniform(0.05, 0.4)), 10, 1 + i));
  }
  RendererParams once, often;
  once.raster_flush_triangles = 0;
  often.raster_flush_triangles = 1;  // after every cell
  OsmesaRenderer a(once), b(often);
  a.addMesh(m);
  b.addMesh(m);
  const PinholeCameraParams c = camera(160, 120);
  const auto pose = lookAt({0, 0, 1.5}, {8, 0, 1.5});
  const RenderedFrame fa = a.render(c, pose), fb = b.render(c, pose);
  EXPECT_EQ(fa.rgb, fb.rgb);
  EXPECT_EQ(fa.instance, fb.instance);
  ASSERT_EQ(fa.depth_m.size(), fb.depth_m.size());
  for (std::size_t i = 0; i < fa.depth_m.size(); ++i) {
    ASSERT_EQ(fa.depth_m[i], fb.depth_m[i]) << i;  // no NaN without sensor effects
  }
  EXPECT_GT(fa.stats.triangles_drawn, 10000u);
}

TEST(Renderer, VerticesSharedAcrossPartsKeepEachTrianglesId) {
  // Two triangles of different parts sharing an edge's vertices.
  TriangleMesh m;
  m.vertices_m = {{2, -1, -1}, {2, 1, -1}, {2, 1, 1}, {2, -1, 1}};
  m.normals.assign(4, Eigen::Vector3f(-1, 0, 0));
  m.colors.assign(4, Rgb8{128, 128, 128});
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.triangle_part_ids = {21, 22};
  OsmesaRenderer r;
  r.addMesh(m);
  PinholeCameraParams c = camera(64, 64, 40.0);
  const RenderedFrame f = r.render(c, lookAt({0, 0, 0}, {1, 0, 0}));
  int a = 0, b = 0;
  for (int v = 0; v < 64; ++v)
    for (int u = 0; u < 64; ++u) {
      const PartId id = f.instance[f.index(u, v)];
      // Triangle 21 (0,1,2) covers world z < y; optical u grows toward -y and v toward -z, so v > u.
      if (v > u + 1) {
        EXPECT_EQ(id, 21u) << u << "," << v;
      }
      if (u > v + 1) {
        EXPECT_EQ(id, 22u) << u << "," << v;
      }
      a += id == 21u;
      b += id == 22u;
    }
  EXPECT_GT(a, 1500);
  EXPECT_GT(b, 1500);
}

TEST(RendererErrors, BadCameraAndBadChunksAreClearErrors) {
  OsmesaRenderer r;
  PinholeCameraParams c = camera();
  c.width_px = 0;
  try {
    r.render(c, Eigen::Isometry3d::Identity());
    FAIL() << "zero resolution accepted";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("resolution 0x240"), std::string::npos) << e.what();
  }
  c = camera();
  c.far_m = 0.1;
  EXPECT_THROW(r.render(c, Eigen::Isometry3d::Identity()), RenderError);
  c = camera();
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_THROW(r.render(c, bad), RenderError);
  PinholeCameraParams wide = camera();
  EXPECT_FALSE(wide.setHorizontalFov(180.0));
  wide.fx_px = 0.5;  // ~179.7 deg
  EXPECT_NE(wide.validate().find("field of view"), std::string::npos) << wide.validate();
  const auto m = test::horizontalPlane(0, 1, 1);
  EXPECT_THROW(r.addChunk(m.bounds(), {m, m}, {1.0f}), RenderError);
  EXPECT_THROW(r.addChunk(m.bounds(), {m, m}, {5.0f, 1.0f}), RenderError);
  TriangleMesh broken = m;
  broken.triangle_part_ids.pop_back();
  EXPECT_THROW(r.addMesh(broken), RenderError);
}

TEST(RendererErrors, UnavailableContextIsAClearError) {
  RendererParams p;
  p.gl_major_version = 9;
  p.gl_minor_version = 9;
  try {
    OsmesaRenderer r(p);
    FAIL() << "a GL 9.9 context cannot exist";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("OSMesa could not create an OpenGL 9.9 core-profile context"), std::string::npos)
        << e.what();
  }
  p.gl_major_version = 2;
  p.gl_minor_version = 1;
  EXPECT_THROW(OsmesaRenderer r(p), RenderError);
}

}  // namespace
}  // namespace agri_fly

namespace agri_fly {
namespace {

TEST(RendererLod, ThinnedLeavesKeepIdsFruitAndCoverWithFewerTriangles) {
  // A "crown" of 3000 leaf quads and 40 fruit spheres, seen from afar.
  Random rng(9);
  TriangleMesh crown;
  std::vector<PartType> types{PartType::kGround};
  for (int i = 0; i < 3000; ++i) {
    const PartId id = static_cast<PartId>(types.size());
    types.push_back(PartType::kLeaf);
    const Eigen::Vector3f c(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(1, 4));
    const Eigen::Vector3f a = rng.gaussian3(1).normalized().cast<float>() * 0.05f;
    const Eigen::Vector3f b = a.cross(rng.gaussian3(1).cast<float>()).normalized() * 0.03f;
    test::addQuad(&crown, c - a - b, c + a - b, c + a + b, c - a + b, id, {50, 130, 50});
  }
  std::vector<PartId> fruit_ids;
  for (int i = 0; i < 40; ++i) {
    const PartId id = static_cast<PartId>(types.size());
    types.push_back(PartType::kFruit);
    fruit_ids.push_back(id);
    crown.append(test::uvSphere(Eigen::Vector3f(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(1, 4)),
                                0.04f, 8, id));
  }
  const std::size_t fruit_triangles = crown.triangleCount() - 6000;
  const TriangleMesh thin = thinLeaves(crown, types, 0.25f);
  EXPECT_EQ(thin.validate(), "");
  std::size_t leaf_triangles = 0, kept_fruit = 0;
  for (PartId id : thin.triangle_part_ids) {
    (types[id] == PartType::kLeaf ? leaf_triangles : kept_fruit) += 1;
  }
  EXPECT_EQ(kept_fruit, fruit_triangles);
  EXPECT_NEAR(leaf_triangles / 6000.0, 0.25, 0.03);  // binomial: sd ~0.8 %

  RendererParams params;
  params.thinned_lods = {{20.0f, 0.25f}};
  OsmesaRenderer r(params);
  r.setPartTypes(types);
  r.addMesh(crown);
  PinholeCameraParams c;
  c.width_px = 256;
  c.height_px = 192;
  c.setHorizontalFov(20.0);
  c.view_distance_m = 60.0;
  const auto pose = test::lookAt({-25, 0, 2.5}, {0, 0, 2.5});
  const RenderedFrame far = r.render(c, pose);
  RenderRequest exact;
  exact.full_detail = true;
  const RenderedFrame full = r.render(c, pose, exact);
  EXPECT_EQ(full.stats.triangles_drawn, crown.triangleCount());
  EXPECT_EQ(far.stats.triangles_drawn, octahedralFruit(thin, types).triangleCount());  // octahedral_fruit: true
  int covered_far = 0, covered_full = 0;
  for (std::size_t i = 0; i < far.instance.size(); ++i) {
    covered_far += far.instance[i] != kNoPart;
    covered_full += full.instance[i] != kNoPart;
    if (far.instance[i] != kNoPart) {
      EXPECT_LT(far.instance[i], types.size());
    }
  }
  // Area-preserving enlargement: the crown covers about as many pixels (overlaps differ).
  EXPECT_NEAR(static_cast<double>(covered_far) / covered_full, 1.0, 0.2);
  EXPECT_GT(covered_full, 2000);
}

TEST(RendererLod, OctahedralFruitKeepsIdsOtherPartsAndCoverage) {
  Random rng(4);
  TriangleMesh mesh;
  std::vector<PartType> types{PartType::kGround};
  std::size_t other_triangles = 0;
  for (int i = 0; i < 30; ++i) {
    const PartId id = static_cast<PartId>(types.size());
    const bool fruit = i % 3 != 0;
    types.push_back(fruit ? PartType::kFruit : PartType::kLeaf);
    const Eigen::Vector3f c(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(1, 3));
    const TriangleMesh part = test::uvSphere(c, static_cast<float>(rng.uniform(0.03, 0.06)), 16, id);
    if (!fruit) other_triangles += part.triangleCount();
    mesh.append(part);
  }
  const TriangleMesh oct = octahedralFruit(mesh, types);
  EXPECT_EQ(oct.validate(), "");
  std::map<PartId, int> triangles_of;
  for (PartId id : oct.triangle_part_ids) ++triangles_of[id];
  EXPECT_EQ(triangles_of.size(), 30u);  // every part is still there, with its id
  std::size_t others = 0;
  for (const auto& kv : triangles_of) {
    if (types[kv.first] == PartType::kFruit) {
      EXPECT_EQ(kv.second, 8);
    } else {
      others += kv.second;
    }
  }
  EXPECT_EQ(others, other_triangles);
  // Outward winding: every face normal points away from its fruit's centre.
  for (std::size_t t = 0; t < oct.triangleCount(); ++t) {
    if (types[oct.triangle_part_ids[t]] != PartType::kFruit) continue;
    const Eigen::Vector3f a = oct.vertices_m[oct.triangles[t][0]], b = oct.vertices_m[oct.triangles[t][1]],
                          c = oct.vertices_m[oct.triangles[t][2]];
    Eigen::AlignedBox3f box;
    for (std::size_t k = 0; k < oct.triangleCount(); ++k) {
      if (oct.triangle_part_ids[k] != oct.triangle_part_ids[t]) continue;
      for (int j = 0; j < 3; ++j) box.extend(oct.vertices_m[oct.triangles[k][j]]);
    }
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3.0f - box.center()), 0.0f);
  }
  // From afar the octahedra cover about the pixels of the spheres (averaged over the fruits).
  RendererParams params;
  params.thinned_lods.clear();
  OsmesaRenderer spheres(params), octahedra(params);
  spheres.addMesh(mesh);
  octahedra.addMesh(oct);
  PinholeCameraParams c;
  c.width_px = 320;
  c.height_px = 240;
  c.setHorizontalFov(12.0);
  c.view_distance_m = 60.0;
  const auto pose = lookAt({-14, 0.3, 2}, {0, 0, 2});
  std::map<PartId, int> px_sphere, px_oct;
  for (PartId id : spheres.render(c, pose).instance) px_sphere[id] += 1;
  for (PartId id : octahedra.render(c, pose).instance) px_oct[id] += 1;
  double sphere_fruit = 0, oct_fruit = 0;
  for (const auto& kv : px_sphere) {
    if (kv.first != kNoPart && types[kv.first] == PartType::kFruit) sphere_fruit += kv.second;
  }
  for (const auto& kv : px_oct) {
    if (kv.first != kNoPart && types[kv.first] == PartType::kFruit) oct_fruit += kv.second;
  }
  EXPECT_GT(sphere_fruit, 300);
  EXPECT_NEAR(oct_fruit / sphere_fruit, 1.0, 0.2);
}

}  // namespace
}  // namespace agri_fly
