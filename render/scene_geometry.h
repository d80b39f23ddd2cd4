#pragma once
// The static part of the egocentric scene, built once per map on the CPU: ground layers (each
// region in map order over the default surface), walls with height and thickness, door
// frames, obstacles extruded to a fixed height, and a ceiling for indoor maps. Plain triangle
// lists in world coordinates (m, z up), uploaded to the GPU once and cached.
#include <cstdint>
#include <vector>

#include "sim/core/map.h"

namespace socnav::render {

// Per-pixel instance ids of the egocentric id image (EgoFrame::ids).
inline constexpr std::uint16_t kBackgroundId = 0;    // sky, ground, ceiling
inline constexpr std::uint16_t kPersonIdBase = 1;    // 1 + person id
inline constexpr std::uint16_t kWallIdBase = 20000;  // + wall index in StaticMap::walls
inline constexpr std::uint16_t kDoorIdBase = 40000;  // + door index
inline constexpr std::uint16_t kObstacleIdBase = 50000;  // + obstacle index
inline constexpr int kMaxPersonId = kWallIdBase - kPersonIdBase - 1;

// Shading models, shared with the shaders (shaders.cpp).
enum class Material : int {
  kPlain = 0,    // lit albedo
  kWall = 1,     // lit albedo, darker skirting below 0.1 m (uv: along the wall, up, in m)
  kCeiling = 3,  // ceiling panels and lights
  kGround = 10,  // + static_cast<int>(sim::Surface): textured ground (uv: texture coordinates)
};

inline constexpr double kObstacleHeight = 1.0;  // m; obstacles have no height in the map format
inline constexpr double kGroundMargin = 500.0;  // m beyond the map bounds covered by ground

struct StaticVertex {
  float position[3];  // m, world
  float normal[3];
  float colour[3];    // albedo, 0..1
  float uv[2];        // material-specific surface coordinates (m)
  float material;     // Material as float (vertex attributes are floats)
  std::uint32_t id;   // instance id written to the id image
};

struct SceneGeometry {
  // Triangles at z = 0, topmost layer first (the last map region, ..., the first region, then
  // the default surface); uv are texture coordinates (tiles of surface_period metres).
  std::vector<StaticVertex> ground;
  std::vector<StaticVertex> solids;  // triangles: walls, doors, obstacles, ceiling
};

SceneGeometry build_scene_geometry(const sim::StaticMap& map);

// Triangulates a simple polygon (either winding) by ear clipping: (triangles x 3) indices,
// counter-clockwise seen from above.
std::vector<int> triangulate(const std::vector<sim::Vec2>& polygon);

// Hash of everything in the map that changes its geometry (cache key).
std::uint64_t map_fingerprint(const sim::StaticMap& map);

}  // namespace socnav::render
