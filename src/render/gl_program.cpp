#include "gl_program.h"

#include <sstream>
#include <string>

#include "agri_fly/render/osmesa_renderer.h"

namespace agri_fly {
namespace render_gl {

namespace {

// Lighting is per vertex (Gouraud): llvmpipe is bound by vertex and setup work under a canopy of
// small leaf triangles, and every varying costs triangle setup. Depth needs none: it comes from the
// reversed-Z float depth buffer (see projectionMatrix). The side of a face the camera sees is lit
// (leaves are seen from both sides); a leaf seen from its shaded side glows with the sunlight it
// transmits (RendererParams::leaf_transmittance).
// Moving parts (OsmesaRenderer::setPartRig / setPartMotion): a vertex first turns with its part's
// flutter (a rotation by |axis * amplitude| sin(omega t + phase) about the axis through the base),
// then takes its slot's rigid motion. Only the MOVING program has that code, so a static scene's
// vertex work is what it was without moving parts.
const char* kVertexShaderBody = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
layout(location = 3) in uint a_part;
uniform mat4 u_world_to_optical;
uniform mat4 u_projection;
uniform vec3 u_sun_w;
uniform vec3 u_camera_w;
uniform float u_ambient;
uniform float u_diffuse;
uniform float u_leaf_transmittance;
uniform float u_exposure;      // the camera's exposure: a gain on the light before the 8-bit clamp
#ifdef MOVING
uniform int u_rig_count;
uniform int u_has_flutter;
uniform float u_time_s;
uniform usamplerBuffer u_part_slot;
uniform samplerBuffer u_slot_rows;
uniform samplerBuffer u_part_flutter;
vec3 rotated(vec3 v, vec3 k, float c, float s) { return v * c + cross(k, v) * s + k * (dot(k, v) * (1.0 - c)); }
#endif
#ifdef SHADOWS
uniform mat4 u_light;          // world -> shadow map (s, t, reference depth), each in [0, 1]
uniform float u_normal_offset_m;
uniform sampler2DShadow u_shadow_map_nearest;  // the map, one comparison a lookup
#endif
#ifdef SHADOWS_PER_FRAGMENT
out vec4 v_color;              // rgb: lit colour (unclamped), a: the sun's share of it
out vec3 v_shadow;
#else
out vec3 v_color;
#endif
flat out uint v_part;
void main() {
  vec3 position = a_position;
  vec3 n = a_normal;
#ifdef MOVING
  int id = int(a_part);
  if (id < u_rig_count) {
    if (u_has_flutter != 0) {
      vec4 f0 = texelFetch(u_part_flutter, 2 * id);
      float amplitude = length(f0.xyz);
      if (amplitude > 0.0) {
        vec4 f1 = texelFetch(u_part_flutter, 2 * id + 1);
        vec3 k = f0.xyz / amplitude;
        float angle = amplitude * sin(f0.w * u_time_s + f1.w);
        float c = cos(angle), s = sin(angle);
        position = f1.xyz + rotated(position - f1.xyz, k, c, s);
        n = rotated(n, k, c, s);
      }
    }
    int slot = int(texelFetch(u_part_slot, id).r);
    if (slot > 0) {
      vec4 r0 = texelFetch(u_slot_rows, 3 * slot - 3);
      vec4 r1 = texelFetch(u_slot_rows, 3 * slot - 2);
      vec4 r2 = texelFetch(u_slot_rows, 3 * slot - 1);
      position = vec3(dot(r0.xyz, position) + r0.w, dot(r1.xyz, position) + r1.w, dot(r2.xyz, position) + r2.w);
      n = vec3(dot(r0.xyz, n), dot(r1.xyz, n), dot(r2.xyz, n));
    }
  }
#endif
  vec4 p = u_world_to_optical * vec4(position, 1.0);
  if (dot(n, u_camera_w - position) < 0.0) n = -n;
  // a_color.a packs two things: 128 and up for a leaf (it lets u_leaf_transmittance of the sun
  // through to its shaded side), and below that the share of the sky the vertex sees (of 127).
  float alpha_byte = floor(a_color.a * 255.0 + 0.5);
  float leaf = alpha_byte >= 128.0 ? 1.0 : 0.0;
  float sky = u_ambient * (alpha_byte - 128.0 * leaf) / 127.0;
  float facing_sun = dot(n, u_sun_w);
  float direct = u_diffuse * (facing_sun >= 0.0 ? facing_sun : -facing_sun * leaf * u_leaf_transmittance);
  float light = (sky + direct) * u_exposure;
  direct *= u_exposure;
#ifdef SHADOWS
  // Looked up a little off the surface towards the sun (the normal offset), so that a surface
  // does not shadow itself at the map's resolution.
  vec3 towards_sun = facing_sun >= 0.0 ? n : -n;
  vec3 shadow = (u_light * vec4(position + towards_sun * u_normal_offset_m, 1.0)).xyz;
#endif
#if defined(SHADOWS_PER_FRAGMENT)
  v_color = vec4(a_color.rgb * light, light > 0.0 ? direct / light : 0.0);
  v_shadow = shadow;
#elif defined(SHADOWS)
  // Small triangles (leaves, twigs, fruit: a few centimetres) take the sun at their vertices,
  // unfiltered: a vertex is a point, and one comparison costs a quarter of a bilinear one.
  float sun = textureLod(u_shadow_map_nearest, vec3(shadow.xy, min(shadow.z, 1.0)), 0.0);
  v_color = min(a_color.rgb * (sky * u_exposure + direct * sun), vec3(1.0));
#else
  v_color = min(a_color.rgb * light, vec3(1.0));
#endif
  v_part = a_part;
  gl_Position = u_projection * p;
}
)";

// MASKED is defined for the pass that draws only some part types (visibility without occluders);
// the discard lives in a separate program so that the normal pass keeps early depth testing.
// SHADOWS_PER_FRAGMENT (large triangles: the ground, structures): the sun's share of a fragment's
// light is scaled by how much of the sun the shadow map lets through there, one bilinear depth
// comparison (2 x 2 texels: at the map's ~1.2 cm texels over an orchard, about the penumbra the
// sun's 0.53 deg disc casts from a leaf 2.6 m up; four such taps cost 4x as much fragment work).
const char* kFragmentShaderBody = R"(
#ifdef SHADOWS_PER_FRAGMENT
in vec4 v_color;
in vec3 v_shadow;
uniform sampler2DShadow u_shadow_map;
#else
in vec3 v_color;
#endif
flat in uint v_part;
#ifdef MASKED
uniform usamplerBuffer u_part_types;
uniform uint u_type_mask;
uniform int u_part_type_count;
#endif
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_part;
void main() {
#ifdef MASKED
  uint type = 6u;
  if (int(v_part) < u_part_type_count) type = texelFetch(u_part_types, int(v_part)).r;
  if (((u_type_mask >> type) & 1u) == 0u) discard;
#endif
#ifdef SHADOWS_PER_FRAGMENT
  float sun = texture(u_shadow_map, vec3(v_shadow.xy, min(v_shadow.z, 1.0)));
  o_color = vec4(min(v_color.rgb * (1.0 - (1.0 - sun) * v_color.a), vec3(1.0)), 1.0);
#else
  o_color = vec4(v_color, 1.0);
#endif
  o_part = v_part;
}
)";

// The sun's shadow map: depth only, the rest pose.
const char* kShadowVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_light_clip;
void main() { gl_Position = u_light_clip * vec4(a_position, 1.0); }
)";
const char* kShadowFragmentShader = R"(#version 330 core
void main() {}
)";

