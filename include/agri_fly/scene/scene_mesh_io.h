#pragma once
// Mesh export and import through assimp (OBJ, PLY, glTF 2), keeping part labels.
//
// Export writes one mesh per part type, each with a material named "agri_fly_<type>" (e.g.
// agri_fly_leaf), and stores every vertex's part id and type in texture channel 0 as (u, v) =
// (part id, type): exact in float up to 2^24 parts and carried by all three formats. Import of
// such a file restores the ids; any other file (e.g. from Helios) gets its labels from the mesh,
// group or material names ("leaf", "trunk", "grape"...), one part per connected component.
#include <string>
#include <vector>

#include "agri_fly/common/part.h"
#include "agri_fly/common/triangle_mesh.h"
#include "agri_fly/plants/plant_geometry.h"

namespace agri_fly {

/// "obj", "ply" (ASCII: assimp 5.2 misreads its own binary PLY), "gltf" (glTF 2 + .bin) or "glb", from a path's extension; "" if unsupported.
std::string meshFormatForPath(const std::string& path);

/// Writes `mesh`; `parts` gives each part id's type (a part id missing from it is exported as a
/// structure). Throws ConfigError(path, "", reason) for an unsupported extension or a write failure.
void exportMesh(const TriangleMesh& mesh, const std::vector<Part>& parts, const std::string& path);

struct MeshImportParams {
  bool z_up = true;                                ///< false: rotate a y-up file (glTF) to z-up
  double scale = 1.0;                              ///< multiplies every coordinate
  bool split_components = true;                    ///< each connected piece of a labelled group is one part
  PartType unlabelled_type = PartType::kStructure; ///< for groups whose names say nothing
  bool woody_capsules = true;                      ///< fit a capsule to every trunk / branch part
};

struct ImportedMesh {
  PlantGeometry geometry;            ///< part ids 1..N, dense
  /// Per part (index id - 1): the id the file stored (files written by exportMesh), else 0.
  std::vector<PartId> file_part_ids;
  bool had_part_ids = false;         ///< true when the file carried exportMesh's id channel
};

/// Reads a mesh file. Throws ConfigError(path, "", reason) for a missing or unreadable file or
/// one without triangles.
ImportedMesh importMeshFile(const std::string& path, const MeshImportParams& params = {});
/// importMeshFile(...).geometry.
PlantGeometry importMesh(const std::string& path, const MeshImportParams& params = {});

/// The part type a group or material name suggests (case-insensitive keywords); false if none.
bool partTypeFromLabel(const std::string& label, PartType* type);

}  // namespace agri_fly
