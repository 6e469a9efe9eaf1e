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
// (leaves are seen from both sides).
const char* kVertexShader = R"(#version 330 core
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
out vec3 v_color;
flat out uint v_part;
void main() {
  vec4 p = u_world_to_optical * vec4(a_position, 1.0);
  vec3 n = a_normal;
  if (dot(n, u_camera_w - a_position) < 0.0) n = -n;
  float light = u_ambient + u_diffuse * max(dot(n, u_sun_w), 0.0);
  v_color = min(a_color.rgb * light, vec3(1.0));
  v_part = a_part;
  gl_Position = u_projection * p;
}
)";

// MASKED is defined for the pass that draws only some part types (visibility without occluders);
// the discard lives in a separate program so that the normal pass keeps early depth testing.
const char* kFragmentShaderBody = R"(
in vec3 v_color;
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
  o_color = vec4(v_color, 1.0);
  o_part = v_part;
}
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

}  // namespace

GLuint linkProgram(bool masked) {
  GLuint vs = compileShader(GL_VERTEX_SHADER, kVertexShader);
  GLuint fs = compileShader(GL_FRAGMENT_SHADER, std::string("#version 330 core\n") +
                                                    (masked ? "#define MASKED 1\n" : "") + kFragmentShaderBody);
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
