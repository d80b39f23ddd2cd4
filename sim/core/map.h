#pragma once
// Static map geometry: walls, solid obstacles, doors and floor regions. Built once from the
// scenario; shared read-only by physics, rendering, planning and metrics.
#include <string>
#include <vector>

#include "sim/core/types.h"

namespace socnav::sim {

struct Segment {
  Vec2 a{0, 0}, b{0, 0};  // m
};

enum class Surface { kSidewalk, kRoad, kGrass, kIndoor, kCrosswalk };
const char* to_string(Surface s);

struct Region {
  std::vector<Vec2> polygon;  // m, counter-clockwise
  Surface surface = Surface::kSidewalk;
};

struct Wall {
  Segment segment;
  double height = 2.5;     // m, for rendering
  double thickness = 0.1;  // m, for rendering; physics uses the centre line
};

struct Door {
  Segment segment;  // opening in a wall, drawn as a frame; not a collider
  double height = 2.1;
};

struct StaticMap {
  std::vector<Wall> walls;
  std::vector<std::vector<Vec2>> obstacles;  // closed polygons (m), solid
  std::vector<Door> doors;
  std::vector<Region> regions;
  Surface default_surface = Surface::kSidewalk;
  bool indoor = false;  // ceiling instead of sky when rendering

  // Every collider edge: wall centre lines and obstacle boundaries.
  std::vector<Segment> collision_segments() const;
  // Axis-aligned bounds of everything in the map (m): {min_x, min_y, max_x, max_y}.
  std::array<double, 4> bounds() const;
};

double distance_to_segment(const Vec2& p, const Segment& s);
bool segments_intersect(const Segment& s1, const Segment& s2);
bool point_in_polygon(const Vec2& p, const std::vector<Vec2>& polygon);
// Smallest distance from p to any collider of the map (walls, obstacle edges); +inf if none.
double distance_to_map(const Vec2& p, const StaticMap& map);
// True when p lies inside a solid obstacle polygon.
bool inside_obstacle(const Vec2& p, const StaticMap& map);
// True when the straight segment from a to b crosses no collider (line of sight).
bool line_of_sight(const Vec2& a, const Vec2& b, const StaticMap& map);

}  // namespace socnav::sim
