#include "agri_fly/render/osmesa_renderer.h"

// gl_program.h defines GL_GLEXT_PROTOTYPES, which must come before the first GL header.
#include "gl_program.h"
#include "shadow_frame.h"
#include <GL/osmesa.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

#include "culling.h"

namespace agri_fly {

namespace {

using render_cull::boxOutside;
using render_cull::frustumPlanes;
using render_gl::checkGl;
using render_gl::GpuVertex;
using render_gl::linkProgram;
using render_gl::projectionMatrix;

// A spatial cell of a mesh: a contiguous index range culled on its own, so a tree beside or
// above the camera costs only its part in view, and given its own level of detail, so the far
// side of a tree beside the camera is not drawn at full detail.
struct IndexRange {
  GLsizei first_index = 0;
  GLsizei index_count = 0;
  GLuint first_vertex = 0, last_vertex = 0;  // the range's vertices (for glDrawRangeElements)
};

// Inside a cell, triangles are grouped by part type, each group with contiguous indices and
// vertices, so that a pass drawing only some types (visibility of fruit without occluders) draws
// only their triangles instead of shading everything and discarding fragments.
struct GpuCell : IndexRange {
  Eigen::AlignedBox3f bounds;     // of its triangles
  // Its parts, each once, with a sphere round its triangles in the cell (for the moving parts'
  // culling bound).
  struct PartSphere {
    PartId id;
    Eigen::Vector3f centre_m;
    float radius_m;
  };
  std::vector<PartSphere> parts;
  float grow_m = 0.0f;            // how far its parts can move now: culling grows its box by it
  int growth_group = -1;          // its index in Impl::growth_groups (-1: nothing in it moves)
  Eigen::AlignedBox3f grid_box;   // its cube of the cull_cell_size_m grid (same at every LOD); empty: no grid
  bool large_triangles = false;   // its triangles have an edge over kLargeTriangleEdgeM (else none has): shadows per fragment
  std::array<IndexRange, kPartTypeCount> by_type;
};

// Shadows are looked up per vertex on cells of small triangles (leaves, twigs, fruit: a leaf is
// in a sunfleck or not, nearly whole) and per fragment where a triangle is longer than this
// (the ground, structures, long trunk segments), which a shadow crosses.
constexpr float kLargeTriangleEdgeM = 0.3f;

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei index_count = 0;
  std::size_t triangle_count = 0;
  std::vector<GpuCell> cells;
  bool alias = false;  // a thinned level with no leaf to thin: draw the scene LOD instead
};

struct GpuChunk {
  Eigen::AlignedBox3f bounds;
  float grow_m = 0.0f;  // the largest of its cells' grow_m
  std::vector<GpuMesh> lods;
  std::vector<float> lod_max_distance_m;
  std::vector<GpuMesh> thinned;  // one per RendererParams::thinned_lods entry (may be empty meshes)
};

struct Draw {
  double distance;
  const GpuMesh* mesh;
  const GpuCell* cell;  // nullptr: the whole mesh
};

struct Framebuffer {
  GLuint fbo = 0, color = 0, part = 0, depth_buffer = 0;
};

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

std::string RendererParams::validate() const {
  std::ostringstream why;
  if (!sun_direction.allFinite() || sun_direction.norm() < 1e-6f) {
    why << "sun_direction must be a finite non-zero vector";
  } else if (!(std::isfinite(ambient) && ambient >= 0.0f && std::isfinite(diffuse) && diffuse >= 0.0f)) {
    why << "ambient and diffuse must be >= 0";
  } else if (gl_major_version * 10 + gl_minor_version < 33) {
    why << "gl version " << gl_major_version << "." << gl_minor_version << " is below the 3.3 the shaders need";
  } else if (!(std::isfinite(lod_distance_scale) && lod_distance_scale > 0.0f)) {
    why << "lod_distance_scale must be > 0";
  } else if (!(std::isfinite(sky.zenith_luminance) && sky.zenith_luminance > 0.0f)) {
    why << "sky.zenith_luminance must be > 0";
  } else if (!(std::isfinite(sky.visibility_m) && sky.visibility_m > 0.0f)) {
    why << "sky.visibility_m must be > 0";
  } else if (!(std::isfinite(sky.rayleigh_optical_depth) && sky.rayleigh_optical_depth >= 0.0f)) {
    why << "sky.rayleigh_optical_depth must be >= 0";
  } else if (!(std::isfinite(cull_cell_size_m) && cull_cell_size_m >= 0.0f)) {
    why << "cull_cell_size_m must be >= 0";
  } else if (llvmpipe_threads < 0) {
    why << "llvmpipe_threads must be >= 0";
  } else if (raster_flush_triangles < 0) {
    why << "raster_flush_triangles must be >= 0";
  } else if (!(leaf_transmittance >= 0.0f && leaf_transmittance <= 1.0f)) {
    why << "leaf_transmittance must be in [0, 1]";
  } else if (shadow_map_size_px != 0 && (shadow_map_size_px < 64 || shadow_map_size_px > 16384)) {
    why << "shadow_map_size_px must be 0 (no shadows) or in [64, 16384], got " << shadow_map_size_px;
  }
  for (std::size_t i = 0; i < thinned_lods.size() && why.str().empty(); ++i) {
    const ThinnedLodParams& t = thinned_lods[i];
    if (!(t.leaf_keep_fraction > 0.0f && t.leaf_keep_fraction <= 1.0f)) {
      why << "thinned_lods[" << i << "].leaf_keep_fraction must be in (0, 1]";
    } else if (!(t.from_distance_m >= 0.0f) || (i > 0 && t.from_distance_m < thinned_lods[i - 1].from_distance_m)) {
      why << "thinned_lods[" << i << "].from_distance_m must be >= 0 and ascending";
    }
  }
  return why.str();
}

struct OsmesaRenderer::Impl {
  RendererParams params;
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> dummy_buffer = std::vector<std::uint8_t>(4 * 4 * 4);
  // [masked][moving]: the part-type discard, and the moving parts' rig.
  GLuint programs[2][2] = {{0, 0}, {0, 0}};
  // The sun's shadow map (RendererParams::shadow_map_size_px > 0): drawn from every chunk that
  // casts, at rest and at full detail, on the first RGB render after the geometry changed.
  GLuint shadowed_programs[2] = {0, 0};  // per vertex, per fragment (static scenes only)
  // The sky dome (RendererParams::sky_model): rings of unit directions, finer near the horizon.
  // The sky's colours depend on the sun alone and are made once; the ground's below the horizon
  // on the camera's height, made again when it changes.
  GLuint sky_program = 0, sky_vao = 0, sky_vbo = 0, sky_ibo = 0;
  GLsizei sky_index_count = 0;
  std::vector<Eigen::Vector3f> sky_directions;
  std::vector<float> sky_vertices;  // per vertex: direction (3), colour (3)
  bool has_distant_ground = false;
  Eigen::Vector3f distant_ground_lit = Eigen::Vector3f::Zero();  // 0..1, lit as open ground
  float distant_ground_z = 0.0f;
  double sky_height_m = std::numeric_limits<double>::quiet_NaN();  // the ground colours were made for it
  GLuint shadow_program = 0, shadow_fbo = 0, shadow_texture = 0;
  GLuint shadow_samplers[2] = {0, 0};  // bilinear, nearest (both comparing)
  int shadow_size_px = 0;
  bool shadow_stale = true;
  bool shadow_empty = true;  // nothing casts: the shadowed programs are not needed
  render_shadow::ShadowFrame shadow_frame;
  GLuint part_type_buffer = 0, part_type_texture = 0;
  GLsizei part_type_count = 0;
  // The moving parts' rig (setPartRig) and state (setPartMotion), each a texture buffer the
  // vertex shader reads: slot per part id (R32UI), 3 RGBA32F rows per slot, 2 RGBA32F texels of
  // flutter per part id.
  enum { kSlotTable, kSlotRows, kFlutterTable, kRigBuffers };
  GLuint rig_buffers[kRigBuffers] = {0, 0, 0}, rig_textures[kRigBuffers] = {0, 0, 0};
  bool moving = false;
  GLint rig_count = 0;
  bool has_flutter = false;
  std::uint32_t slot_count = 0;
  float time_s = 0.0f;
  std::vector<float> slot_rows;      // setPartMotion's upload, reused from frame to frame
  // The rig last set, kept to bound chunks added after it.
  std::vector<std::uint32_t> slot_by_part_id;
  std::vector<PartRigTable::Flutter> flutter_by_part_id;

