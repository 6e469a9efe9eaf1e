#include "agri_fly/scene/scene_mesh_io.h"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <unordered_map>

#include "agri_fly/common/config_error.h"

namespace agri_fly {

namespace {

const char* kMaterialPrefix = "agri_fly_";

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

Rgb8 defaultColor(PartType t) {
  switch (t) {
    case PartType::kGround: return {110, 90, 60};
    case PartType::kTrunk: return {90, 65, 40};
    case PartType::kBranch: return {120, 90, 60};
    case PartType::kLeaf: return {60, 140, 50};
    case PartType::kFruit: return {200, 60, 40};
    case PartType::kFlower: return {240, 220, 230};
    case PartType::kStructure: return {160, 160, 165};
  }
  return {128, 128, 128};
}

std::string assimpFormatId(const std::string& format) {
  if (format == "obj") return "obj";
  if (format == "ply") return "ply";
  if (format == "gltf") return "gltf2";
  if (format == "glb") return "glb2";
  return "";
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

/// A capsule along the principal axis of a woody part's vertices, radius = their mean distance
/// from that axis: good enough for collision with imported trunks and branches.
Capsule fitCapsule(const std::vector<Eigen::Vector3f>& pts, PartId id) {
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<float>(pts.size());
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> es(cov);
  const Eigen::Vector3f axis = es.eigenvectors().col(2).normalized();
  float lo = 0.0f, hi = 0.0f, radial = 0.0f;
  for (const auto& p : pts) {
    const float t = (p - mean).dot(axis);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
    radial += ((p - mean) - t * axis).norm();
  }
  Capsule c;
  c.radius_m = radial / static_cast<float>(pts.size());
  c.a_m = mean + axis * std::min(0.0f, lo + c.radius_m);
  c.b_m = mean + axis * std::max(0.0f, hi - c.radius_m);
  c.part_id = id;
  return c;
}

}  // namespace

std::string meshFormatForPath(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".obj") return "obj";
  if (ext == ".ply") return "ply";
  if (ext == ".gltf") return "gltf";
  if (ext == ".glb") return "glb";
  return "";
}

bool partTypeFromLabel(const std::string& label, PartType* type) {
  const std::string s = lower(label);
  if (s.rfind(kMaterialPrefix, 0) == 0) return parsePartType(s.substr(std::string(kMaterialPrefix).size()), type);
  // Order matters: "leaf" before "stem" ("leafstem" is a leaf), "trunk" before "branch".
  static const std::vector<std::pair<const char*, PartType>> keywords = {
      {"ground", PartType::kGround},   {"soil", PartType::kGround},     {"leaf", PartType::kLeaf},
      {"leaves", PartType::kLeaf},     {"fruit", PartType::kFruit},     {"grape", PartType::kFruit},
      {"berry", PartType::kFruit},     {"nut", PartType::kFruit},       {"flower", PartType::kFlower},
      {"blossom", PartType::kFlower},  {"trunk", PartType::kTrunk},     {"branch", PartType::kBranch},
      {"shoot", PartType::kBranch},    {"cordon", PartType::kBranch},   {"stem", PartType::kBranch},
      {"twig", PartType::kBranch},     {"post", PartType::kStructure},  {"wire", PartType::kStructure},
      {"trellis", PartType::kStructure}, {"frame", PartType::kStructure}, {"structure", PartType::kStructure}};
  for (const auto& [word, t] : keywords) {
    if (s.find(word) != std::string::npos) {
      *type = t;
      return true;
    }
  }
  return false;
}

void exportMesh(const TriangleMesh& mesh, const std::vector<Part>& parts, const std::string& path) {
  const std::string format = meshFormatForPath(path);
  if (format.empty()) throw ConfigError(path, "", "unsupported mesh format (use .obj, .ply, .gltf or .glb)");
  const std::string reason = mesh.validate();
  if (!reason.empty()) throw ConfigError(path, "", "cannot export an invalid mesh: " + reason);
  std::unordered_map<PartId, PartType> type_of;
  for (const Part& p : parts) type_of[p.id] = p.type;
  auto typeOf = [&](PartId id) {
    const auto it = type_of.find(id);
    return it == type_of.end() ? PartType::kStructure : it->second;
  };
  // Triangles grouped by part type; a vertex shared by two parts is duplicated so that each
  // vertex carries exactly one part id.
  std::vector<std::vector<std::uint32_t>> by_type(kPartTypeCount);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    by_type[static_cast<int>(typeOf(mesh.triangle_part_ids[t]))].push_back(static_cast<std::uint32_t>(t));
  std::vector<int> used_types;
  for (int k = 0; k < kPartTypeCount; ++k)
    if (!by_type[k].empty()) used_types.push_back(k);
  if (used_types.empty()) throw ConfigError(path, "", "cannot export a mesh without triangles");

  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mRootNode->mName = "agri_fly_scene";
  scene.mNumMeshes = static_cast<unsigned>(used_types.size());
  scene.mMeshes = new aiMesh*[scene.mNumMeshes];
  scene.mNumMaterials = scene.mNumMeshes;
  scene.mMaterials = new aiMaterial*[scene.mNumMaterials];
  scene.mRootNode->mNumMeshes = scene.mNumMeshes;
  scene.mRootNode->mMeshes = new unsigned[scene.mNumMeshes];
  for (unsigned mi = 0; mi < scene.mNumMeshes; ++mi) {
    const PartType type = static_cast<PartType>(used_types[mi]);
    const std::string name = std::string(kMaterialPrefix) + partTypeName(type);
    auto* material = new aiMaterial();
    aiString ai_name(name);
    material->AddProperty(&ai_name, AI_MATKEY_NAME);
    const Rgb8 c = defaultColor(type);
    aiColor3D diffuse(c.r / 255.0f, c.g / 255.0f, c.b / 255.0f);
    material->AddProperty(&diffuse, 1, AI_MATKEY_COLOR_DIFFUSE);
    scene.mMaterials[mi] = material;

    std::unordered_map<std::uint64_t, unsigned> remap;  // (vertex, part id) -> new vertex
    std::vector<unsigned> src_vertex;
    std::vector<PartId> vertex_part;
    std::vector<unsigned> faces;
    for (std::uint32_t t : by_type[used_types[mi]]) {
      const PartId id = mesh.triangle_part_ids[t];
      for (int k = 0; k < 3; ++k) {
        const std::uint64_t key = (static_cast<std::uint64_t>(mesh.triangles[t][k]) << 32) | id;
        auto [it, inserted] = remap.emplace(key, static_cast<unsigned>(src_vertex.size()));
        if (inserted) {
          src_vertex.push_back(static_cast<unsigned>(mesh.triangles[t][k]));
          vertex_part.push_back(id);
        }
        faces.push_back(it->second);
      }
    }
    auto* m = new aiMesh();
    m->mName = name;
    m->mMaterialIndex = mi;
    m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    m->mNumVertices = static_cast<unsigned>(src_vertex.size());
    m->mVertices = new aiVector3D[m->mNumVertices];
    m->mNormals = new aiVector3D[m->mNumVertices];
    m->mColors[0] = new aiColor4D[m->mNumVertices];
    m->mTextureCoords[0] = new aiVector3D[m->mNumVertices];
    m->mNumUVComponents[0] = 2;
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const Eigen::Vector3f& p = mesh.vertices_m[src_vertex[v]];
      const Eigen::Vector3f& n = mesh.normals[src_vertex[v]];
      const Rgb8& col = mesh.colors[src_vertex[v]];
      m->mVertices[v] = aiVector3D(p.x(), p.y(), p.z());
      m->mNormals[v] = aiVector3D(n.x(), n.y(), n.z());
      m->mColors[0][v] = aiColor4D(col.r / 255.0f, col.g / 255.0f, col.b / 255.0f, 1.0f);
      m->mTextureCoords[0][v] = aiVector3D(static_cast<float>(vertex_part[v]), static_cast<float>(used_types[mi]), 0.0f);
    }
    m->mNumFaces = static_cast<unsigned>(faces.size() / 3);
    m->mFaces = new aiFace[m->mNumFaces];
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      m->mFaces[f].mNumIndices = 3;
      m->mFaces[f].mIndices = new unsigned[3]{faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]};
    }
    scene.mMeshes[mi] = m;
    scene.mRootNode->mMeshes[mi] = mi;
  }
  Assimp::Exporter exporter;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (exporter.Export(&scene, assimpFormatId(format), path) != AI_SUCCESS)
    throw ConfigError(path, "", std::string("assimp export failed: ") + exporter.GetErrorString());
}

