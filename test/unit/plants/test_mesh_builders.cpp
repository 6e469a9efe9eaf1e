// Mesh primitives checked against closed forms: enclosed volumes (divergence theorem), areas,
// radii, closedness and winding.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "agri_fly/plants/mesh_builders.h"

namespace agri_fly {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Signed volume of a closed mesh; positive when the triangles are counter-clockwise from outside.
double signedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices_m[t[0]].cast<double>(), b = m.vertices_m[t[1]].cast<double>(),
                          c = m.vertices_m[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

double area(const TriangleMesh& m) {
  double s = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices_m[t[0]].cast<double>(), b = m.vertices_m[t[1]].cast<double>(),
                          c = m.vertices_m[t[2]].cast<double>();
    s += 0.5 * (b - a).cross(c - a).norm();
  }
  return s;
}

// Every edge shared by exactly two triangles with opposite directions (closed, consistently wound),
// after merging vertices that coincide (caps and apexes duplicate positions on purpose).
bool isClosedAndConsistent(const TriangleMesh& m) {
  std::map<std::tuple<long, long, long>, int> weld;
  std::vector<int> id(m.vertices_m.size());
  for (std::size_t i = 0; i < m.vertices_m.size(); ++i) {
    const auto& p = m.vertices_m[i];
    const auto key = std::make_tuple(std::lround(p.x() * 1e5), std::lround(p.y() * 1e5), std::lround(p.z() * 1e5));
    id[i] = weld.emplace(key, static_cast<int>(weld.size())).first->second;
  }
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{id[t[k]], id[t[(k + 1) % 3]]}];
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto it = directed.find({edge.second, edge.first});
    if (it == directed.end() || it->second != 1) return false;
  }
  return true;
}

double regularPolygonArea(double r, int n) { return 0.5 * n * r * r * std::sin(2.0 * kPi / n); }

TEST(MeshBuilders, CappedTubeEnclosesThePrismVolume) {
  TriangleMesh m;
  const std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {0, 0, 0.7f}, {0, 0, 2.0f}};
  const std::vector<float> radii = {0.3f, 0.3f, 0.3f};
  TubeStyle style;
  style.facets = 7;
  style.cap_start = true;
  style.cap_end = true;
  const std::size_t n = appendTube(&m, pts, radii, style, 42, Rgb8{1, 2, 3});
  EXPECT_EQ(n, tubeTriangleCount(3, style, false, false));
  EXPECT_EQ(n, 2u * 2u * 7u + 2u * 7u);
  EXPECT_EQ(m.validate(), "");
  EXPECT_NEAR(signedVolume(m), regularPolygonArea(0.3, 7) * 2.0, 1e-4);
  EXPECT_TRUE(isClosedAndConsistent(m));
  for (PartId id : m.triangle_part_ids) EXPECT_EQ(id, 42u);
  for (const auto& c : m.colors) EXPECT_EQ(c.g, 2);
}

TEST(MeshBuilders, TaperedTubeEndsInAnApexAndIsAClosedCone) {
  TriangleMesh m;
  const std::vector<Eigen::Vector3f> pts = {{1, 1, 0}, {1, 1, 3}};
  const std::vector<float> radii = {0.5f, 0.0f};
  TubeStyle style;
  style.facets = 12;
  style.cap_start = true;
  const std::size_t n = appendTube(&m, pts, radii, style, 1, Rgb8{});
  EXPECT_EQ(n, 12u + 12u);  // cone side + base cap, no degenerate tip ring
  EXPECT_TRUE(isClosedAndConsistent(m));
  EXPECT_NEAR(signedVolume(m), regularPolygonArea(0.5, 12) * 3.0 / 3.0, 1e-4);
}

