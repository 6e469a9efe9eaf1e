// Canopy cover against the Beer-Lambert law: looking up through a random (turbid) canopy of leaf
// area index L, the fraction of sky a ray sees is P(v) = exp(-G(v) L / cos(zenith)), with G(v) the
// mean projection of unit leaf area on the plane normal to v (Monsi & Saeki 1953; Nilson 1971;
// Campbell & Norman 1998, ch. 15). The leaves are the almond generator's own, with the species'
// shapes, sizes and leaf angle distribution: L and G come from their triangles, and the sky
// fraction from the renderer's instance image. An orchard's crowns are clumped, so the test builds
// the random canopy Beer-Lambert describes from the same leaves (docs/renderer.md, "Canopy cover").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "agri_fly/plants/plant_factory.h"
#include "agri_fly/render/osmesa_renderer.h"
#include "agri_fly/scene/scene.h"

namespace agri_fly {
namespace {

struct Leaf {
  std::vector<Eigen::Vector3f> corners;  // three per triangle, world frame of the tree [m]
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  double area_m2 = 0.0;
};

// Every leaf of one generated almond tree, as triangles.
std::vector<Leaf> almondLeaves() {
  PlantFactory factory(std::string(AGRI_FLY_SOURCE_DIR) + "/models");
  SceneParams params;
  params.name = "one_almond";
  PlantBlockParams block;
  block.species = {{"almond", 1.0}};
  params.blocks = {block};
  const Scene scene(params, factory);
  std::map<PartId, Leaf> by_part;
  for (const SceneChunk& chunk : scene.chunks()) {
    if (chunk.plant_id == 0) continue;
    const TriangleMesh& mesh = chunk.lods[0];
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
      const PartId id = mesh.triangle_part_ids[t];
      if (scene.part(id).type != PartType::kLeaf) continue;
      Leaf& leaf = by_part[id];
      const Eigen::Vector3f a = mesh.vertices_m[mesh.triangles[t][0]], b = mesh.vertices_m[mesh.triangles[t][1]],
                            c = mesh.vertices_m[mesh.triangles[t][2]];
      leaf.corners.insert(leaf.corners.end(), {a, b, c});
      leaf.area_m2 += 0.5 * static_cast<double>((b - a).cross(c - a).norm());
    }
  }
  std::vector<Leaf> leaves;
  for (auto& [id, leaf] : by_part) {
    for (const Eigen::Vector3f& p : leaf.corners) leaf.centroid += p / static_cast<float>(leaf.corners.size());
    leaves.push_back(std::move(leaf));
  }
  return leaves;
}

// A slab `width_m` square and `height_m` deep from z = bottom_m, filled with copies of `leaves`
// (each turned about the vertical by a random angle, centred at a uniform random point) up to leaf
// area index `lai`. Returns the mesh (one part id per copy) and fills `g_of` with the canopy's G
// function: G(v) = sum_i a_i |n_i . v| / sum_i a_i over the copies' triangles.
TriangleMesh randomCanopy(const std::vector<Leaf>& leaves, double lai, float width_m, float bottom_m, float height_m,
                          std::uint32_t seed, std::vector<std::pair<Eigen::Vector3d, double>>* facets) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_int_distribution<std::size_t> pick(0, leaves.size() - 1);
  TriangleMesh mesh;
  double area = 0.0;
  PartId id = 1;
  const double target = lai * width_m * width_m;
  while (area < target) {
    const Leaf& leaf = leaves[pick(rng)];
    const Eigen::Matrix3f turn = Eigen::AngleAxisf(6.2831853f * unit(rng), Eigen::Vector3f::UnitZ()).toRotationMatrix();
    const Eigen::Vector3f at(width_m * (unit(rng) - 0.5f), width_m * (unit(rng) - 0.5f), bottom_m + height_m * unit(rng));
    for (std::size_t k = 0; k + 2 < leaf.corners.size(); k += 3) {
      const int base = static_cast<int>(mesh.vertices_m.size());
      Eigen::Vector3f p[3];
      for (int j = 0; j < 3; ++j) p[j] = at + turn * (leaf.corners[k + j] - leaf.centroid);
      const Eigen::Vector3f n = (p[1] - p[0]).cross(p[2] - p[0]);
      for (int j = 0; j < 3; ++j) {
        mesh.vertices_m.push_back(p[j]);
        mesh.normals.push_back(n.normalized());
        mesh.colors.push_back({60, 140, 50});
      }
      mesh.triangles.emplace_back(base, base + 1, base + 2);
      mesh.triangle_part_ids.push_back(id);
      facets->emplace_back(n.cast<double>().normalized(), 0.5 * n.cast<double>().norm());
    }
    area += leaf.area_m2;
    ++id;
  }
  return mesh;
}