// The sky and the ground beyond the view distance (sky_model.h): a dome of unit directions about
// the camera, rotated with it (w = 0: no translation), coloured per vertex on the CPU, and drawn at
// the far plane (window depth 0, reversed Z) into the colour image alone, where nothing else is.
const char* kSkyVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_direction;
layout(location = 1) in vec3 a_color;
uniform mat4 u_world_to_optical;
uniform mat4 u_projection;
uniform float u_exposure;
out vec3 v_color;
void main() {
  vec3 o = (u_world_to_optical * vec4(a_direction, 0.0)).xyz;
  gl_Position = u_projection * vec4(o, 1.0);
  gl_Position.z = 0.0;
  v_color = a_color * u_exposure;
}
)";
const char* kSkyFragmentShader = R"(#version 330 core
in vec3 v_color;
layout(location = 0) out vec4 o_color;
void main() { o_color = vec4(min(v_color, vec3(1.0)), 1.0); }
)";

GLuint compileShader(GLenum type, const std::string& source) {
  GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(shader, sizeof(log) - 1, nullptr, log);
    glDeleteShader(shader);
    throw RenderError(std::string("render: shader compilation failed: ") + log);
  }
  return shader;
}

GLuint linkShaders(const std::string& vertex, const std::string& fragment) {
  GLuint vs = compileShader(GL_VERTEX_SHADER, vertex);
  GLuint fs = compileShader(GL_FRAGMENT_SHADER, fragment);
  GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetProgramInfoLog(program, sizeof(log) - 1, nullptr, log);
    glDeleteProgram(program);
    throw RenderError(std::string("render: shader link failed: ") + log);
  }
  return program;
}
}  // namespace