TEST(MeshBuilders, CurvedTubeKeepsRadiusAndDoesNotTwist) {
  TriangleMesh m;
  std::vector<Eigen::Vector3f> pts;
  std::vector<float> radii;
  const int n = 16;
  for (int i = 0; i <= n; ++i) {  // quarter circle of radius 2 in the x-z plane
    const float a = static_cast<float>(0.5 * kPi * i / n);
    pts.emplace_back(2.0f - 2.0f * std::cos(a), 0.0f, 2.0f * std::sin(a));
    radii.push_back(0.1f);
  }
  TubeStyle style;
  style.facets = 6;
  style.cap_end = false;
  appendTube(&m, pts, radii, style, 3, Rgb8{});
  ASSERT_EQ(m.vertexCount(), static_cast<std::size_t>((n + 1) * 6));
  Eigen::Vector3f prev_dir = Eigen::Vector3f::Zero();
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j < 6; ++j) {
      // every ring vertex is one radius from its node
      EXPECT_NEAR((m.vertices_m[i * 6 + j] - pts[i]).norm(), 0.1f, 1e-5f);
    }
    const Eigen::Vector3f dir = (m.vertices_m[i * 6] - pts[i]).normalized();
    if (i > 0) {
      EXPECT_GT(dir.dot(prev_dir), std::cos(0.5 * kPi / n) - 1e-4);  // turns no more than the tangent
    }
    prev_dir = dir;
  }
  // Side faces face outward: face normal points away from the axis node.
  for (std::size_t k = 0; k < m.triangleCount(); ++k) {
    const auto& t = m.triangles[k];
    const Eigen::Vector3f a = m.vertices_m[t[0]], b = m.vertices_m[t[1]], c = m.vertices_m[t[2]];
    const Eigen::Vector3f fn = (b - a).cross(c - a);
    EXPECT_GT(fn.dot(m.normals[t[0]] + m.normals[t[1]] + m.normals[t[2]]), 0.0f) << k;
  }
}

TEST(MeshBuilders, LobedTubeRadiusFollowsTheLobeFormula) {
  TriangleMesh m;
  TubeStyle style;
  style.facets = 40;
  style.lobes = 5;
  style.lobe_depth = 0.1f;
  style.cap_end = false;
  const std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {0, 0, 1}};
  appendTube(&m, pts, {1.0f, 1.0f}, style, 1, Rgb8{});
  float rmin = 10, rmax = 0;
  for (const auto& v : m.vertices_m) {
    const float r = std::hypot(v.x(), v.y());
    rmin = std::min(rmin, r);
    rmax = std::max(rmax, r);
  }
  EXPECT_NEAR(rmax, 1.1f, 2e-3f);
  EXPECT_NEAR(rmin, 0.9f, 2e-3f);
}

TEST(MeshBuilders, CylinderAndBoxVolumes) {
  TriangleMesh cyl;
  appendCylinder(&cyl, {0, 0, 0}, {1, 2, 2}, 0.2f, 9, true, 5, Rgb8{});
  EXPECT_NEAR(signedVolume(cyl), regularPolygonArea(0.2, 9) * 3.0, 1e-4);
  EXPECT_TRUE(isClosedAndConsistent(cyl));

  TriangleMesh box;
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.translate(Eigen::Vector3f(3, -1, 2));
  pose.rotate(Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()));
  EXPECT_EQ(appendBox(&box, pose, {0.5f, 2.0f, 3.0f}, 9, Rgb8{}), 12u);
  EXPECT_NEAR(signedVolume(box), 3.0, 1e-4);
  EXPECT_TRUE(isClosedAndConsistent(box));
  EXPECT_NEAR(area(box), 2 * (0.5 * 2 + 0.5 * 3 + 2 * 3), 1e-4);
  EXPECT_TRUE(box.bounds().contains(pose.translation()));
}

