#pragma once
// Benchmark scenes for the crowd models, shared by tests/bench/crowd_bench.cpp and
// `socnav bench crowd`: the model alone, positions integrated directly (no Box2D), so the
// figures are the model's own cost per step.
//   orca:   RVO2's examples/Circle.cc — N agents on a circle (200 m for 250 agents, the radius
//           grows with N so the spacing stays), dt 0.25 s, neighborDist 15, maxNeighbors 10,
//           timeHorizon 10, timeHorizonObst 10, radius 1.5, maxSpeed 2.
//   sfm / simple: N people at 0.3 per m^2 in a square, each crossing to the mirror point
//           through the centre, dt 0.05 s, lightsfm defaults.
#include <memory>
#include <string>
#include <vector>

#include "agents/crowd/crowd_model.h"

namespace socnav::agents {

struct BenchScene {
  std::string description;
  std::unique_ptr<CrowdModel> model;
  std::vector<CrowdAgent> agents;  // (n)
  std::vector<sim::Vec2> goals;    // (n) m
  double dt = 0.25;                // s
  double goal_speed = 1.0;         // m/s, RVO2 Circle: |v_pref| <= 1
  std::vector<sim::Vec2> velocities;

  // One step: preferred velocities toward the goals, the model, then kinematic integration.
  void step();
};

// Throws InputError for an unknown model name (listing the known ones) or people < 1.
BenchScene make_bench_scene(const std::string& model, int people);

}  // namespace socnav::agents
