#include "render/shaders.h"

namespace socnav::render::shaders {
namespace {

std::string header(bool noise) {
  return std::string("#version 330 core\n#define NOISE ") + (noise ? "1" : "0") + "\n";
}

// Exposure, sensor noise and fog, shared by every fragment shader.
const char* kFinish = R"(
uniform float u_exposure;    // gain, 1 = none
uniform float u_noise_amp;   // peak noise in 0..1 units
uniform uvec2 u_seed;        // per-frame noise seed
uint hash_u(uint x) {
  x ^= x >> 16u; x *= 0x7feb352du; x ^= x >> 15u; x *= 0x846ca68bu; x ^= x >> 16u;
  return x;
}
// Sensor noise: triangular, zero mean, independent per pixel and channel.
vec3 finish(vec3 c) {
  c *= u_exposure;
#if NOISE
  uvec2 p = uvec2(gl_FragCoord.xy);
  uint h = hash_u(p.x * 1973u + p.y * 9277u + u_seed.x) ^ u_seed.y;
  vec3 n;
  for (int k = 0; k < 3; ++k) {
    h = hash_u(h + uint(k));
    n[k] = float(h & 0xffffu) / 65535.0 + float(h >> 16u) / 65535.0 - 1.0;
  }
  c += u_noise_amp * n;
#endif
  return clamp(c, 0.0, 1.0);
}
uniform vec3 u_fog_colour;
uniform float u_fog_distance;  // m; 0 = no fog
// Fog by depth along the optical axis (1 / gl_FragCoord.w: free, unlike a distance).
vec3 fog(vec3 c) {
  if (u_fog_distance <= 0.0) return c;
  return mix(c, u_fog_colour, 1.0 - exp(-1.0 / (gl_FragCoord.w * u_fog_distance)));
}
)";

const char* kVaryings = R"(
in vec3 v_world;
in vec3 v_normal;
in vec3 v_colour;
in vec2 v_uv;
flat in int v_material;
flat in uint v_id;
layout(location = 0) out vec4 out_colour;
layout(location = 1) out uint out_id;
)";

}  // namespace

std::string static_vertex() {
  return R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_colour;
layout(location = 3) in vec2 a_uv;
layout(location = 4) in float a_material;
layout(location = 5) in uint a_id;
uniform mat4 u_view_proj;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_colour;
out vec2 v_uv;
flat out int v_material;
flat out uint v_id;
void main() {
  v_world = a_position;
  v_normal = a_normal;
  v_colour = a_colour;
  v_uv = a_uv;
  v_material = int(a_material + 0.5);
  v_id = a_id;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
}
)";
}

std::string instanced_vertex() {
  return R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in mat4 i_model;       // locations 2..5
layout(location = 6) in mat3 i_normal;      // locations 6..8, inverse transpose of the model
layout(location = 9) in vec4 i_colour;      // rgb albedo, a = material
layout(location = 10) in uint i_id;
uniform mat4 u_view_proj;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_colour;
out vec2 v_uv;
flat out int v_material;
flat out uint v_id;
void main() {
  vec4 world = i_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = i_normal * a_normal;
  v_colour = i_colour.rgb;
  v_uv = vec2(0.0);
  v_material = int(i_colour.a + 0.5);
  v_id = i_id;
  gl_Position = u_view_proj * world;
}
)";
}

std::string ground_fragment(bool noise) {
  return header(noise) + kVaryings + kFinish + R"(
uniform sampler2DArray u_ground;  // one layer per sim::Surface
uniform vec3 u_ground_light;      // ambient + sun for an upward-facing surface
void main() {
  out_id = v_id;
  vec3 albedo = texture(u_ground, vec3(v_uv, float(v_material - 10))).rgb;
  out_colour = vec4(finish(fog(albedo * u_ground_light)), 1.0);
}
)";
}

std::string lit_fragment(bool noise) {
  return header(noise) + kVaryings + kFinish + R"(
uniform vec3 u_light;         // unit, towards the light
uniform vec3 u_sky_ambient;
uniform vec3 u_ground_ambient;
uniform vec3 u_sun;           // direct light colour
void main() {
  out_id = v_id;
  vec3 n = normalize(v_normal);
  vec3 albedo = v_colour;
  if (v_material == 1 && v_uv.y < 0.1) albedo *= 0.6;                       // wall skirting
  vec3 ambient = mix(u_ground_ambient, u_sky_ambient, 0.5 + 0.5 * n.z);
  vec3 lit = albedo * (ambient + u_sun * max(dot(n, u_light), 0.0));
  if (v_material == 3) {                                                    // ceiling lamps
    vec2 cell = fract(v_world.xy / 2.4);
    if (all(greaterThan(cell, vec2(0.4))) && all(lessThan(cell, vec2(0.6)))) lit = vec3(1.0);
  }
  out_colour = vec4(finish(fog(lit)), 1.0);
}
)";
}

std::string shadow_fragment() {
  return std::string("#version 330 core\n") + kVaryings + R"(
void main() {
  out_id = 0u;
  out_colour = vec4(0.0, 0.0, 0.0, 0.32);
}
)";
}

}  // namespace socnav::render::shaders