TEST(MeshBuilders, IcosphereCountsVolumeAndClosedness) {
  for (int s = 0; s <= 3; ++s) {
    TriangleMesh m;
    EXPECT_EQ(appendSphere(&m, {1, 2, 3}, 0.5f, s, 7, Rgb8{}), icosphereTriangleCount(s));
    EXPECT_EQ(m.triangleCount(), static_cast<std::size_t>(20 * std::pow(4, s)));
    for (const auto& v : m.vertices_m) EXPECT_NEAR((v - Eigen::Vector3f(1, 2, 3)).norm(), 0.5f, 1e-5f);
    EXPECT_TRUE(isClosedAndConsistent(m));
    const double exact = 4.0 / 3.0 * kPi * 0.125;
    EXPECT_GT(signedVolume(m), 0.0);
    EXPECT_LT(signedVolume(m), exact);
    if (s == 3) {
      EXPECT_NEAR(signedVolume(m), exact, 0.01 * exact);
    }
  }
  TriangleMesh ellipsoid;
  appendIcosphere(&ellipsoid, {0, 0, 0}, Eigen::Quaternionf::Identity(), {0.1f, 0.2f, 0.3f}, 4, 1, Rgb8{});
  EXPECT_NEAR(signedVolume(ellipsoid), 4.0 / 3.0 * kPi * 0.1 * 0.2 * 0.3, 0.005 * 4.0 / 3.0 * kPi * 0.006);
}

TEST(MeshBuilders, LeafQuadAndBladeAreasAndFacing) {
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.translate(Eigen::Vector3f(0.5f, 0.5f, 2.0f));
  pose.rotate(Eigen::AngleAxisf(1.1f, Eigen::Vector3f(0.3f, -1, 0.2f).normalized()));
  const Eigen::Vector3f leaf_normal = pose.rotation() * Eigen::Vector3f::UnitZ();

  TriangleMesh quad;
  EXPECT_EQ(appendLeaf(&quad, pose, 0.1f, 0.04f, LeafStyle{}, 11, Rgb8{}), 2u);
  EXPECT_NEAR(area(quad), 0.004, 1e-7);
  EXPECT_NEAR((quad.vertices_m[0] + quad.vertices_m[1]).x() / 2.0f, pose.translation().x(), 1e-6f);

  LeafStyle blade;
  blade.segments_along = 64;
  blade.segments_across = 2;
  TriangleMesh b;
  EXPECT_EQ(appendLeaf(&b, pose, 0.1f, 0.04f, blade, 12, Rgb8{}), leafTriangleCount(blade));
  EXPECT_NEAR(area(b), 2.0 * 0.1 * 0.04 / kPi, 0.01 * 2.0 * 0.1 * 0.04 / kPi);  // integral of w*sin(pi t)
  EXPECT_EQ(b.validate(), "");
  for (const auto& mesh : {quad, b}) {
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3f fn = (mesh.vertices_m[t[1]] - mesh.vertices_m[t[0]])
                                     .cross(mesh.vertices_m[t[2]] - mesh.vertices_m[t[0]]);
      EXPECT_GT(fn.dot(leaf_normal), 0.0f);  // counter-clockwise seen from the leaf's +z
    }
  }
  // The base (attachment point) is a vertex of the blade; the tip is one leaf length away.
  EXPECT_NEAR((b.vertices_m[0] - pose.translation()).norm(), 0.0f, 1e-6f);
  EXPECT_NEAR((b.vertices_m.back() - pose.translation()).norm(), 0.1f, 1e-6f);
}

TEST(MeshBuilders, LeafOutlinesStayWithinTheLeafWidth) {
  for (int o = 0; o <= 5; ++o) {
    float peak = 0.0f;
    for (int i = 0; i <= 100; ++i) {
      const float f = leafHalfWidthFraction(static_cast<LeafOutline>(o), i / 100.0f);
      EXPECT_GE(f, 0.0f);
      EXPECT_LE(f, 0.5f + 1e-6f);
      peak = std::max(peak, f);
    }
    EXPECT_GT(peak, 0.45f) << o;  // every outline reaches (nearly) the full width somewhere
    EXPECT_NEAR(leafHalfWidthFraction(static_cast<LeafOutline>(o), 0.0f), 0.0f, 1e-6f);
  }
}

}  // namespace
}  // namespace agri_fly
