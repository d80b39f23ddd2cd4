#pragma once
// The route to the goal on the static map: a cost-to-go field (Dijkstra from the goal on an
// 8-connected grid whose free cells keep the robot's clearance from every wall and obstacle).
// "Forward" means along this route; the oracle measures progress with it. Built once per
// (map, goal, clearance) and read-only afterwards, so one field can serve many decisions.
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/core/map.h"
#include "sim/core/types.h"

namespace socnav::agents {

class RouteField {
 public:
  // `clearance` (m): the robot radius plus a margin. `include`: points the grid must cover
  // besides the map (the robot's start). Resolution 0.1 m, coarser on huge maps (<= 1 M cells).
  RouteField(const sim::StaticMap& map, sim::Vec2 goal, double clearance,
             const std::vector<sim::Vec2>& include = {});

  // A round obstacle in configuration space (already inflated by the robot's radius).
  struct Disc {
    sim::Vec2 centre;
    double radius;
  };
  // A people-aware copy of `base` (the oracle builds one per decision): inside the square of
  // half-size `window` m around `centre` the cost-to-go is re-solved with `discs` blocked as
  // well (seeded from the base costs just outside the square, and from the goal); outside it the
  // base costs are kept. Its segment_free() -- and so lookahead() and direction() -- also treats
  // the discs as obstacles (except a disc that contains the segment's start, so the route can
  // lead out of one); wall_distance() and disc_free() stay walls only. `base` is unchanged.
  RouteField(const RouteField& base, const std::vector<Disc>& discs, sim::Vec2 centre,
             double window);

  // Route length (m) from p to the goal; +inf when the goal cannot be reached from p.
  double cost_to_go(sim::Vec2 p) const;
  // The point `distance` m further along the route from p (the goal when it is closer).
  sim::Vec2 lookahead(sim::Vec2 p, double distance) const;
  // Unit direction of the route at p (toward the point ~1 m ahead).
  sim::Vec2 direction(sim::Vec2 p) const;

  const sim::Vec2& goal() const { return goal_; }
  double clearance() const { return clearance_; }
  double resolution() const { return h_; }
  // Distance (m) from p to the nearest wall or obstacle edge (negative inside an obstacle).
  double wall_distance(sim::Vec2 p) const;
  // True when a disc of `radius` at p touches no wall or obstacle.
  bool disc_free(sim::Vec2 p, double radius) const { return wall_distance(p) >= radius; }
  // True when a disc of `radius` swept along a-b touches nothing (exact geometry).
  bool segment_free(sim::Vec2 a, sim::Vec2 b, double radius) const;

 private:
  int cell_of(sim::Vec2 p) const;  // -1 outside the grid
  sim::Vec2 centre(int cell) const;
  // The free cell nearest p within a few cells; -1 when none.
  int attach(sim::Vec2 p) const;

  std::vector<sim::Segment> segments_;
  std::vector<std::vector<sim::Vec2>> obstacles_;
  sim::Vec2 goal_;
  double clearance_;
  double h_ = 0.1;
  double x0_ = 0, y0_ = 0;  // m, lower-left corner of cell (0, 0)
  int nx_ = 0, ny_ = 0;
  std::vector<double> cost_;  // (ny x nx) m to the goal, +inf blocked or unreachable
  int start_ = -1;            // the cell Dijkstra starts from (the goal's), -1 none
  std::vector<Disc> discs_;   // extra obstacles of a people-aware copy (empty otherwise)
};

// The standing people a people-aware route goes round (docs/planning.md, "Oracle"): each
// standing (slower than kStandingSpeed) person of `seen` within 6 m of the robot, and
// the o-space of a standing group of them. `soft` keeps the route's margin, `hard` the planner's
// (a rollout heading for a sub-goal behind a hard disc detours as the planner would).
inline constexpr double kStandingSpeed = 0.3;  // m/s
struct RouteBlockers {
  std::vector<RouteField::Disc> soft, hard;
};
RouteBlockers standing_blockers(const sim::Snapshot& snapshot, const std::vector<bool>& seen);

// The people-aware copy of `base` round `blockers.soft` (re-solved in the square of half-size
// kPeopleAwareWindow round the robot); nullptr when there is no blocker, so `base` serves.
inline constexpr double kPeopleAwareWindow = 6.0;  // m
std::unique_ptr<RouteField> people_aware_route(const RouteField& base, const RouteBlockers& blockers,
                                               sim::Vec2 robot);

}  // namespace socnav::agents