  // The moving parts' culling bound, anew for every setPartMotion. A slot's motion M = (R, t)
  // moves a point p by |M p - p| <= |M c - c| + |R - I| |p - c| for any point c, and the spectral
  // norm |R - I| = 2 sin(angle / 2) = sqrt(3 - trace R). So each slot keeps one reference point c,
  // and each group of cells (one grid cube at every level of detail) the farthest its points lie
  // from the reference of each slot it holds: per frame, one multiply-add per (group, slot). A
  // leaf's flutter by at most `a` about its base moves it by at most a |p - base| first.
  struct GrowthTerm {
    std::uint32_t slot;  // 1-based
    float reach_m;       // the group's points (after their flutter) from the slot's reference [m]
  };
  struct GrowthGroup {
    std::uint32_t first_term = 0, term_count = 0;
    float flutter_m = 0.0f;  // how far flutter moves its points, at most [m]
    float grow_m = 0.0f;     // this state's bound [m]
  };
  std::vector<GrowthGroup> growth_groups;
  std::vector<GrowthTerm> growth_terms;
  std::vector<Eigen::Vector3f> slot_reference_m;  // per slot - 1
  std::vector<float> slot_shift_m, slot_turn;     // per slot - 1, this state: |M c - c|, |R - I|

  // (Re)fills rig texture buffer `which` with `bytes` of `format` texels (at least one texel).
  void uploadRigBuffer(int which, GLenum format, const void* data, std::size_t bytes, GLenum usage) {
    glBindBuffer(GL_TEXTURE_BUFFER, rig_buffers[which]);
    glBufferData(GL_TEXTURE_BUFFER, std::max<std::size_t>(bytes, 16), bytes ? data : nullptr, usage);
    glBindTexture(GL_TEXTURE_BUFFER, rig_textures[which]);
    glTexBuffer(GL_TEXTURE_BUFFER, format, rig_buffers[which]);
  }

  std::uint32_t slotOf(PartId id) const { return id < slot_by_part_id.size() ? slot_by_part_id[id] : 0; }
  const PartRigTable::Flutter* flutterOf(PartId id) const {
    if (id >= flutter_by_part_id.size() || !(flutter_by_part_id[id].amplitude_rad > 0.0f)) return nullptr;
    return &flutter_by_part_id[id];
  }

  // Groups the cells and fixes each group's terms for the installed rig. `new_references`
  // (setPartRig): each slot's reference becomes the rig's pivot, or else the mean centre of its
  // parts; otherwise (a chunk added later) the references stay, for the shifts of the motion
  // already set: the bound holds for any reference.
  void buildGrowthGroups(bool new_references, const std::vector<Eigen::Vector3f>& pivots) {
    growth_groups.clear();
    growth_terms.clear();
    std::vector<std::vector<const GpuCell::PartSphere*>> members;  // per group
    for (GpuChunk& chunk : chunks) {
      std::map<std::array<float, 3>, int> by_cube;
      for (auto* list : {&chunk.lods, &chunk.thinned})
        for (GpuMesh& mesh : *list)
          for (GpuCell& cell : mesh.cells) {
            cell.growth_group = -1;
            if (!moving) continue;
            int g = static_cast<int>(members.size());
            if (!cell.grid_box.isEmpty()) {
              const std::array<float, 3> key{cell.grid_box.min().x(), cell.grid_box.min().y(), cell.grid_box.min().z()};
              g = by_cube.emplace(key, g).first->second;
            }
            if (g == static_cast<int>(members.size())) members.emplace_back();
            cell.growth_group = g;
            for (const GpuCell::PartSphere& p : cell.parts)
              if (slotOf(p.id) > 0 || flutterOf(p.id)) members[g].push_back(&p);
          }
    }
    if (!moving) return;
    if (new_references && !pivots.empty()) {
      slot_reference_m = pivots;
    } else if (new_references) {
      slot_reference_m.assign(slot_count, Eigen::Vector3f::Zero());
      std::vector<int> count(slot_count, 0);
      for (const auto& group : members)
        for (const GpuCell::PartSphere* p : group)
          if (const std::uint32_t k = slotOf(p->id); k > 0) {
            slot_reference_m[k - 1] += p->centre_m;
            ++count[k - 1];
          }
      for (std::uint32_t k = 0; k < slot_count; ++k)
        if (count[k] > 0) slot_reference_m[k] /= static_cast<float>(count[k]);
    }
    growth_groups.resize(members.size());
    std::vector<GrowthTerm> terms;
    for (std::size_t g = 0; g < members.size(); ++g) {
      GrowthGroup& group = growth_groups[g];
      terms.clear();
      for (const GpuCell::PartSphere* p : members[g]) {
        float flutter = 0.0f;
        if (const PartRigTable::Flutter* f = flutterOf(p->id)) {
          // From the triangles as drawn: a thinned level's leaves are enlarged about their centroid.
          flutter = f->amplitude_rad * ((f->base_m - p->centre_m).norm() + p->radius_m);
          group.flutter_m = std::max(group.flutter_m, flutter);
        }
        if (const std::uint32_t k = slotOf(p->id); k > 0)
          terms.push_back({k, (p->centre_m - slot_reference_m[k - 1]).norm() + p->radius_m + flutter});
      }
      // One term per slot: the farthest of its parts.
      std::sort(terms.begin(), terms.end(), [](const GrowthTerm& a, const GrowthTerm& b) {
        return a.slot < b.slot || (a.slot == b.slot && a.reach_m > b.reach_m);
      });
      group.first_term = static_cast<std::uint32_t>(growth_terms.size());
      for (std::size_t i = 0; i < terms.size(); ++i)
        if (i == 0 || terms[i].slot != terms[i - 1].slot) growth_terms.push_back(terms[i]);
      group.term_count = static_cast<std::uint32_t>(growth_terms.size()) - group.first_term;
    }
  }

  // Each slot's shift and turn in the state `slot_transforms` (setPartMotion).
  void setSlotBounds(const std::vector<Eigen::Isometry3f>& slot_transforms) {
    slot_shift_m.resize(slot_count);
    slot_turn.resize(slot_count);
    for (std::uint32_t k = 0; k < slot_count; ++k) {
      const Eigen::Isometry3f& m = slot_transforms[k];
      const Eigen::Vector3f& c = slot_reference_m[k];
      slot_shift_m[k] = (m * c - c).norm();
      slot_turn[k] = std::sqrt(std::max(0.0f, 3.0f - m.linear().trace()));
    }
  }

  // The state's bound of every group, cell and chunk (after setSlotBounds or a new chunk).
  void updateGrowth() {
    for (GrowthGroup& group : growth_groups) {
      float carried = 0.0f;
      for (std::uint32_t i = group.first_term; i < group.first_term + group.term_count; ++i) {
        const GrowthTerm& term = growth_terms[i];
        carried = std::max(carried, slot_shift_m[term.slot - 1] + slot_turn[term.slot - 1] * term.reach_m);
      }
      // A hair more for the float rounding of the shader's motion and of this bound.
      const float bound = group.flutter_m + carried;
      group.grow_m = bound > 0.0f ? 1e-4f + 1.0001f * bound : 0.0f;
    }
    for (GpuChunk& chunk : chunks) {
      chunk.grow_m = 0.0f;
      for (auto* list : {&chunk.lods, &chunk.thinned})
        for (GpuMesh& mesh : *list)
          for (GpuCell& cell : mesh.cells) {
            cell.grow_m = cell.growth_group >= 0 ? growth_groups[cell.growth_group].grow_m : 0.0f;
            chunk.grow_m = std::max(chunk.grow_m, cell.grow_m);
          }
    }
  }
  std::vector<GpuChunk> chunks;
  std::map<std::pair<int, int>, Framebuffer> framebuffers;
  std::vector<std::uint8_t> rgba_scratch;
  std::vector<PartType> part_types;
  std::function<float(const Eigen::Vector3f&)> sky_view;  // ambient occlusion at upload (setSkyView)
  // False once setPartTypes changed the types of uploaded meshes: their per-type groups are stale,
  // and type-masked passes fall back to discarding in the fragment shader.
  bool type_groups_valid = true;
  std::vector<Draw> draws;

