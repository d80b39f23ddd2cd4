#pragma once
// GLSL 3.30 core sources of the egocentric renderer, compiled once per GL context. Each kind of
// surface has its own small program (on llvmpipe a shader's cost is paid for every pixel it
// shades, so materials do not share one big switch). `noise` compiles the sensor-noise variant
// of a fragment shader. There is no sky shader: the read-back fills uncovered pixels.
#include <string>

namespace socnav::render::shaders {

std::string static_vertex();     // map geometry: per-vertex colour, uv, material, id
std::string instanced_vertex();  // people parts and shadows: unit meshes + per-instance data
std::string ground_fragment(bool noise);  // textured ground (sampler2DArray by surface)
std::string lit_fragment(bool noise);     // walls, doors, obstacles, ceiling, people
std::string shadow_fragment();            // translucent blob shadow

}  // namespace socnav::render::shaders
