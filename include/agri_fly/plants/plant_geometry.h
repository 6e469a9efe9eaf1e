#pragma once
// What every plant model (Weber-Penn trees, vines, crops, structures) produces.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "agri_fly/common/part.h"
#include "agri_fly/common/triangle_mesh.h"

namespace agri_fly {

/// A woody piece for collision: the set of points within radius_m of the segment a-b.
struct Capsule {
  Eigen::Vector3f a_m = Eigen::Vector3f::Zero();
  Eigen::Vector3f b_m = Eigen::Vector3f::Zero();
  float radius_m = 0.0f;
  PartId part_id = kNoPart;
};

/// How much geometry to make. Ids and the part table do not depend on detail, only the mesh does.
struct PlantDetailParams {
  int trunk_facets = 8;          ///< facets around the trunk tube (>= 3)
  int branch_facets = 6;         ///< facets around branch tubes (>= 3)
  int max_meshed_level = 99;     ///< branch levels above this are not meshed (still in the part table)
  bool leaves = true;            ///< mesh leaves
  bool leaf_single_quad = true;  ///< a leaf as one quad (2 triangles); false: a subdivided blade
  int fruit_subdivisions = 2;    ///< icosphere subdivisions per fruit (0: 20 triangles, 1: 80, 2: 320)

  /// "" if usable, else the reason.
  std::string validate() const;
};

/// One plant (or structure) in its own frame: origin at the base on the ground, +z up.
struct PlantGeometry {
  TriangleMesh mesh;              ///< every triangle's part id is in `parts`
  std::vector<Part> parts;        ///< ids unique within the plant; re-based when placed in a scene
  std::vector<Capsule> capsules;  ///< trunk, branches, posts, wires: the collision geometry
  std::string species;            ///< e.g. "almond"
};

}  // namespace agri_fly
