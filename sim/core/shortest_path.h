#pragma once
// Shortest collision-free paths on the static map for a disc of radius `clearance`: the l* of
// SPL (eval/) and the "goal unreachable" check of scenario validation (scenarios/).
//
// Method: the map is rasterised into a grid whose free cells have their centre at least
// `clearance` from every wall and obstacle edge (and outside every obstacle); A* (8-connected)
// finds a cell path, which is then pulled taut on the exact geometry: shortcuts wherever the
// straight segment keeps the clearance, and vertex relaxation with corner subdivision so the path
// wraps the inflated corners almost like the true (arc-and-tangent) Euclidean shortest path.
// Measured excess over the true length: 0.7-4 mm per corner for clearances 0.1-0.5 m, about
// 2 cm for a zero-clearance point (tests/scenarios/shortest_path_test.cpp).
//
// Endpoint rule: `from` and `to` themselves must keep the clearance (distance to every collider
// >= clearance, outside obstacles), otherwise the path does not exist (+inf / empty).
// Grid resolution is min(0.05 m, 1.4 * clearance), at least 0.02 m, coarsened on huge maps to
// stay under ~4 M cells; clearances below 0.7 cell are treated as 0.7 cell on the grid (so a
// zero-radius point never slips through a zero-thickness wall between two cell centres).
#include <cstdint>
#include <vector>

#include "sim/core/map.h"
#include "sim/core/types.h"

namespace socnav::sim {

// Length (m) of the shortest path from `from` to `to` for a disc of radius `clearance` (m);
// +infinity when no such path exists.
double shortest_path_length(const StaticMap& map, Vec2 from, Vec2 to, double clearance);

// The waypoints of that path, `from` first and `to` last (m); empty when unreachable.
std::vector<Vec2> shortest_path(const StaticMap& map, Vec2 from, Vec2 to, double clearance);

// True when a disc of radius `clearance` can move along the straight segment a-b without
// touching any wall or obstacle edge (exact geometry, no grid).
bool segment_clear(const StaticMap& map, Vec2 a, Vec2 b, double clearance);

// One rasterised map for many queries with the same clearance (validation checks every
// person's waypoints against one grid). `include` are points the grid must cover besides the
// map itself (query endpoints outside the map's bounds). The grid is rasterised on the first
// query that needs it: queries answered by a clear straight line never pay for it.
class ClearanceGrid {
 public:
  ClearanceGrid(const StaticMap& map, double clearance, const std::vector<Vec2>& include = {});

  // True when `p` keeps the clearance on the exact geometry.
  bool point_free(Vec2 p) const;
  // True when the straight segment a-b keeps the clearance (exact geometry).
  bool segment_free(Vec2 a, Vec2 b) const;
  // Cheap connectivity test (connected components of the free grid, computed once).
  bool reachable(Vec2 from, Vec2 to) const;
  // The taut path as described above; empty when unreachable.
  std::vector<Vec2> path(Vec2 from, Vec2 to) const;

  double resolution() const { return h_; }  // m per cell
  int width() const { return nx_; }
  int height() const { return ny_; }

 private:
  int index(int ix, int iy) const { return iy * nx_ + ix; }
  Vec2 centre(int cell) const;
  // The nearest free cell that `p` sees in a straight clear line; -1 when none nearby.
  int attach(Vec2 p) const;
  std::vector<int> astar(int start, int goal) const;
  void compute_components() const;
  std::vector<Vec2> tighten(std::vector<Vec2> path) const;

  std::vector<Segment> segments_;             // every collider edge
  std::vector<std::vector<Vec2>> obstacles_;  // solid polygons
  double clearance_;
  double h_ = 0.05;
  double x0_ = 0, y0_ = 0;  // m, centre of cell (0, 0) minus h/2
  int nx_ = 0, ny_ = 0;
  void rasterise() const;
  mutable std::vector<std::uint8_t> free_;  // (ny x nx) 1 = free; filled by rasterise()
  mutable std::vector<int> component_;      // (ny x nx) label, -1 blocked; lazily filled
};

}  // namespace socnav::sim