  // As the masked fragment shader sees it: ids outside the table are kStructure.
  PartType partType(PartId id) const { return id < part_types.size() ? part_types[id] : PartType::kStructure; }
  // GL 4.5 / ARB_clip_control, which libOSMesa does not export as a symbol.
  void (*clip_control)(GLenum origin, GLenum depth) = nullptr;

  void makeCurrent() {
    if (!OSMesaMakeCurrent(context, dummy_buffer.data(), GL_UNSIGNED_BYTE, 4, 4)) {
      throw RenderError("render: OSMesaMakeCurrent failed");
    }
  }

  // The level of detail at `distance` [m, before lod_distance_scale]: 0..lods-1 are the scene's
  // LODs, lods.size() + t the thinned LOD t. Never decreases with distance.
  std::size_t levelAt(const GpuChunk& chunk, double distance) const {
    const double lod_distance = distance * params.lod_distance_scale;
    std::size_t level = 0;
    while (level + 1 < chunk.lods.size() && lod_distance > chunk.lod_max_distance_m[level]) ++level;
    for (std::size_t t = 0; t < chunk.thinned.size(); ++t) {
      if (lod_distance >= params.thinned_lods[t].from_distance_m && !chunk.thinned[t].alias) level = chunk.lods.size() + t;
    }
    return level;
  }
  const GpuMesh& levelMesh(const GpuChunk& chunk, std::size_t level) const {
    return level < chunk.lods.size() ? chunk.lods[level] : chunk.thinned[level - chunk.lods.size()];
  }

  // Everything but a chunk of ground only (nothing lies below it) casts; ground is known by its
  // parts' type (setPartTypes).
  bool castsShadow(const GpuChunk& chunk) const {
    for (const GpuCell& cell : chunk.lods[0].cells)
      for (const GpuCell::PartSphere& part : cell.parts)
        if (partType(part.id) != PartType::kGround) return true;
    return false;
  }