double gFunction(const std::vector<std::pair<Eigen::Vector3d, double>>& facets, const Eigen::Vector3d& v) {
  double projected = 0.0, total = 0.0;
  for (const auto& [n, a] : facets) {
    projected += a * std::abs(n.dot(v));
    total += a;
  }
  return projected / total;
}

// The sky fraction of one random canopy seen from below, and the law's for it.
struct SkyFraction {
  double measured = 0.0, expected = 0.0, g_zenith = 0.0;
};

SkyFraction skyThroughRandomCanopy(const std::vector<Leaf>& leaves, double lai, std::uint32_t seed) {
  // The camera 1 m below a slab 1.5 m deep, looking straight up with a 90 deg view: the steepest
  // ray (55 deg at the corners) leaves the slab's top 3.6 m off centre, inside its 10 m width.
  const float width = 10.0f, bottom = 3.0f, height = 1.5f;
  PinholeCameraParams camera;
  camera.name = "up";
  camera.width_px = 200;
  camera.height_px = 200;
  EXPECT_TRUE(camera.setHorizontalFov(90.0));
  camera.far_m = camera.view_distance_m;
  Eigen::Isometry3d world_T_optical = Eigen::Isometry3d::Identity();  // optical z = world up
  world_T_optical.translation() = Eigen::Vector3d(0.0, 0.0, bottom - 1.0);
  std::vector<std::pair<Eigen::Vector3d, double>> facets;
  OsmesaRenderer renderer;
  renderer.addMesh(randomCanopy(leaves, lai, width, bottom, height, seed, &facets));
  const RenderedFrame frame = renderer.render(camera, world_T_optical);
  // The law per pixel ray, averaged over the image, against the sky pixels. G changes slowly
  // with direction: it is evaluated once per 10 x 10 block of pixels.
  SkyFraction out;
  int sky = 0;
  constexpr int kStep = 10;
  for (int v = kStep / 2; v < camera.height_px; v += kStep)
    for (int u = kStep / 2; u < camera.width_px; u += kStep) {
      const auto ray = [&](int pu, int pv) {
        return Eigen::Vector3d((pu - camera.cx_px) / camera.fx_px, (pv - camera.cy_px) / camera.fy_px, 1.0).normalized();
      };
      const double g = gFunction(facets, ray(u, v));
      if (std::abs(u - camera.cx_px) < kStep && std::abs(v - camera.cy_px) < kStep) out.g_zenith = g;
      for (int dv = -kStep / 2; dv < kStep / 2; ++dv)
        for (int du = -kStep / 2; du < kStep / 2; ++du) {
          out.expected += std::exp(-g * lai / ray(u + du, v + dv).z());
          sky += frame.instance[frame.index(u + du, v + dv)] == kNoPart;
        }
    }
  const double pixels = static_cast<double>(camera.width_px) * camera.height_px;
  out.expected /= pixels;
  out.measured = sky / pixels;
  return out;
}

TEST(CanopyGapFraction, TheSkySeenUpThroughARandomAlmondCanopyFollowsBeerLambert) {
  const std::vector<Leaf> leaves = almondLeaves();
  ASSERT_GT(leaves.size(), 500u);
  for (const double lai : {0.5, 1.0, 2.0, 3.0}) {
    double measured = 0.0, expected = 0.0;
    constexpr int kSeeds = 3;
    for (std::uint32_t seed = 1; seed <= kSeeds; ++seed) {
      const SkyFraction f = skyThroughRandomCanopy(leaves, lai, seed);
      std::printf("LAI %.1f seed %u: G %.3f at the zenith, sky %.4f, Beer-Lambert %.4f\n", lai, seed, f.g_zenith,
                  f.measured, f.expected);
      measured += f.measured / kSeeds;
      expected += f.expected / kSeeds;
    }
    std::printf("LAI %.1f: sky %.4f, Beer-Lambert %.4f (effective LAI %.3f)\n", lai, measured, expected,
                lai * std::log(measured) / std::log(expected));
    EXPECT_NEAR(measured, expected, 0.02) << "LAI " << lai;
  }
}

}  // namespace
}  // namespace agri_fly