GLuint linkShadowProgram() { return linkShaders(kShadowVertexShader, kShadowFragmentShader); }

GLuint linkSkyProgram() { return linkShaders(kSkyVertexShader, kSkyFragmentShader); }

GLuint linkProgram(bool masked, bool moving, Shadows shadows) {
  const bool shadowed = shadows != Shadows::kNone;
  const std::string defines = std::string("#version 330 core\n") + (moving ? "#define MOVING 1\n" : "") +
                              (masked ? "#define MASKED 1\n" : "") + (shadowed ? "#define SHADOWS 1\n" : "") +
                              (shadows == Shadows::kPerFragment ? "#define SHADOWS_PER_FRAGMENT 1\n" : "");
  const GLuint program = linkShaders(defines + kVertexShaderBody, defines + kFragmentShaderBody);
  // Each sampler on its own texture unit, fixed for the program's life: samplers of different
  // types on one unit (all default to 0) make every draw an error, moving parts or not.
  glUseProgram(program);
  if (moving) {
    const char* samplers[] = {"u_part_slot", "u_slot_rows", "u_part_flutter"};
    for (int k = 0; k < 3; ++k) glUniform1i(glGetUniformLocation(program, samplers[k]), kFirstRigTextureUnit + k);
  }
  if (masked) glUniform1i(glGetUniformLocation(program, "u_part_types"), 0);
  if (shadowed) {
    glUniform1i(glGetUniformLocation(program, "u_shadow_map"), kShadowTextureUnit);
    glUniform1i(glGetUniformLocation(program, "u_shadow_map_nearest"), kShadowNearestTextureUnit);
  }
  glUseProgram(0);
  return program;
}

Eigen::Matrix4f projectionMatrix(const PinholeCameraParams& c, double far_clip_m) {
  const double w = c.width_px, h = c.height_px, n = c.clip_near_m, f = far_clip_m;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2.0 * c.fx_px / w;
  p(0, 2) = 2.0 * (c.cx_px + 0.5) / w - 1.0;
  p(1, 1) = 2.0 * c.fy_px / h;
  p(1, 2) = 2.0 * (c.cy_px + 0.5) / h - 1.0;
  p(2, 2) = -n / (f - n);
  p(2, 3) = n * f / (f - n);
  p(3, 2) = 1.0;
  return p.cast<float>();
}

namespace {
std::string glErrorText(GLenum e) {
  std::ostringstream s;
  s << "GL error 0x" << std::hex << e;
  return s.str();
}
}  // namespace

void checkGl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw RenderError(std::string("render: ") + where + ": " + glErrorText(e));
}

}  // namespace render_gl
}  // namespace agri_fly
