// The local near field's tile bounds against brute force: a section called clear keeps the
// radius from every observed point, and one through an observed point is never called clear.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "agri_fly/common/random.h"
#include "agri_fly/planning/near_field_tiles.h"
#include "planning_test_support.h"

namespace agri_fly {
namespace {

using test::backProject;
using test::makeCamera;

// A far background plus fronto-parallel boxes in the first metres: the depth grid at stride 1.
std::vector<float> clutter(Random& rng, const PinholeIntrinsics& k) {
  std::vector<float> d(static_cast<std::size_t>(k.width_px) * k.height_px, 10.0f);
  const int boxes = rng.uniformInt(1, 6);
  for (int b = 0; b < boxes; ++b) {
    const int u0 = rng.uniformInt(0, k.width_px - 1), v0 = rng.uniformInt(0, k.height_px - 1);
    const int u1 = std::min(k.width_px - 1, u0 + rng.uniformInt(0, k.width_px / 3));
    const int v1 = std::min(k.height_px - 1, v0 + rng.uniformInt(0, k.height_px / 3));
    const float z = static_cast<float>(rng.uniform(0.4, 2.1));
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) d[v * k.width_px + u] = std::min(d[v * k.width_px + u], z);
  }
  return d;
}

// The quintic Bezier curve of control points b at s in [0, 1].
Eigen::Vector3d bezier(const double (&b)[3][6], double s) {
  static const double kBinomial[6] = {1, 5, 10, 10, 5, 1};
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < 6; ++k) {
    const double w = kBinomial[k] * std::pow(s, k) * std::pow(1 - s, 5 - k);
    for (int axis = 0; axis < 3; ++axis) p[axis] += w * b[axis][k];
  }
  return p;
}

// A section from near the camera to a random point up to 2.2 m deep, bent at random.
void randomSection(Random& rng, double (&b)[3][6]) {
  const Eigen::Vector3d start(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(0.0, 0.3));
  const Eigen::Vector3d end(rng.uniform(-1.2, 1.2), rng.uniform(-0.9, 0.9), rng.uniform(0.5, 2.2));
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d p = start + (end - start) * (k / 5.0);
    const double bend = (k == 0 || k == 5) ? 0.0 : 0.2;
    for (int axis = 0; axis < 3; ++axis) b[axis][k] = p[axis] + rng.uniform(-bend, bend);
  }
}

class NearFieldTilesBruteForce : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(NearFieldTilesBruteForce, ClearSectionsKeepTheRadiusFromEveryObservedPoint) {
  const PinholeIntrinsics k = makeCamera(64, 48);
  const double radius = 0.2;
  Random rng(GetParam());
  int clear = 0, touching = 0, clear_points = 0, blocked_points = 0;
  for (int frame = 0; frame < 20; ++frame) {
    const std::vector<float> depth = clutter(rng, k);
    NearFieldTiles tiles;
    tiles.build(depth.data(), k.width_px, k.height_px, 1, k, 2.0 + radius);
    ASSERT_GT(tiles.size(), 0);
    std::vector<Eigen::Vector3d> observed;
    for (int v = 0; v < k.height_px; ++v)
      for (int u = 0; u < k.width_px; ++u) {
        const float z = depth[static_cast<std::size_t>(v) * k.width_px + u];
        if (z < 10.0f) observed.push_back(backProject(k, u, v, z));
      }
    for (int trial = 0; trial < 100; ++trial) {
      double b[3][6];
      randomSection(rng, b);
      double nearest = 1e9;
      for (int i = 0; i <= 400; ++i) {
        const Eigen::Vector3d p = bezier(b, i / 400.0);
        for (const Eigen::Vector3d& o : observed) nearest = std::min(nearest, (p - o).norm());
      }
      if (tiles.sectionClear(b, radius, 4)) {
        ++clear;
        EXPECT_GE(nearest, radius - 1e-9) << "frame " << frame << " trial " << trial;
      }
      if (nearest < 0.5 * radius) {
        ++touching;
        EXPECT_FALSE(tiles.sectionClear(b, radius, 4));
      }
      // Points of the curve: one called clear keeps the radius (brute force), and one that is
      // not rules out the section (the bounds are 1-Lipschitz), which the planner's end-point
      // early out and the midpoint shortcut rely on.
      for (const double s : {0.0, 0.37, 0.5, 1.0}) {
        const Eigen::Vector3d p = bezier(b, s);
        double point_nearest = 1e9;
        for (const Eigen::Vector3d& o : observed) point_nearest = std::min(point_nearest, (p - o).norm());
        if (tiles.pointClear(p, radius)) {
          ++clear_points;
          EXPECT_GE(point_nearest, radius - 1e-9) << "frame " << frame << " trial " << trial << " s " << s;
        } else {
          ++blocked_points;
          EXPECT_FALSE(tiles.sectionClear(b, radius, 4)) << "frame " << frame << " trial " << trial << " s " << s;
        }
      }
    }
  }
  // Both outcomes occur, or the test proves nothing.
  EXPECT_GT(clear, 100);
  EXPECT_GT(touching, 100);
  EXPECT_GT(clear_points, 1000);
  EXPECT_GT(blocked_points, 500);
}

INSTANTIATE_TEST_SUITE_P(Seeds, NearFieldTilesBruteForce, ::testing::Values(1u, 2u, 3u));

TEST(NearFieldTiles, KeepsOnlyTilesWithinReach) {
  const PinholeIntrinsics k = makeCamera(64, 48);
  std::vector<float> depth(static_cast<std::size_t>(k.width_px) * k.height_px, 10.0f);
  NearFieldTiles tiles;
  tiles.build(depth.data(), k.width_px, k.height_px, 1, k, 2.2);
  EXPECT_EQ(tiles.size(), 0);
  // One pixel at 1 m: its tile alone is kept, and a section through it is not clear.
  const int u = 40, v = 30;
  depth[v * k.width_px + u] = 1.0f;
  tiles.build(depth.data(), k.width_px, k.height_px, 1, k, 2.2);
  EXPECT_EQ(tiles.size(), 1);
  const Eigen::Vector3d p = backProject(k, u, v, 1.0);
  double b[3][6];
  for (int i = 0; i < 6; ++i)
    for (int axis = 0; axis < 3; ++axis) b[axis][i] = p[axis] * (0.4 + 0.24 * i);  // 0.4 p .. 1.6 p
  EXPECT_FALSE(tiles.sectionClear(b, 0.1, 4));
  // The same section mirrored to the other side of the optical axis stays clear of it.
  for (int i = 0; i < 6; ++i) b[0][i] = -b[0][i] - 0.6;
  EXPECT_TRUE(tiles.sectionClear(b, 0.1, 4));
}

}  // namespace
}  // namespace agri_fly
