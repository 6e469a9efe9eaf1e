#pragma once
// Headless OpenGL renderer (OSMesa / Mesa llvmpipe, core profile) producing, in one pass, an RGB
// image, a metric depth image and an instance image (part id per pixel) for a pinhole camera.
// Meshes are uploaded once; per frame only chunks in the frustum and in range are drawn, each at
// the level of detail its distance selects, so a frame costs what is in view.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "agri_fly/common/part.h"
#include "agri_fly/common/triangle_mesh.h"
#include "agri_fly/render/camera_model.h"
#include "agri_fly/render/sky_model.h"

namespace agri_fly {

/// The renderer could not do what was asked (no OSMesa context, GL error, bad request).
class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& what) : std::runtime_error(what) {}
};

/// A renderer-made level of detail: beyond from_distance_m, a chunk is drawn from a copy of its
/// coarsest scene LOD in which only a deterministic subset of the leaves is kept, each enlarged about its
/// centre to keep the canopy's covered area (leaf area / keep fraction). Kept leaves keep their
/// ids; fruit is kept (as octahedra with octahedral_fruit), wood and everything else untouched.
struct ThinnedLodParams {
  float from_distance_m = 10.0f;   ///< cell distance (after lod_distance_scale) where it starts [m]
  float leaf_keep_fraction = 0.3f; ///< in (0, 1]
  /// Each fruit drawn as an octahedron over its extent (octahedralFruit): 8 triangles instead of
  /// 20-80 for what is a few pixels at these distances.
  bool octahedral_fruit = true;
};

struct RendererParams {
  Eigen::Vector3f sun_direction = Eigen::Vector3f(0.35f, 0.25f, 0.9f);  ///< towards the sun, world frame (normalised on use)
  float ambient = 0.45f;            ///< light on faces turned away from the sun (fraction of the part colour)
  float diffuse = 0.6f;             ///< extra light at normal incidence
  /// Share of the sun's light a leaf (PartType::kLeaf, known from setPartTypes before addChunk)
  /// lets through to its shaded side: seen from there it takes diffuse * this * |cos| of the sun.
  /// A green leaf transmits 5-15 % of visible light, most near 550 nm (docs/renderer.md, "Light").
  float leaf_transmittance = 0.1f;
  Rgb8 sky_color{150, 195, 235};    ///< where nothing is hit
  /// Side of the sun's shadow map [texels]; 0: no shadows (every sunward face lit). The map is an
  /// orthographic view along the sun over everything that casts (all but the ground), drawn once at
  /// full detail in the rest pose when the geometry changes; where it shadows a point, the point
  /// keeps only its ambient light. A scene with a part rig (a swaying canopy) is drawn without
  /// shadows, as the rest pose's would not follow it (docs/renderer.md, "Light").
  int shadow_map_size_px = 0;
  /// Ambient occlusion: the sky light (`ambient`) a vertex takes is scaled by the share of the sky
  /// it sees through the plants (setSkyView, e.g. the scene's SkyViewField, baked at upload).
  /// False: the whole sky everywhere (docs/renderer.md, "Light").
  bool ambient_occlusion = false;
  /// The sky (where nothing is drawn) from the CIE clear sky round the sun, whitening towards the
  /// horizon, and below the horizon the ground beyond the view distance seen through the air
  /// (setDistantGround); false: sky_color everywhere. Colour only (docs/renderer.md, "Sky and
  /// distance").
  bool sky_model = false;
  SkyModelParams sky;
  bool frustum_culling = true;      ///< skip chunks outside the view frustum (its far plane is at view_distance_m along the axis)
  bool level_of_detail = true;      ///< false: always draw lods[0]
  /// Meshes are split at upload into cubic cells of this side [m], each culled and given its level
  /// of detail on its own (0: whole chunks, LOD by chunk distance).
  float cull_cell_size_m = 2.0f;
  /// Chunk distances are multiplied by this before choosing a LOD: > 1 switches to coarser LODs
  /// nearer (a speed/quality knob that needs no scene rebuild).
  float lod_distance_scale = 1.0f;
  /// Ascending from_distance_m. Needs part types (setPartTypes) before addChunk to find leaves.
  std::vector<ThinnedLodParams> thinned_lods{{8.0f, 0.3f}, {16.0f, 0.1f}};
  /// glFlush after every this many triangles of a frame (0: only at the end), so that llvmpipe's
  /// rasteriser threads shade the first cells while the calling thread bins the next ones.
  int raster_flush_triangles = 20000;
  int gl_major_version = 3;         ///< requested core-profile version (>= 3.3 needed)
  int gl_minor_version = 3;
  /// Exported as LP_NUM_THREADS (llvmpipe rasteriser threads) when that variable is unset; 0 leaves it.
  int llvmpipe_threads = 2;