  void updateShadowMap() {
    shadow_stale = false;
    Eigen::AlignedBox3f casters;
    float lowest_z = std::numeric_limits<float>::infinity();
    std::vector<const GpuChunk*> casting;
    for (const GpuChunk& chunk : chunks) {
      lowest_z = std::min(lowest_z, chunk.bounds.min().z());
      if (!castsShadow(chunk)) continue;
      casters.extend(chunk.bounds);
      casting.push_back(&chunk);
    }
    shadow_empty = casters.isEmpty();
    if (shadow_empty) return;
    if (!shadow_texture) {
      GLint max_size = 0;
      glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
      shadow_size_px = std::min(params.shadow_map_size_px, static_cast<int>(max_size));
      glGenTextures(1, &shadow_texture);
      glBindTexture(GL_TEXTURE_2D, shadow_texture);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, shadow_size_px, shadow_size_px, 0, GL_DEPTH_COMPONENT,
                   GL_FLOAT, nullptr);
      // Read through two sampler objects, both comparing depths: bilinear (percentage-closer
      // filtering) per fragment, nearest per vertex. The map's two-texel border holds no caster
      // (fitShadowFrame), so clamping to its edge reads outside as lit.
      glGenSamplers(2, shadow_samplers);
      for (int k = 0; k < 2; ++k) {
        const GLint filter = k == 0 ? GL_LINEAR : GL_NEAREST;
        glSamplerParameteri(shadow_samplers[k], GL_TEXTURE_MIN_FILTER, filter);
        glSamplerParameteri(shadow_samplers[k], GL_TEXTURE_MAG_FILTER, filter);
        glSamplerParameteri(shadow_samplers[k], GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glSamplerParameteri(shadow_samplers[k], GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glSamplerParameteri(shadow_samplers[k], GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
        glSamplerParameteri(shadow_samplers[k], GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
      }
      glGenFramebuffers(1, &shadow_fbo);
      glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_texture, 0);
      glDrawBuffer(GL_NONE);
      glReadBuffer(GL_NONE);
      const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
      if (status != GL_FRAMEBUFFER_COMPLETE) {
        std::ostringstream why;
        why << "render: shadow map " << shadow_size_px << "x" << shadow_size_px << " incomplete (status 0x" << std::hex
            << status << ")";
        throw RenderError(why.str());
      }
      shadow_program = render_gl::linkShadowProgram();
      shadowed_programs[0] = linkProgram(false, false, render_gl::Shadows::kPerVertex);
      shadowed_programs[1] = linkProgram(false, false, render_gl::Shadows::kPerFragment);
    }
    shadow_frame = render_shadow::fitShadowFrame(params.sun_direction, casters, lowest_z, shadow_size_px);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glViewport(0, 0, shadow_size_px, shadow_size_px);
    clip_control(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);  // leaves cast from both sides
    const float farthest = 1.0f;
    glClearBufferfv(GL_DEPTH, 0, &farthest);
    // A slope-scaled bias keeps a surface from shadowing itself where it runs along the rays.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.5f, 2.0f);
    glUseProgram(shadow_program);
    glUniformMatrix4fv(glGetUniformLocation(shadow_program, "u_light_clip"), 1, GL_FALSE, shadow_frame.clip.data());
    std::size_t since_flush = 0;
    for (const GpuChunk* chunk : casting) {
      const GpuMesh& mesh = chunk->lods[0];
      if (mesh.index_count == 0) continue;
      glBindVertexArray(mesh.vao);
      glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
      since_flush += mesh.triangle_count;
      if (params.raster_flush_triangles > 0 && since_flush >= static_cast<std::size_t>(params.raster_flush_triangles)) {
        glFlush();
        since_flush = 0;
      }
    }
    glBindVertexArray(0);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    checkGl("shadow map");
  }

  Framebuffer& framebuffer(int w, int h) {
    auto it = framebuffers.find({w, h});
    if (it != framebuffers.end()) return it->second;
    Framebuffer fb;
    glGenFramebuffers(1, &fb.fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fb.fbo);
    auto makeTarget = [&](GLuint* rb, GLenum format, GLenum attachment) {
      glGenRenderbuffers(1, rb);
      glBindRenderbuffer(GL_RENDERBUFFER, *rb);
      glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, *rb);
    };
    makeTarget(&fb.color, GL_RGBA8, GL_COLOR_ATTACHMENT0);
    makeTarget(&fb.part, GL_R32UI, GL_COLOR_ATTACHMENT1);
    makeTarget(&fb.depth_buffer, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      std::ostringstream s;
      s << "render: framebuffer " << w << "x" << h << " incomplete (status 0x" << std::hex << status << ")";
      throw RenderError(s.str());
    }
    checkGl("framebuffer creation");
    return framebuffers.emplace(std::make_pair(w, h), fb).first->second;
  }

  GpuMesh upload(const TriangleMesh& mesh) {
    // Vertices are emitted per (cell, original vertex, part): shared vertices are split across
    // parts (the flat part id is exact per triangle) and across cells (each cell's vertices are
    // one contiguous range, so a cell's draw makes llvmpipe shade only its own vertices).
    std::vector<GpuVertex> vertices;
    vertices.reserve(mesh.vertexCount());
    std::unordered_map<std::uint64_t, std::uint32_t> in_cell;
    std::vector<std::uint32_t> indices;
    indices.reserve(mesh.triangleCount() * 3);
    // The alpha byte: bit 7 set for a leaf (it lets leaf_transmittance of the sun through to its
    // shaded side), bits 0-6 the share of the sky the vertex sees (127: all of it).
    const bool occlusion = params.ambient_occlusion && sky_view;
    auto packed_alpha = [&](PartId part, const Eigen::Vector3f& p) -> std::uint8_t {
      const float sky = occlusion ? std::clamp(sky_view(p), 0.0f, 1.0f) : 1.0f;
      return static_cast<std::uint8_t>((partType(part) == PartType::kLeaf ? 128 : 0) + std::lround(127.0f * sky));
    };
    auto emit = [&](int v, PartId part) -> std::uint32_t {
      const std::uint64_t key = (static_cast<std::uint64_t>(v) << 32) | part;
      auto it = in_cell.find(key);
      if (it != in_cell.end()) return it->second;
      GpuVertex g;
      for (int k = 0; k < 3; ++k) {
        g.position[k] = mesh.vertices_m[v][k];
        g.normal[k] = mesh.normals.empty() ? 0.0f : mesh.normals[v][k];
      }
      const Rgb8 c = mesh.colors.empty() ? Rgb8{200, 200, 200} : mesh.colors[v];
      g.color[0] = c.r;
      g.color[1] = c.g;
      g.color[2] = c.b;
      g.color[3] = packed_alpha(part, mesh.vertices_m[v]);
      g.part_id = part;
      const auto index = static_cast<std::uint32_t>(vertices.size());
      vertices.push_back(g);
      in_cell.emplace(key, index);
      return index;
    };
    // Triangles grouped by cell (stable order inside a cell). A small part (extent up to half a
    // cell: leaves, fruit, twigs) goes whole to the cell of its triangle-corner centroid, which
    // thinLeaves' scaling about that same centroid does not move: the part lands in the same cell
    // at every LOD, so choosing LODs per cell never draws half a leaf, or a leaf twice. Larger
    // parts are split by triangle centroid.
    const float cell = params.cull_cell_size_m;
    auto keyOf = [cell](const Eigen::Vector3f& p) {
      return std::array<int, 3>{static_cast<int>(std::floor(p.x() / cell)), static_cast<int>(std::floor(p.y() / cell)),
                                static_cast<int>(std::floor(p.z() / cell))};
    };
    struct PartExtent {
      Eigen::AlignedBox3f box;
      Eigen::Vector3f corner_sum = Eigen::Vector3f::Zero();
      int corners = 0;
    };
    std::unordered_map<PartId, PartExtent> parts;
    if (cell > 0.0f) {
      for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        PartExtent& e = parts[mesh.triangle_part_ids[t]];
        for (int k = 0; k < 3; ++k) {
          e.box.extend(mesh.vertices_m[mesh.triangles[t][k]]);
          e.corner_sum += mesh.vertices_m[mesh.triangles[t][k]];
        }
        e.corners += 3;
      }
    }
    // Large triangles get a cell of their own beside the small ones of the same grid cube, so
    // that shadows are looked up per fragment only where they need to be (kLargeTriangleEdgeM).
    std::map<std::array<int, 4>, std::vector<std::size_t>> by_cell;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
      std::array<int, 3> grid{0, 0, 0};
      if (cell > 0.0f) {
        const PartExtent& e = parts[mesh.triangle_part_ids[t]];
        if (e.box.sizes().maxCoeff() <= 0.5f * cell) {
          grid = keyOf(e.corner_sum / static_cast<float>(e.corners));
        } else {
          grid = keyOf((mesh.vertices_m[mesh.triangles[t][0]] + mesh.vertices_m[mesh.triangles[t][1]] +
                        mesh.vertices_m[mesh.triangles[t][2]]) / 3.0f);
        }
      }
      bool large = false;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3f edge = mesh.vertices_m[mesh.triangles[t][k]] - mesh.vertices_m[mesh.triangles[t][(k + 1) % 3]];
        large = large || edge.squaredNorm() > kLargeTriangleEdgeM * kLargeTriangleEdgeM;
      }
      by_cell[{grid[0], grid[1], grid[2], large ? 1 : 0}].push_back(t);
    }
    GpuMesh g;
    for (auto& kv : by_cell) {
      std::stable_sort(kv.second.begin(), kv.second.end(), [&](std::size_t a, std::size_t b) {
        return partType(mesh.triangle_part_ids[a]) < partType(mesh.triangle_part_ids[b]);
      });
      GpuCell c;
      c.large_triangles = kv.first[3] != 0;
      if (cell > 0.0f) {
        const Eigen::Vector3f lo(kv.first[0] * cell, kv.first[1] * cell, kv.first[2] * cell);
        c.grid_box = Eigen::AlignedBox3f(lo, lo + Eigen::Vector3f::Constant(cell));
      }
      in_cell.clear();
      c.first_vertex = static_cast<GLuint>(vertices.size());
      c.first_index = static_cast<GLsizei>(indices.size());
      for (std::size_t t : kv.second) {
        const PartId part = mesh.triangle_part_ids[t];
        IndexRange& group = c.by_type[static_cast<int>(partType(part))];
        if (group.index_count == 0) {
          group.first_index = static_cast<GLsizei>(indices.size());
          group.first_vertex = static_cast<GLuint>(vertices.size());
        }
        for (int k = 0; k < 3; ++k) {
          indices.push_back(emit(mesh.triangles[t][k], part));
          c.bounds.extend(mesh.vertices_m[mesh.triangles[t][k]]);
        }
        group.index_count += 3;
        // A vertex belongs to one part, so to one type: the group's vertices are contiguous.
        group.last_vertex = static_cast<GLuint>(vertices.size()) - 1;
      }
      c.index_count = static_cast<GLsizei>(indices.size()) - c.first_index;
      c.last_vertex = static_cast<GLuint>(vertices.size()) - 1;
      std::map<PartId, Eigen::AlignedBox3f> part_boxes;
      for (std::size_t t : kv.second) {
        Eigen::AlignedBox3f& box = part_boxes[mesh.triangle_part_ids[t]];
        for (int k = 0; k < 3; ++k) box.extend(mesh.vertices_m[mesh.triangles[t][k]]);
      }
      c.parts.reserve(part_boxes.size());
      for (const auto& [id, box] : part_boxes) c.parts.push_back({id, box.center(), 0.5f * box.diagonal().norm()});
      g.cells.push_back(c);
    }
    g.index_count = static_cast<GLsizei>(indices.size());
    g.triangle_count = mesh.triangleCount();
    if (indices.empty()) return g;
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(GpuVertex), vertices.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &g.ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(std::uint32_t), indices.data(), GL_STATIC_DRAW);
    const auto stride = static_cast<GLsizei>(sizeof(GpuVertex));
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(GpuVertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(GpuVertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride, reinterpret_cast<void*>(offsetof(GpuVertex, color)));
    glEnableVertexAttribArray(3);
    glVertexAttribIPointer(3, 1, GL_UNSIGNED_INT, stride, reinterpret_cast<void*>(offsetof(GpuVertex, part_id)));
    glBindVertexArray(0);
    checkGl("mesh upload");
    return g;
  }

  void buildSkyDome() {
    static const float kElevationsDeg[] = {-90, -60, -40, -25, -15, -10, -6, -4, -2.5f, -1.5f, -0.8f, -0.3f, 0,
                                           0.3f, 0.8f, 1.5f, 2.5f, 4, 6, 10, 15, 20, 30, 40, 50, 60, 75, 90};
    constexpr int kRings = sizeof(kElevationsDeg) / sizeof(kElevationsDeg[0]);
    constexpr int kAzimuths = 96;  // 3.75 deg
    const Eigen::Vector3f sun = params.sun_direction.normalized();
    sky_directions.clear();
    for (int r = 0; r < kRings; ++r) {
      const float el = kElevationsDeg[r] * static_cast<float>(M_PI / 180.0);
      for (int a = 0; a <= kAzimuths; ++a) {
        const float az = 2.0f * static_cast<float>(M_PI) * a / kAzimuths;
        sky_directions.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      }
    }
    std::vector<std::uint32_t> indices;
    for (int r = 0; r + 1 < kRings; ++r)
      for (int a = 0; a < kAzimuths; ++a) {
        const std::uint32_t i0 = r * (kAzimuths + 1) + a, i1 = i0 + 1, j0 = i0 + kAzimuths + 1, j1 = j0 + 1;
        indices.insert(indices.end(), {i0, i1, j1, i0, j1, j0});
      }
    sky_index_count = static_cast<GLsizei>(indices.size());
    sky_vertices.assign(sky_directions.size() * 6, 0.0f);
    for (std::size_t i = 0; i < sky_directions.size(); ++i) {
      const Eigen::Vector3f color = skyColor(params.sky, sky_directions[i], sun);
      for (int k = 0; k < 3; ++k) {
        sky_vertices[6 * i + k] = sky_directions[i][k];
        sky_vertices[6 * i + 3 + k] = color[k];
      }
    }
    sky_program = render_gl::linkSkyProgram();
    glGenVertexArrays(1, &sky_vao);
    glGenBuffers(1, &sky_vbo);
    glGenBuffers(1, &sky_ibo);
    glBindVertexArray(sky_vao);
    glBindBuffer(GL_ARRAY_BUFFER, sky_vbo);
    glBufferData(GL_ARRAY_BUFFER, sky_vertices.size() * sizeof(float), sky_vertices.data(), GL_DYNAMIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, sky_ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(std::uint32_t), indices.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    glBindVertexArray(0);
    checkGl("sky dome");
  }

  // Draws the dome where nothing else is: at window depth 0 (reversed Z's far plane, the cleared
  // value) with GL_GEQUAL, into the colour image alone, writing no depth.
  void drawSkyDome(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, double camera_z, float exposure,
                   const GLenum (&buffers)[2]) {
    if (!sky_program) buildSkyDome();
    const double height = std::max(0.0, camera_z - distant_ground_z);
    if (has_distant_ground && !(std::abs(height - sky_height_m) < 1e-3)) {
      const Eigen::Vector3f sun = params.sun_direction.normalized();
      for (std::size_t i = 0; i < sky_directions.size(); ++i) {
        if (!(sky_directions[i].z() < 0.0f)) continue;
        const Eigen::Vector3f c = distantGroundColor(params.sky, sky_directions[i], sun, distant_ground_lit, height);
        for (int k = 0; k < 3; ++k) sky_vertices[6 * i + 3 + k] = c[k];
      }
      glBindBuffer(GL_ARRAY_BUFFER, sky_vbo);
      glBufferSubData(GL_ARRAY_BUFFER, 0, sky_vertices.size() * sizeof(float), sky_vertices.data());
      sky_height_m = height;
    }
    glUseProgram(sky_program);
    glUniformMatrix4fv(glGetUniformLocation(sky_program, "u_world_to_optical"), 1, GL_FALSE, view.data());
    glUniformMatrix4fv(glGetUniformLocation(sky_program, "u_projection"), 1, GL_FALSE, projection.data());
    glUniform1f(glGetUniformLocation(sky_program, "u_exposure"), exposure);
    const GLenum colour_only[2] = {GL_COLOR_ATTACHMENT0, GL_NONE};
    glDrawBuffers(2, colour_only);
    glDepthMask(GL_FALSE);
    glDepthFunc(GL_GEQUAL);
    glBindVertexArray(sky_vao);
    glDrawElements(GL_TRIANGLES, sky_index_count, GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
    glDepthFunc(GL_GREATER);
    glDepthMask(GL_TRUE);
    glDrawBuffers(2, buffers);
    checkGl("sky dome draw");
  }

  ~Impl() {
    if (!context) return;
    OSMesaMakeCurrent(context, dummy_buffer.data(), GL_UNSIGNED_BYTE, 4, 4);
    for (auto& c : chunks) {
      for (auto* list : {&c.lods, &c.thinned}) {
        for (auto& m : *list) {
          glDeleteBuffers(1, &m.vbo);
          glDeleteBuffers(1, &m.ibo);
          glDeleteVertexArrays(1, &m.vao);
        }
      }
    }
    for (auto& kv : framebuffers) {
      Framebuffer& fb = kv.second;
      GLuint rbs[3] = {fb.color, fb.part, fb.depth_buffer};
      glDeleteRenderbuffers(3, rbs);
      glDeleteFramebuffers(1, &fb.fbo);
    }
    glDeleteTextures(kRigBuffers, rig_textures);
    glDeleteBuffers(kRigBuffers, rig_buffers);
    if (part_type_texture) glDeleteTextures(1, &part_type_texture);
    if (part_type_buffer) glDeleteBuffers(1, &part_type_buffer);
    for (auto& pair : programs)
      for (GLuint p : pair)
        if (p) glDeleteProgram(p);
    for (GLuint p : shadowed_programs)
      if (p) glDeleteProgram(p);
    if (shadow_program) glDeleteProgram(shadow_program);
    if (sky_program) glDeleteProgram(sky_program);
    if (sky_vao) glDeleteVertexArrays(1, &sky_vao);
    if (sky_vbo) glDeleteBuffers(1, &sky_vbo);
    if (sky_ibo) glDeleteBuffers(1, &sky_ibo);
    if (shadow_fbo) glDeleteFramebuffers(1, &shadow_fbo);
    if (shadow_texture) glDeleteTextures(1, &shadow_texture);
    if (shadow_samplers[0]) glDeleteSamplers(2, shadow_samplers);
    OSMesaDestroyContext(context);
  }
};

OsmesaRenderer::OsmesaRenderer(const RendererParams& params) : impl_(new Impl) {
  const std::string why = params.validate();
  if (!why.empty()) throw RenderError("render: invalid RendererParams: " + why);
  impl_->params = params;
  if (params.llvmpipe_threads > 0) {
    // Does not override a user's choice; must happen before the first context exists.
    setenv("LP_NUM_THREADS", std::to_string(params.llvmpipe_threads).c_str(), 0);
  }
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA,
                         OSMESA_DEPTH_BITS, 0,
                         OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, params.gl_major_version,
                         OSMESA_CONTEXT_MINOR_VERSION, params.gl_minor_version,
                         0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->context) {
    std::ostringstream s;
    s << "render: OSMesa could not create an OpenGL " << params.gl_major_version << "." << params.gl_minor_version
      << " core-profile context (is Mesa's libOSMesa with llvmpipe installed? Debian: libosmesa6)";
    throw RenderError(s.str());
  }
  impl_->makeCurrent();
  impl_->clip_control = reinterpret_cast<void (*)(GLenum, GLenum)>(OSMesaGetProcAddress("glClipControl"));
  if (!impl_->clip_control) {
    throw RenderError("render: the OpenGL context lacks glClipControl (GL 4.5 / ARB_clip_control, Mesa >= 17), "
                      "needed for the reversed-Z depth buffer");
  }
  for (int masked = 0; masked < 2; ++masked)
    for (int moving = 0; moving < 2; ++moving) impl_->programs[masked][moving] = linkProgram(masked, moving, render_gl::Shadows::kNone);
  glGenBuffers(1, &impl_->part_type_buffer);
  glGenTextures(1, &impl_->part_type_texture);
  glGenBuffers(Impl::kRigBuffers, impl_->rig_buffers);
  glGenTextures(Impl::kRigBuffers, impl_->rig_textures);
  setPartTypes({});
  checkGl("context setup");
}

