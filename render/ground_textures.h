#pragma once
// Ground surface textures, generated procedurally on the CPU once per GL context and sampled
// with mipmaps (cheap on llvmpipe, and no shimmering at a distance, unlike per-pixel noise).
// Each tiles seamlessly over kSurfacePeriod metres.
#include <cstdint>
#include <vector>

#include "sim/core/map.h"

namespace socnav::render {

inline constexpr int kGroundTextureSize = 256;  // px, square, power of two (mipmaps)
inline constexpr int kSurfaceCount = 5;         // sim::Surface values

// World metres covered by one tile of each surface's texture: sidewalk 2 x 2 slabs of 1.5 m,
// road, grass, indoor 2 x 2 tiles of 0.6 m, crosswalk one 0.5 m bar + 0.5 m gap across u.
double surface_period(sim::Surface s);

// (size x size x 3) RGB bytes, rows along v.
std::vector<std::uint8_t> ground_texture(sim::Surface s, int size = kGroundTextureSize);

}  // namespace socnav::render
