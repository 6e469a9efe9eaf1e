#pragma once
// The renderer's GL side that does not depend on the scene: the interleaved vertex layout, the
// shader program (per-vertex lighting, part ids, optional type mask), the reversed-Z projection
// and GL error checks. Private to the render module; needs a current OSMesa context.
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <Eigen/Core>
#include <cstdint>

#include "agri_fly/render/camera_model.h"

namespace agri_fly {
namespace render_gl {

// Interleaved vertex: 32 bytes. Vertices shared by triangles of different parts are split at
// upload so that the flat part id attribute is exact for every triangle.
struct GpuVertex {
  float position[3];
  float normal[3];
  std::uint8_t color[4];
  std::uint32_t part_id;
};
static_assert(sizeof(GpuVertex) == 32, "packed vertex");

/// Texture units: 0 the part types (masked program), these and the next two the moving parts'
/// slot table, slot rows and flutter table (OsmesaRenderer::setPartRig).
constexpr int kFirstRigTextureUnit = 1;
/// The sun's shadow map (a depth texture compared on lookup): bilinear on this unit, and the
/// same texture unfiltered on the next (sampler objects, for per-vertex lookups).
constexpr int kShadowTextureUnit = 4;
constexpr int kShadowNearestTextureUnit = 5;

/// Where the sun's shadow map is looked up: not at all, at each vertex (small triangles: the
/// fragments cost nothing more), or at each fragment (large triangles).
enum class Shadows { kNone, kPerVertex, kPerFragment };

/// Compiles and links the renderer's program; `masked` adds the part-type discard (u_part_types,
/// u_type_mask, u_part_type_count), `moving` the moving parts' rig in the vertex shader (u_rig_count,
/// u_has_flutter, u_time_s and the three rig samplers), `shadows` the sun's shadow map (u_light,
/// u_normal_offset_m, and the samplers on kShadowTextureUnit and kShadowNearestTextureUnit).
/// Throws RenderError with the GL log on failure.
GLuint linkProgram(bool masked, bool moving, Shadows shadows);
/// The depth-only program that draws the shadow map (u_light_clip: world -> clip).
GLuint linkShadowProgram();
/// The sky dome's program: a_direction (world, unit), a_color (0..1) per vertex; u_world_to_optical
/// and u_projection as the main program's; every fragment at window depth 0 (the far plane).
GLuint linkSkyProgram();

// The projection that maps the optical frame to clip space so that GL's window coordinates equal
// image coordinates + 0.5 (fragment centres sit on ROS pixel centres) with row 0 at the top.
// Depth is reversed Z with a [0, 1] clip range (glClipControl): window depth
// d = n (f - z) / (z (f - n)), 1 at the near clip n, 0 at the far clip f, so z = n f / (d (f - n) + n).
// In a float depth buffer this keeps ~1e-7 relative precision at every distance (a standard
// [-1, 1] mapping loses it near 1), which makes reading z back from the depth buffer exact to
// well under 1 mm at 10 m and spares a colour attachment and a varying.
Eigen::Matrix4f projectionMatrix(const PinholeCameraParams& c, double far_clip_m);

/// Throws RenderError("render: <where>: GL error 0x...") if GL has recorded an error.
void checkGl(const char* where);

}  // namespace render_gl
}  // namespace agri_fly