OsmesaRenderer::~OsmesaRenderer() = default;

void OsmesaRenderer::setDistantGround(const Rgb8& color, float height_m, float sky_view) {
  if (!std::isfinite(height_m)) throw RenderError("render: setDistantGround: the height must be finite");
  if (!(sky_view >= 0.0f && sky_view <= 1.0f)) throw RenderError("render: setDistantGround: sky_view must be in [0, 1]");
  Impl& d = *impl_;
  // Level ground in the sun: the sky's light (times its sky view with ambient occlusion) and the
  // beam on a level surface, unshadowed (the "Light" model).
  const float sky = d.params.ambient * (d.params.ambient_occlusion ? sky_view : 1.0f);
  const float light = sky + d.params.diffuse * std::max(0.0f, d.params.sun_direction.normalized().z());
  d.distant_ground_lit = Eigen::Vector3f(color.r, color.g, color.b) / 255.0f * light;
  d.distant_ground_z = height_m;
  d.has_distant_ground = true;
  d.sky_height_m = std::numeric_limits<double>::quiet_NaN();  // the ground's colours are stale
}

std::size_t OsmesaRenderer::addChunk(const Eigen::AlignedBox3f& bounds, const std::vector<TriangleMesh>& lods,
                                     const std::vector<float>& lod_max_distance_m) {
  if (lods.empty()) throw RenderError("render: addChunk: a chunk needs at least one LOD mesh");
  if (lod_max_distance_m.size() != lods.size()) {
    throw RenderError("render: addChunk: " + std::to_string(lods.size()) + " LOD meshes but " +
                      std::to_string(lod_max_distance_m.size()) + " switch distances");
  }
  for (std::size_t i = 0; i < lods.size(); ++i) {
    const std::string why = lods[i].validate();
    if (!why.empty()) throw RenderError("render: addChunk: LOD " + std::to_string(i) + ": " + why);
    if (lods[i].triangle_part_ids.size() != lods[i].triangleCount()) {
      throw RenderError("render: addChunk: LOD " + std::to_string(i) + ": every triangle needs a part id");
    }
    if (!(lod_max_distance_m[i] >= 0.0f) || (i > 0 && lod_max_distance_m[i] < lod_max_distance_m[i - 1])) {
      throw RenderError("render: addChunk: lod_max_distance_m must be >= 0 and ascending");
    }
  }
  impl_->makeCurrent();
  GpuChunk chunk;
  chunk.bounds = bounds;
  for (const auto& m : lods) {
    chunk.bounds.extend(m.bounds());  // an under-sized box would cull visible geometry
    chunk.lods.push_back(impl_->upload(m));
  }
  chunk.lod_max_distance_m = lod_max_distance_m;
  for (const ThinnedLodParams& t : impl_->params.thinned_lods) {
    // Thin the scene's coarsest LOD: beyond the thinning distance, wood and fruit detail matter
    // as little as leaf count (an almond's LOD0 is ~40 % branch triangles).
    const std::size_t source = lods.size() - 1;
    TriangleMesh thin = thinLeaves(lods[source], impl_->part_types, t.leaf_keep_fraction);
    if (t.octahedral_fruit) thin = octahedralFruit(thin, impl_->part_types);
    if (thin.triangleCount() > 0) chunk.bounds.extend(thin.bounds());  // enlarged leaves reach out
    if (thin.triangleCount() == lods[source].triangleCount()) {
      GpuMesh alias;
      alias.alias = true;
      chunk.thinned.push_back(alias);
    } else {
      chunk.thinned.push_back(impl_->upload(thin));
    }
  }
  impl_->chunks.push_back(std::move(chunk));
  impl_->shadow_stale = true;
  if (impl_->moving) {  // a chunk added under a rig: bound its cells too
    impl_->buildGrowthGroups(false, {});
    impl_->updateGrowth();
  }
  return impl_->chunks.size() - 1;
}

