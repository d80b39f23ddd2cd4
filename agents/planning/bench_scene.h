#pragma once
// Synthetic planning problems for `socnav bench plan`, tests/bench/plan_bench.cpp and the
// planner tests: a walled 20 m x 8 m hall (a busy concourse: 20 people are 0.125 per m^2), the robot at one end heading for the other, and N
// people scattered (seeded) with walking velocities. Same seed, same problem.
#include <cstdint>

#include "agents/planning/planner.h"

namespace socnav::agents {

struct BenchScene {
  sim::StaticMap map;
  PlanRequest request;  // request.map points into `map`: keep the scene alive and unmoved
};

// Fills `scene` in place (the request keeps a pointer to the scene's map).
void make_bench_scene(BenchScene& scene, int people, std::uint64_t seed, const Action& action);

}  // namespace socnav::agents
