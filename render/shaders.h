#pragma once
// GLSL 3.30 core sources of the egocentric renderer, compiled once per GL context. Each kind of
// surface has its own small program: llvmpipe runs every branch of a shader for every pixel, so
// one big shader with a material switch costs the sum of all materials. `noise` compiles the
// sensor-noise variant of a fragment shader.
#include <string>

namespace socnav::render::shaders {

std::string static_vertex();     // map geometry: per-vertex colour, uv, material, id
std::string instanced_vertex();  // people parts and shadows: unit meshes + per-instance data
std::string ground_fragment(bool noise);  // textured ground (sampler2DArray by surface)
std::string lit_fragment(bool noise);     // walls, doors, obstacles, ceiling, people
std::string shadow_fragment();            // translucent blob shadow

}  // namespace socnav::render::shaders