std::size_t OsmesaRenderer::addMesh(const TriangleMesh& mesh) {
  return addChunk(mesh.bounds(), {mesh}, {std::numeric_limits<float>::infinity()});
}

void OsmesaRenderer::setSkyView(std::function<float(const Eigen::Vector3f&)> sky_view_at) {
  impl_->sky_view = std::move(sky_view_at);
}

void OsmesaRenderer::setPartTypes(const std::vector<PartType>& type_by_part_id) {
  impl_->makeCurrent();
  std::vector<std::uint8_t> types(std::max<std::size_t>(type_by_part_id.size(), 1),
                                  static_cast<std::uint8_t>(PartType::kStructure));
  for (std::size_t i = 0; i < type_by_part_id.size(); ++i) types[i] = static_cast<std::uint8_t>(type_by_part_id[i]);
  glBindBuffer(GL_TEXTURE_BUFFER, impl_->part_type_buffer);
  glBufferData(GL_TEXTURE_BUFFER, types.size(), types.data(), GL_STATIC_DRAW);
  glBindTexture(GL_TEXTURE_BUFFER, impl_->part_type_texture);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_R8UI, impl_->part_type_buffer);
  impl_->part_type_count = static_cast<GLsizei>(type_by_part_id.size());
  if (!impl_->chunks.empty() && type_by_part_id != impl_->part_types) impl_->type_groups_valid = false;
  impl_->part_types = type_by_part_id;
  impl_->shadow_stale = true;  // what casts depends on the types
  checkGl("part type upload");
}

std::size_t OsmesaRenderer::chunkCount() const { return impl_->chunks.size(); }

Eigen::AlignedBox3f OsmesaRenderer::chunkBounds(std::size_t index) const { return impl_->chunks.at(index).bounds; }

std::uint32_t PartRigTable::slotCount() const {
  std::uint32_t count = 0;
  for (const std::uint32_t slot : slot_by_part_id) count = std::max(count, slot);
  return count;
}

std::string PartRigTable::validate() const {
  std::ostringstream why;
  if (!flutter_by_part_id.empty() && flutter_by_part_id.size() != slot_by_part_id.size()) {
    why << "flutter_by_part_id has " << flutter_by_part_id.size() << " entries for " << slot_by_part_id.size()
        << " part ids (empty or one per id)";
  } else if (!slot_pivots_m.empty() && slot_pivots_m.size() != slotCount()) {
    why << "slot_pivots_m has " << slot_pivots_m.size() << " entries for " << slotCount() << " slots (empty or one per slot)";
  }
  for (std::size_t k = 0; k < slot_pivots_m.size() && why.tellp() == 0; ++k)
    if (!slot_pivots_m[k].allFinite()) why << "slot_pivots_m[" << k << "] is not finite";
  for (std::size_t i = 0; i < flutter_by_part_id.size() && why.tellp() == 0; ++i) {
    const Flutter& f = flutter_by_part_id[i];
    if (!(f.base_m.allFinite() && f.axis.allFinite() && std::isfinite(f.amplitude_rad) && std::isfinite(f.omega_radps) &&
          std::isfinite(f.phase_rad) && f.amplitude_rad >= 0.0f)) {
      why << "flutter_by_part_id[" << i << "] is not finite (or a negative amplitude)";
    } else if (f.amplitude_rad > 0.0f && std::abs(f.axis.norm() - 1.0f) > 1e-3f) {
      why << "flutter_by_part_id[" << i << "].axis is not a unit vector";
    }
  }
  return why.str();
}

void OsmesaRenderer::setPartRig(const PartRigTable& rig) {
  const std::string why = rig.validate();
  if (!why.empty()) throw RenderError("render: setPartRig: " + why);
  Impl& d = *impl_;
  d.makeCurrent();
  d.slot_count = rig.slotCount();
  d.moving = d.slot_count > 0 || !rig.flutter_by_part_id.empty();
  d.rig_count = d.moving ? static_cast<GLint>(rig.slot_by_part_id.size()) : 0;
  d.time_s = 0.0f;
  d.slot_by_part_id = d.moving ? rig.slot_by_part_id : std::vector<std::uint32_t>();
  d.flutter_by_part_id = d.moving ? rig.flutter_by_part_id : std::vector<PartRigTable::Flutter>();
  d.buildGrowthGroups(true, rig.slot_pivots_m);
  d.uploadRigBuffer(Impl::kSlotTable, GL_R32UI, rig.slot_by_part_id.data(),
                    rig.slot_by_part_id.size() * sizeof(std::uint32_t), GL_DYNAMIC_DRAW);
  std::vector<float> flutter;
  flutter.reserve(8 * rig.flutter_by_part_id.size());
  d.has_flutter = false;
  for (const PartRigTable::Flutter& f : rig.flutter_by_part_id) {
    const Eigen::Vector3f scaled = f.axis * f.amplitude_rad;  // the shader takes the amplitude as its length
    flutter.insert(flutter.end(), {scaled.x(), scaled.y(), scaled.z(), f.omega_radps, f.base_m.x(), f.base_m.y(),
                                   f.base_m.z(), f.phase_rad});
    d.has_flutter = d.has_flutter || f.amplitude_rad > 0.0f;
  }
  d.uploadRigBuffer(Impl::kFlutterTable, GL_RGBA32F, flutter.data(), flutter.size() * sizeof(float), GL_DYNAMIC_DRAW);
  // Every slot at rest until the first setPartMotion.
  std::vector<Eigen::Isometry3f> rest(d.slot_count, Eigen::Isometry3f::Identity());
  setPartMotion(rest, 0.0);
  checkGl("part rig upload");
}