  /// "" if usable, else the reason.
  std::string validate() const;
};

/// Which images to produce, and which part types to draw (bit i set = draw PartType i).
struct RenderRequest {
  bool rgb = true;
  bool depth = true;
  bool instance = true;
  std::uint32_t part_type_mask = 0xFFFFFFFFu;
  /// Draw lods[0] of every chunk (no LOD, no thinning): ground-truth labels and visibility.
  bool full_detail = false;
  /// The camera's exposure: a gain on all light (sun, sky and the sky model) before the colour is
  /// clamped to 8 bits, > 0 (1: the lighting model's own scale; AutoExposure sets it per frame).
  /// Colour only.
  float exposure = 1.0f;
  static std::uint32_t maskOf(PartType type) { return 1u << static_cast<unsigned>(type); }
};

struct RenderStats {
  std::size_t chunks_total = 0;
  std::size_t chunks_drawn = 0;
  std::size_t triangles_drawn = 0;  ///< sum over drawn chunks of the chosen LOD's triangle count
  /// Wall time of the frame's phases [s], for benchmarks (never asserted: it depends on the machine).
  /// In llvmpipe, draw calls run the vertex shader and bin triangles on the calling thread;
  /// rasterisation and fragment shading run on the LP_NUM_THREADS threads until glFinish.
  double shadow_map_s = 0.0;  ///< drawing the sun's shadow map (only on the first RGB frame after the geometry changed)
  double cull_s = 0.0;      ///< culling, LOD choice, sorting
  double draw_s = 0.0;      ///< glClear + draw calls (vertex work)
  double draw_cpu_s = 0.0;  ///< CPU time of the calling thread in those draw calls [s] (insensitive to other load)
  double finish_s = 0.0;    ///< glFinish (fragment work)
  double readback_s = 0.0;  ///< glReadPixels of the requested attachments
  double post_s = 0.0;      ///< RGBA -> RGB packing, depth range -> NaN
};

/// The thinned copy of `mesh` (see ThinnedLodParams): leaf parts (by `type_by_part_id`) kept with
/// probability keep_fraction by a hash of their id, kept leaves scaled by 1/sqrt(keep_fraction)
/// about their vertex centroid.
TriangleMesh thinLeaves(const TriangleMesh& mesh, const std::vector<PartType>& type_by_part_id, float keep_fraction);

/// `mesh` with every fruit part (by `type_by_part_id`) replaced by an octahedron of 8 triangles
/// centred on the fruit's bounding box, its vertices on the box's axes at 1.3 x the half extents
/// (an octahedron of vertex radius 1.3 r covers about the pixels of a sphere of radius r, averaged
/// over view directions), with the fruit's mean colour and radial normals. Ids are kept; other
/// parts are untouched.
TriangleMesh octahedralFruit(const TriangleMesh& mesh, const std::vector<PartType>& type_by_part_id);

/// How parts move, for a canopy in the wind (docs/renderer.md, "Moving parts"). The vertex shader
/// moves each vertex of part id i by its rig: first the part's flutter, a rotation by
/// amplitude sin(omega t + phase) about `axis` through `base_m`, then the rigid motion of its slot
/// (slot 0: the rest pose). The meshes stay as uploaded; a frame uploads only the slots' motions.
struct PartRigTable {
  struct Flutter {
    Eigen::Vector3f base_m = Eigen::Vector3f::Zero();
    Eigen::Vector3f axis = Eigen::Vector3f::UnitX();  ///< unit
    float amplitude_rad = 0.0f;                        ///< 0: no flutter
    float omega_radps = 0.0f;
    float phase_rad = 0.0f;
  };
  /// Index = part id; 0 = the rest pose, k = setPartMotion's slot_transforms[k - 1]. Ids beyond
  /// the table do not move.
  std::vector<std::uint32_t> slot_by_part_id;
  /// Empty (nothing flutters), or one per entry of slot_by_part_id.
  std::vector<Flutter> flutter_by_part_id;
  /// Empty, or one per slot (index slot - 1): a point its motion turns about (a branch's joint)
  /// [m]. Culling bounds a slot's displacement from there, tighter than from the centre of its
  /// parts, which it takes otherwise.
  std::vector<Eigen::Vector3f> slot_pivots_m;

