#pragma once
// Mesh primitives shared by every plant model (Weber-Penn trees, vines, crops, structures).
//
// Each function APPENDS to a TriangleMesh: vertices, unit normals, one colour per vertex and one part
// id per triangle, so a caller builds a whole plant into one mesh without intermediate copies.
// Triangles are counter-clockwise seen from outside (leaves: seen from their +z side).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "agri_fly/common/part.h"
#include "agri_fly/common/triangle_mesh.h"

namespace agri_fly {

/// How a tube is tessellated.
struct TubeStyle {
  int facets = 6;            ///< vertices per ring (>= 3)
  bool cap_start = false;    ///< close the first ring with a flat disc (a cut stem base)
  bool cap_end = true;       ///< close the last ring with a flat disc (ignored when the end radius is ~0)
  int lobes = 0;             ///< Weber-Penn trunk lobes: radius *= 1 + lobe_depth*sin(lobes*theta)
  float lobe_depth = 0.0f;   ///< fraction of the radius, e.g. 0.07
};

/// Appends a tube along a polyline with one radius per node [m]. Rings are oriented by parallel
/// transport so the tube does not twist. A node radius below 1e-6 m becomes a single apex vertex
/// (a tapered tip) instead of a degenerate ring. Needs >= 2 points; returns the triangles added.
std::size_t appendTube(TriangleMesh* mesh, const Eigen::Vector3f* points_m, const float* radii_m,
                       std::size_t count, const TubeStyle& style, PartId part, Rgb8 color);
/// Convenience overload; points_m and radii_m must have the same size.
std::size_t appendTube(TriangleMesh* mesh, const std::vector<Eigen::Vector3f>& points_m,
                       const std::vector<float>& radii_m, const TubeStyle& style, PartId part, Rgb8 color);

/// Triangles appendTube adds for `count` nodes with the given end radii (for reserve() and tests).
std::size_t tubeTriangleCount(std::size_t count, const TubeStyle& style, bool start_is_apex, bool end_is_apex);

/// A cylinder from a_m to b_m of radius_m with `facets` sides (>= 3) and optional flat caps.
std::size_t appendCylinder(TriangleMesh* mesh, const Eigen::Vector3f& a_m, const Eigen::Vector3f& b_m,
                           float radius_m, int facets, bool caps, PartId part, Rgb8 color);

/// An axis-aligned (in `pose`) box of full extents size_m centred on pose's origin: 24 vertices
/// (flat-shaded faces), 12 triangles.
std::size_t appendBox(TriangleMesh* mesh, const Eigen::Isometry3f& pose, const Eigen::Vector3f& size_m,
                      PartId part, Rgb8 color);

/// Leaf outline: blade width as a function of the position t in [0,1] from base to tip.
enum class LeafOutline { kElliptic = 0, kLanceolate = 1, kOvate = 2, kObovate = 3, kLinear = 4, kRound = 5 };
/// Blade half-width fraction (0..0.5 of the leaf width) at t in [0,1] for an outline.
float leafHalfWidthFraction(LeafOutline outline, float t);

/// How a leaf blade is tessellated. segments_along = 0 or segments_across = 0 means one quad.
struct LeafStyle {
  int segments_along = 0;       ///< rows from base to tip (0: single quad, 2 triangles)
  int segments_across = 2;      ///< columns across the blade (used when segments_along > 0; even keeps a midrib)
  LeafOutline outline = LeafOutline::kElliptic;
  float fold_rad = 0.0f;        ///< V-fold about the midrib: each half tilts up by this angle
  float droop_m = 0.0f;         ///< the tip sags this far along -z (parabolic along the length)
};

/// A leaf in its own frame `pose`: base (attachment point) at the origin, length along +y, width along
/// +x, normal +z. A single quad spans x in [-w/2, w/2], y in [0, length]; a blade follows the outline.
/// Single-sided (renderers should draw leaves without back-face culling).
std::size_t appendLeaf(TriangleMesh* mesh, const Eigen::Isometry3f& pose, float length_m, float width_m,
                       const LeafStyle& style, PartId part, Rgb8 color);

/// Triangles appendLeaf adds for a style.
std::size_t leafTriangleCount(const LeafStyle& style);

/// An icosphere (subdivisions 0: 20 triangles, 1: 80, 2: 320, 3: 1280; at most 5) centred at center_m,
/// scaled by radii_m per local axis of `orientation` (an ellipsoid; equal radii give a sphere).
std::size_t appendIcosphere(TriangleMesh* mesh, const Eigen::Vector3f& center_m, const Eigen::Quaternionf& orientation,
                            const Eigen::Vector3f& radii_m, int subdivisions, PartId part, Rgb8 color);
/// A sphere of radius_m (see appendIcosphere).
std::size_t appendSphere(TriangleMesh* mesh, const Eigen::Vector3f& center_m, float radius_m, int subdivisions,
                         PartId part, Rgb8 color);
/// 20 * 4^subdivisions.
std::size_t icosphereTriangleCount(int subdivisions);

/// Reserves room for `vertices` more vertices and `triangles` more triangles in every array.
void reserveMore(TriangleMesh* mesh, std::size_t vertices, std::size_t triangles);

}  // namespace agri_fly