void OsmesaRenderer::setPartMotion(const std::vector<Eigen::Isometry3f>& slot_transforms, double time_s) {
  Impl& d = *impl_;
  if (slot_transforms.size() < d.slot_count) {
    throw RenderError("render: setPartMotion: " + std::to_string(slot_transforms.size()) +
                      " transforms for a rig of " + std::to_string(d.slot_count) + " slots");
  }
  if (!std::isfinite(time_s)) throw RenderError("render: setPartMotion: time is not finite");
  std::vector<float>& rows = d.slot_rows;
  rows.clear();
  for (std::uint32_t k = 0; k < d.slot_count; ++k) {
    const Eigen::Matrix<float, 3, 4> m = slot_transforms[k].matrix().topRows<3>();
    if (!m.allFinite()) throw RenderError("render: setPartMotion: slot " + std::to_string(k + 1) + " is not finite");
    for (int r = 0; r < 3; ++r) rows.insert(rows.end(), {m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  }
  d.makeCurrent();
  d.uploadRigBuffer(Impl::kSlotRows, GL_RGBA32F, rows.data(), rows.size() * sizeof(float), GL_STREAM_DRAW);
  d.time_s = static_cast<float>(time_s);
  d.setSlotBounds(slot_transforms);
  d.updateGrowth();
  checkGl("part motion upload");
}

const RendererParams& OsmesaRenderer::params() const { return impl_->params; }

std::string OsmesaRenderer::glDescription() const {
  impl_->makeCurrent();
  return std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + " | " +
         reinterpret_cast<const char*>(glGetString(GL_VERSION));
}

RenderedFrame OsmesaRenderer::render(const PinholeCameraParams& camera, const Eigen::Isometry3d& world_T_optical,
                                     const RenderRequest& request) {
  const std::string why = camera.validate();
  if (!why.empty()) throw RenderError("render: camera '" + camera.name + "': " + why);
  if (!world_T_optical.matrix().allFinite()) throw RenderError("render: camera '" + camera.name + "': pose is not finite");
  if (!(std::isfinite(request.exposure) && request.exposure > 0.0f))
    throw RenderError("render: camera '" + camera.name + "': exposure must be finite and > 0");
  Impl& d = *impl_;
  using Clock = std::chrono::steady_clock;
  auto seconds_since = [](Clock::time_point& t) {
    const Clock::time_point now = Clock::now();
    const double s = std::chrono::duration<double>(now - t).count();
    t = now;
    return s;
  };
  Clock::time_point t = Clock::now();
  double clear_s = 0.0;
  d.makeCurrent();
  const bool masked = request.part_type_mask != 0xFFFFFFFFu;
  // Shadows change only the colour image, of everything drawn. A swaying canopy is drawn without
  // them: the map holds the rest pose, whose shadows would not follow the leaves above them, and
  // the lookups would take the frame under 30 fps.
  const bool shadowed = request.rgb && !masked && d.params.shadow_map_size_px > 0 && !d.moving;
  double shadow_map_s = 0.0;
  if (shadowed && d.shadow_stale) {
    d.updateShadowMap();
    glFinish();  // its cost is its own, not the frame's
    shadow_map_s = seconds_since(t);
  }
  const bool use_shadows = shadowed && !d.shadow_empty;
  const int w = camera.width_px, h = camera.height_px;
  Framebuffer& fb = d.framebuffer(w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, fb.fbo);
  // Only the requested images are written (an unbound attachment costs llvmpipe nothing per fragment).
  const GLenum buffers[2] = {request.rgb ? GLenum(GL_COLOR_ATTACHMENT0) : GLenum(GL_NONE),
                             request.instance ? GLenum(GL_COLOR_ATTACHMENT1) : GLenum(GL_NONE)};
  glDrawBuffers(2, buffers);
  glViewport(0, 0, w, h);
  d.clip_control(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER);  // reversed Z
  glDisable(GL_CULL_FACE);  // leaves are single-sided quads seen from both sides
  glDisable(GL_BLEND);
  // The one-colour sky takes the exposure as everything else does (the 8-bit clamp included).
  const float e = request.exposure;
  const float sky[4] = {std::min(1.0f, d.params.sky_color.r / 255.0f * e), std::min(1.0f, d.params.sky_color.g / 255.0f * e),
                        std::min(1.0f, d.params.sky_color.b / 255.0f * e), 1.0f};
  const GLuint no_part[4] = {kNoPart, 0, 0, 0};
  const float far_depth = 0.0f;  // reversed Z
  if (request.rgb) glClearBufferfv(GL_COLOR, 0, sky);
  if (request.instance) glClearBufferuiv(GL_COLOR, 1, no_part);
  glClearBufferfv(GL_DEPTH, 0, &far_depth);
  clear_s = seconds_since(t);

  // Masked passes draw only the masked types' triangle groups; the discarding program is needed
  // only when the groups are stale.
  const bool draw_groups = masked && d.type_groups_valid;
  const Eigen::Isometry3d optical_T_world = world_T_optical.inverse();
  const Eigen::Matrix4f view = optical_T_world.matrix().cast<float>();
  const Eigen::Matrix4f projection = projectionMatrix(camera, camera.view_distance_m);
  const Eigen::Vector3f sun = d.params.sun_direction.normalized();
  const Eigen::Vector3f camera_w = world_T_optical.translation().cast<float>();
  auto useProgram = [&](GLuint program) {
    glUseProgram(program);
    glUniformMatrix4fv(glGetUniformLocation(program, "u_world_to_optical"), 1, GL_FALSE, view.data());
    glUniformMatrix4fv(glGetUniformLocation(program, "u_projection"), 1, GL_FALSE, projection.data());
    glUniform3fv(glGetUniformLocation(program, "u_sun_w"), 1, sun.data());
    glUniform3fv(glGetUniformLocation(program, "u_camera_w"), 1, camera_w.data());
    glUniform1f(glGetUniformLocation(program, "u_ambient"), d.params.ambient);
    glUniform1f(glGetUniformLocation(program, "u_diffuse"), d.params.diffuse);
    glUniform1f(glGetUniformLocation(program, "u_leaf_transmittance"), d.params.leaf_transmittance);
    glUniform1f(glGetUniformLocation(program, "u_exposure"), request.exposure);
    if (d.moving) {
      glUniform1i(glGetUniformLocation(program, "u_rig_count"), d.rig_count);
      glUniform1i(glGetUniformLocation(program, "u_has_flutter"), d.has_flutter ? 1 : 0);
      glUniform1f(glGetUniformLocation(program, "u_time_s"), d.time_s);
      for (int k = 0; k < Impl::kRigBuffers; ++k) {  // the program's sampler units (render_gl::linkProgram)
        glActiveTexture(GL_TEXTURE0 + render_gl::kFirstRigTextureUnit + k);
        glBindTexture(GL_TEXTURE_BUFFER, d.rig_textures[k]);
      }
    }
    if (use_shadows) {
      glUniformMatrix4fv(glGetUniformLocation(program, "u_light"), 1, GL_FALSE, d.shadow_frame.lookup.data());
      glUniform1f(glGetUniformLocation(program, "u_normal_offset_m"), 1.5f * d.shadow_frame.texel_m);
      for (int k = 0; k < 2; ++k) {
        const int unit = k == 0 ? render_gl::kShadowTextureUnit : render_gl::kShadowNearestTextureUnit;
        glActiveTexture(GL_TEXTURE0 + unit);
        glBindTexture(GL_TEXTURE_2D, d.shadow_texture);
        glBindSampler(unit, d.shadow_samplers[k]);
      }
    }
    if (masked && !draw_groups) {
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_BUFFER, d.part_type_texture);
      glUniform1ui(glGetUniformLocation(program, "u_type_mask"), request.part_type_mask);
      glUniform1i(glGetUniformLocation(program, "u_part_type_count"), d.part_type_count);
    }
  };
  useProgram(use_shadows ? d.shadowed_programs[0] : d.programs[masked && !draw_groups][d.moving]);

  const std::vector<Eigen::Vector4d> planes = frustumPlanes(camera, world_T_optical);
  RenderedFrame frame;
  frame.width_px = w;
  frame.height_px = h;
  frame.exposure = request.exposure;
  frame.stats.chunks_total = d.chunks.size();
  frame.stats.shadow_map_s = shadow_map_s;
  std::vector<Draw>& draws = d.draws;  // reused: no allocation per frame
  draws.clear();
  const bool lod = d.params.level_of_detail && !request.full_detail;
  // Per-cell LODs need the cells' grid (cull_cell_size_m > 0) and are chosen among visible cells.
  const bool lod_per_cell = lod && d.params.frustum_culling && d.params.cull_cell_size_m > 0.0f;
  auto distanceTo = [&camera_w](const Eigen::AlignedBox3f& box) {
    const Eigen::Vector3d c = camera_w.cast<double>();
    return (c.cwiseMax(box.min().cast<double>()).cwiseMin(box.max().cast<double>()) - c).norm();
  };
  // Moving parts may leave their rest boxes by up to their displacement bound (setPartRig).
  auto outside = [&](const Eigen::AlignedBox3f& box, float grow_m) {
    if (!(grow_m > 0.0f)) return boxOutside(planes, box);
    const Eigen::Vector3f grow = Eigen::Vector3f::Constant(grow_m);
    return boxOutside(planes, Eigen::AlignedBox3f(box.min() - grow, box.max() + grow));
  };
  for (const GpuChunk& chunk : d.chunks) {
    if (d.params.frustum_culling && outside(chunk.bounds, chunk.grow_m)) continue;
    const double distance = distanceTo(chunk.bounds);
    bool drawn = false;
    auto addCells = [&](const GpuMesh& mesh, std::size_t level) {
      for (const GpuCell& cell : mesh.cells) {
        if (lod_per_cell && d.levelAt(chunk, distanceTo(cell.grid_box)) != level) continue;
        if (outside(cell.bounds, cell.grow_m)) continue;
        draws.push_back({distanceTo(cell.bounds), &mesh, &cell});
        drawn = true;
      }
    };
    if (lod_per_cell) {
      // Levels only grow with distance, so the cells' levels lie between those of the chunk's
      // nearest point and of its farthest corner.
      const Eigen::Vector3f c = camera_w;
      const Eigen::Vector3f far_corner((c.x() - chunk.bounds.min().x() > chunk.bounds.max().x() - c.x()) ? chunk.bounds.min().x() : chunk.bounds.max().x(),
                                       (c.y() - chunk.bounds.min().y() > chunk.bounds.max().y() - c.y()) ? chunk.bounds.min().y() : chunk.bounds.max().y(),
                                       (c.z() - chunk.bounds.min().z() > chunk.bounds.max().z() - c.z()) ? chunk.bounds.min().z() : chunk.bounds.max().z());
      // A cell's grid cube contains a point of the chunk (its parts' centroids) but may reach up
      // to one cube diagonal beyond the chunk's bounds, nearer or farther.
      const double diagonal = std::sqrt(3.0) * d.params.cull_cell_size_m;
      const std::size_t first = d.levelAt(chunk, std::max(0.0, distance - diagonal));
      const std::size_t last = d.levelAt(chunk, (far_corner - c).norm() + diagonal);
      for (std::size_t level = first; level <= last; ++level) {
        const GpuMesh& mesh = d.levelMesh(chunk, level);
        if (mesh.index_count > 0 && !mesh.alias) addCells(mesh, level);
      }
      frame.stats.chunks_drawn += drawn;
      continue;
    }
    const GpuMesh& mesh = lod ? d.levelMesh(chunk, d.levelAt(chunk, distance)) : chunk.lods[0];
    if (mesh.index_count == 0) continue;
    ++frame.stats.chunks_drawn;
    if (!d.params.frustum_culling) {
      draws.push_back({distance, &mesh, nullptr});
      continue;
    }
    addCells(mesh, 0);
  }
  // Front to back, so that early depth testing rejects most of the canopy's overdraw.
  std::stable_sort(draws.begin(), draws.end(), [](const Draw& a, const Draw& b) { return a.distance < b.distance; });
  frame.stats.cull_s = seconds_since(t);
  const double draw_cpu_start = threadCpuSeconds();
  GLuint bound_vao = 0;
  // llvmpipe bins triangles on this thread and rasterises a binned scene on its own threads only
  // when the scene is flushed: flushing every few thousand triangles lets the rasteriser work on
  // the near cells while this thread bins the far ones (without it the two phases run one after
  // the other and one core idles during binning).
  const auto flush_every = static_cast<std::size_t>(d.params.raster_flush_triangles);
  std::size_t next_flush = flush_every;
  auto drawRange = [&frame](const IndexRange& r) {
    if (r.index_count == 0) return;
    glDrawRangeElements(GL_TRIANGLES, r.first_vertex, r.last_vertex, r.index_count, GL_UNSIGNED_INT,
                        reinterpret_cast<void*>(static_cast<std::size_t>(r.first_index) * sizeof(std::uint32_t)));
    frame.stats.triangles_drawn += static_cast<std::size_t>(r.index_count / 3);
  };
  auto drawCell = [&](const GpuCell& cell) {
    if (!draw_groups) {
      drawRange(cell);
      return;
    }
    for (int type = 0; type < kPartTypeCount; ++type) {
      if ((request.part_type_mask >> type) & 1u) drawRange(cell.by_type[type]);
    }
  };
  // With shadows, two passes: the cells of small triangles (per-vertex lookups), then those of
  // large ones with the per-fragment program, each front to back. The large ones are mostly the
  // ground, which the canopy drawn before hides from much of the view, so early depth testing skips it.
  const int passes = use_shadows ? 2 : 1;
  for (int pass = 0; pass < passes; ++pass) {
    if (pass == 1) useProgram(d.shadowed_programs[1]);
    auto drawInPass = [&](const GpuCell& cell) {
      if (!use_shadows || cell.large_triangles == (pass == 1)) drawCell(cell);
    };
    for (const Draw& draw : draws) {
      if (draw.mesh->vao != bound_vao) {
        glBindVertexArray(draw.mesh->vao);
        bound_vao = draw.mesh->vao;
      }
      if (draw.cell) {
        drawInPass(*draw.cell);
      } else if (draw_groups || use_shadows) {
        for (const GpuCell& cell : draw.mesh->cells) drawInPass(cell);
      } else {
        glDrawElements(GL_TRIANGLES, draw.mesh->index_count, GL_UNSIGNED_INT, nullptr);
        frame.stats.triangles_drawn += draw.mesh->triangle_count;
      }
      if (flush_every > 0 && frame.stats.triangles_drawn >= next_flush) {
        glFlush();
        next_flush = frame.stats.triangles_drawn + flush_every;
      }
    }
  }
  glBindVertexArray(0);
  if (request.rgb && d.params.sky_model) d.drawSkyDome(view, projection, camera_w.z(), request.exposure, buffers);
  checkGl("draw");
  frame.stats.draw_s = clear_s + seconds_since(t);
  frame.stats.draw_cpu_s = threadCpuSeconds() - draw_cpu_start;
  glFinish();
  frame.stats.finish_s = seconds_since(t);

  // GL row 0 is image row 0 because the projection flips y; no copy-flip needed. Each attachment
  // is read in its storage format (llvmpipe's fast path); RGBA -> RGB is packed here.
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const std::size_t n = static_cast<std::size_t>(w) * h;
  if (request.rgb) {
    d.rgba_scratch.resize(n * 4);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, d.rgba_scratch.data());
  }
  if (request.instance) {
    frame.instance.resize(n);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT, frame.instance.data());
  }
  if (request.depth) {
    frame.depth_m.resize(n);
    glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, frame.depth_m.data());
  }
  frame.stats.readback_s = seconds_since(t);
  if (request.rgb) {
    frame.rgb.resize(n * 3);
    const std::uint8_t* src = d.rgba_scratch.data();
    std::uint8_t* dst = frame.rgb.data();
    for (std::size_t i = 0; i < n; ++i, src += 4, dst += 3) {
      dst[0] = src[0];
      dst[1] = src[1];
      dst[2] = src[2];
    }
  }
  if (request.depth) {
    // Window depth -> z in one pass (see projectionMatrix), with REP 117's values outside the
    // range: +inf beyond far_m and where nothing was hit (d = 0, the cleared value, even when
    // far_m = view distance), -inf nearer than near_m. In double so that the only error is the
    // buffer's own (~1e-7 relative). NaN (unknown) is left to the sensor model's holes.
    const double n_clip = camera.clip_near_m, f_clip = camera.view_distance_m;
    const double nf = n_clip * f_clip, f_minus_n = f_clip - n_clip;
    const double near_m = camera.near_m, far_m = camera.far_m;
    const float inf = std::numeric_limits<float>::infinity();
    for (float& value : frame.depth_m) {
      const double z = nf / (static_cast<double>(value) * f_minus_n + n_clip);
      value = !(value > 0.0f) || z > far_m ? inf : z < near_m ? -inf : static_cast<float>(z);
    }
  }
  frame.stats.post_s = seconds_since(t);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGl("read back");
  return frame;
}

}  // namespace agri_fly