ImportedMesh importMeshFile(const std::string& path, const MeshImportParams& params) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw ConfigError(path, "", "mesh file not found");
  if (!(params.scale > 0.0) || !std::isfinite(params.scale)) throw ConfigError(path, "", "import scale must be > 0");
  Assimp::Importer importer;
  // Polygons are fanned below rather than by aiProcess_Triangulate: assimp 5.2's PLY reader
  // leaves faces that its Triangulate and JoinIdenticalVertices steps crash on or empty.
  const unsigned flags = meshFormatForPath(path) == "ply" ? 0u : unsigned(aiProcess_JoinIdenticalVertices);
  const aiScene* scene = importer.ReadFile(path, flags);
  if (!scene || !scene->mRootNode) throw ConfigError(path, "", std::string("cannot read mesh: ") + importer.GetErrorString());

  // Pass 1: collect world-frame triangles per assimp mesh instance with its label.
  struct Piece {
    const aiMesh* mesh;
    aiMatrix4x4 transform;
    std::string label;
  };
  std::vector<Piece> pieces;
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{{scene->mRootNode, aiMatrix4x4()}};
  while (!stack.empty()) {
    auto [node, parent] = stack.back();
    stack.pop_back();
    const aiMatrix4x4 world = parent * node->mTransformation;
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const aiMesh* m = scene->mMeshes[node->mMeshes[i]];
      if (m->mNumFaces == 0) continue;
      std::string label = m->mName.C_Str();
      PartType dummy;
      if (!partTypeFromLabel(label, &dummy)) label = node->mName.C_Str();
      if (!partTypeFromLabel(label, &dummy) && m->mMaterialIndex < scene->mNumMaterials) {
        aiString mat;
        scene->mMaterials[m->mMaterialIndex]->Get(AI_MATKEY_NAME, mat);
        label = mat.C_Str();
      }
      pieces.push_back({m, world, label});
    }
    for (unsigned c = node->mNumChildren; c-- > 0;) stack.push_back({node->mChildren[c], world});
  }
  // Our own files: every vertex has integer (u, v) = (part id, type).
  bool id_coded = !pieces.empty();
  for (const Piece& pc : pieces) {
    const aiMesh* m = pc.mesh;
    if (!m->HasTextureCoords(0)) {
      id_coded = false;
      break;
    }
    for (unsigned v = 0; v < m->mNumVertices && id_coded; ++v) {
      const float u = m->mTextureCoords[0][v].x, w = m->mTextureCoords[0][v].y;
      if (!(u >= 1.0f && u == std::floor(u) && w >= 0.0f && w < kPartTypeCount && w == std::floor(w))) id_coded = false;
    }
    if (!id_coded) break;
  }

  ImportedMesh out;
  out.had_part_ids = id_coded;
  PlantGeometry& g = out.geometry;
  g.species = std::filesystem::path(path).stem().string();
  TriangleMesh& mesh = g.mesh;
  const float s = static_cast<float>(params.scale);
  // y-up files: (x, y, z) -> (x, -z, y), a +90 deg rotation about x.
  auto toWorld = [&](const aiVector3D& p) {
    const Eigen::Vector3f v(p.x, p.y, p.z);
    return params.z_up ? Eigen::Vector3f(s * v) : Eigen::Vector3f(s * v.x(), -s * v.z(), s * v.y());
  };
  std::map<std::uint32_t, PartId> file_id_to_part;  // id-coded mode
  std::vector<std::vector<Eigen::Vector3f>> part_points;
  auto newPart = [&](PartType type, PartId file_id) {
    Part p;
    p.id = static_cast<PartId>(g.parts.size() + 1);
    p.type = type;
    g.parts.push_back(p);
    out.file_part_ids.push_back(file_id);
    part_points.emplace_back();
    return p.id;
  };
  for (const Piece& pc : pieces) {
    const aiMesh* m = pc.mesh;
    for (unsigned f = 0; f < m->mNumFaces; ++f)
      for (unsigned k = 0; k < m->mFaces[f].mNumIndices; ++k)
        if (m->mFaces[f].mIndices[k] >= m->mNumVertices)
          throw ConfigError(path, "", "corrupt mesh: a face refers to a vertex that does not exist");
    const aiMatrix3x3 normal_matrix(pc.transform);
    const int base = static_cast<int>(mesh.vertices_m.size());
    PartType label_type = params.unlabelled_type;
    partTypeFromLabel(pc.label, &label_type);
    const Rgb8 fallback_color = defaultColor(label_type);
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      mesh.vertices_m.push_back(toWorld(pc.transform * m->mVertices[v]));
    }
    std::vector<Eigen::Vector3f> face_normal_sum;
    if (!m->HasNormals()) {
      face_normal_sum.assign(m->mNumVertices, Eigen::Vector3f::Zero());
      for (unsigned f = 0; f < m->mNumFaces; ++f) {
        const aiFace& face = m->mFaces[f];
        for (unsigned k = 2; k < face.mNumIndices; ++k) {
          const Eigen::Vector3f& a = mesh.vertices_m[base + face.mIndices[0]];
          const Eigen::Vector3f n = (mesh.vertices_m[base + face.mIndices[k - 1]] - a)
                                        .cross(mesh.vertices_m[base + face.mIndices[k]] - a);
          for (unsigned i : {face.mIndices[0], face.mIndices[k - 1], face.mIndices[k]}) face_normal_sum[i] += n;
        }
      }
    }
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
      if (m->HasNormals()) {
        const aiVector3D an = normal_matrix * m->mNormals[v];
        n = toWorld(an).normalized();
      } else {
        n = face_normal_sum[v].normalized();
      }
      if (!n.allFinite() || n.squaredNorm() < 0.5f) n = Eigen::Vector3f::UnitZ();
      mesh.normals.push_back(n);
      if (m->HasVertexColors(0)) {
        const aiColor4D c = m->mColors[0][v];
        auto to8 = [](float x) { return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f)); };
        mesh.colors.push_back({to8(c.r), to8(c.g), to8(c.b)});
      } else {
        mesh.colors.push_back(fallback_color);
      }
    }
    std::vector<PartId> face_part(m->mNumFaces, kNoPart);
    if (id_coded) {
      for (unsigned f = 0; f < m->mNumFaces; ++f) {
        const aiVector3D uv = m->mTextureCoords[0][m->mFaces[f].mIndices[0]];
        const std::uint32_t file_id = static_cast<std::uint32_t>(uv.x);
        auto it = file_id_to_part.find(file_id);
        if (it == file_id_to_part.end())
          it = file_id_to_part.emplace(file_id, newPart(static_cast<PartType>(static_cast<int>(uv.y)), file_id)).first;
        face_part[f] = it->second;
      }
    } else if (params.split_components) {
      UnionFind uf(m->mNumVertices);
      for (unsigned f = 0; f < m->mNumFaces; ++f)
        for (unsigned k = 1; k < m->mFaces[f].mNumIndices; ++k) uf.join(m->mFaces[f].mIndices[0], m->mFaces[f].mIndices[k]);
      std::unordered_map<std::uint32_t, PartId> root_part;
      for (unsigned f = 0; f < m->mNumFaces; ++f) {
        if (m->mFaces[f].mNumIndices < 3) continue;
        const std::uint32_t root = uf.find(m->mFaces[f].mIndices[0]);
        auto it = root_part.find(root);
        if (it == root_part.end()) it = root_part.emplace(root, newPart(label_type, kNoPart)).first;
        face_part[f] = it->second;
      }
    } else {
      const PartId id = newPart(label_type, kNoPart);
      std::fill(face_part.begin(), face_part.end(), id);
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices < 3) continue;  // points and lines carry no surface
      for (unsigned k = 2; k < face.mNumIndices; ++k) {  // fan: exact for the convex polygons files hold
        mesh.triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[k - 1], base + face.mIndices[k]);
        mesh.triangle_part_ids.push_back(face_part[f]);
      }
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        part_points[face_part[f] - 1].push_back(mesh.vertices_m[base + face.mIndices[k]]);
    }
  }
  if (mesh.triangles.empty()) throw ConfigError(path, "", "the file has no triangles");
  // Part poses: centroid and axis-aligned extent of each part's vertices.
  for (Part& p : g.parts) {
    const auto& pts = part_points[p.id - 1];
    Eigen::AlignedBox3f box;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (const auto& q : pts) {
      box.extend(q);
      sum += q;
    }
    if (!pts.empty()) {
      p.position_m = sum / static_cast<float>(pts.size());
      p.size_m = box.sizes();
    }
    if (params.woody_capsules && (p.type == PartType::kTrunk || p.type == PartType::kBranch) && pts.size() >= 3)
      g.capsules.push_back(fitCapsule(pts, p.id));
  }
  return out;
}

PlantGeometry importMesh(const std::string& path, const MeshImportParams& params) {
  return importMeshFile(path, params).geometry;
}

}  // namespace agri_fly
