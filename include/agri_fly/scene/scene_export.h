#pragma once
// Ground-truth and mesh export of a built scene (docs/scenes.md documents the file formats).
#include <string>
#include <vector>

#include "agri_fly/common/part.h"

namespace agri_fly {

class Scene;

/// One row per part: id,plant_id,type,level,parent_id,x,y,z,qw,qx,qy,qz,sx,sy,sz (m, world frame).
/// `ids` empty = every part. Throws ConfigError(path, "", reason) when the file cannot be written.
void writeGroundTruthCsv(const Scene& scene, const std::string& path, const std::vector<PartId>& ids = {});
/// {"scene", "seed", "plants": [...], "parts": [...]} with the same fields as the CSV.
void writeGroundTruthJson(const Scene& scene, const std::string& path, const std::vector<PartId>& ids = {});
/// The whole scene as one mesh at a level of detail (0 = full), with part ids (scene_mesh_io.h).
void exportSceneMesh(const Scene& scene, const std::string& path, int lod = 0);
/// {"plants": N, "parts": {"ground": N, "trunk": N, ...}, "triangles": N, "seconds": S}: the
/// summary generate_scene prints (`seconds` is passed in, the core reads no clock).
std::string sceneSummaryJson(const Scene& scene, double seconds);

}  // namespace agri_fly