  /// The largest slot referenced (setPartMotion needs that many transforms).
  std::uint32_t slotCount() const;
  /// "" if usable, else the reason (sizes, non-finite or non-unit flutter, non-finite pivots).
  std::string validate() const;
};

/// Images of one frame, row-major from the top-left pixel. Empty vectors for images not requested.
struct RenderedFrame {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgb;     ///< 3 bytes per pixel (rgb8)
  std::vector<float> depth_m;        ///< z along the optical axis [m] (REP 118); NaN outside [near_m, far_m] or nothing hit
  std::vector<PartId> instance;      ///< part id per pixel; kNoPart where nothing was hit
  float exposure = 1.0f;             ///< the gain the colour was drawn at (RenderRequest::exposure)
  RenderStats stats;

  std::size_t index(int u, int v) const { return static_cast<std::size_t>(v) * width_px + u; }
};

class OsmesaRenderer {
 public:
  /// Creates the OSMesa core-profile context. Throws RenderError naming the cause when it cannot
  /// (library missing a core profile, version not supported, invalid params).
  explicit OsmesaRenderer(const RendererParams& params = RendererParams());
  ~OsmesaRenderer();
  OsmesaRenderer(const OsmesaRenderer&) = delete;
  OsmesaRenderer& operator=(const OsmesaRenderer&) = delete;

  /// Uploads one render chunk: world-frame LOD meshes (lods[0] full detail) sharing part ids, and
  /// the distance [m] up to which each LOD is used (ascending; beyond the last, the last LOD is
  /// used). `bounds` must contain every LOD. Returns the chunk index. Throws RenderError on an
  /// inconsistent mesh or LOD table.
  std::size_t addChunk(const Eigen::AlignedBox3f& bounds, const std::vector<TriangleMesh>& lods,
                       const std::vector<float>& lod_max_distance_m);
  /// Convenience: a single-LOD chunk bounded by its mesh.
  std::size_t addMesh(const TriangleMesh& mesh);
  /// The share of the sky [0, 1] a world point sees, baked into every vertex of the chunks added
  /// after this call when RendererParams::ambient_occlusion is set (its sky light times that);
  /// none set: 1 everywhere.
  void setSkyView(std::function<float(const Eigen::Vector3f&)> sky_view_at);
  /// The ground plane beyond the view distance, for the sky model's lower half: its colour, its
  /// height [m] (world z) and the share of the sky it sees (its sky light's factor under ambient
  /// occlusion, [0, 1]); it takes the sun unshadowed. Not set: the horizon's sky down there.
  void setDistantGround(const Rgb8& color, float height_m, float sky_view = 1.0f);
  /// Type of every part id (index = id; ids not listed draw as PartType::kStructure for masks).
  /// Call before addChunk so that thinned LODs can find the leaves.
  void setPartTypes(const std::vector<PartType>& type_by_part_id);
  std::size_t chunkCount() const;
  /// The box of everything chunk `index` draws at rest, at any level of detail (a thinned level's
  /// enlarged leaves included), world frame [m]. Throws std::out_of_range for an unknown index.
  Eigen::AlignedBox3f chunkBounds(std::size_t index) const;

  /// Installs how parts move (replacing any rig before). An empty table (no slots) removes it: the
  /// rest pose, bit for bit as without one. Until setPartMotion, every slot is at rest (identity)
  /// and t = 0. Throws RenderError naming the problem for an invalid table.
  void setPartRig(const PartRigTable& rig);
  /// The moving parts' state for the following renders: each slot's rigid motion (world rest pose
  /// -> world pose now; slot k is slot_transforms[k - 1]) and the time t [s] the flutter is evaluated
  /// at. Culling grows each cell's box by how far these motions can move its parts, bounded anew
  /// for every state (docs/renderer.md, "Moving parts"). Throws RenderError if fewer transforms
  /// than the rig's slots are given or one is not finite.
  void setPartMotion(const std::vector<Eigen::Isometry3f>& slot_transforms, double time_s);

  /// Renders `camera` at `world_T_optical` (the optical frame in world). Throws RenderError if the
  /// camera is invalid or GL fails.
  RenderedFrame render(const PinholeCameraParams& camera, const Eigen::Isometry3d& world_T_optical,
                       const RenderRequest& request = RenderRequest());

  /// The GL renderer and version strings, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) | 4.5 (Core Profile) Mesa 22.3.6".
  std::string glDescription() const;
  /// The parameters it was made with.
  const RendererParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace agri_fly
