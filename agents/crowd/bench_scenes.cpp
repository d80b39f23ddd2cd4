#include "agents/crowd/bench_scenes.h"

#include <cmath>

#include "common/rng.h"

namespace socnav::agents {

void BenchScene::step() {
  for (size_t i = 0; i < agents.size(); ++i) {
    sim::Vec2 g = goals[i] - agents[i].position;
    const double d = g.norm();
    agents[i].preferred_velocity = d > goal_speed ? sim::Vec2(g / d * goal_speed) : g;
  }
  model->compute(agents, dt, velocities);
  for (size_t i = 0; i < agents.size(); ++i) {
    agents[i].velocity = velocities[i];
    agents[i].position += velocities[i] * dt;
  }
}

BenchScene make_bench_scene(const std::string& model, int people) {
  if (people < 1) throw InputError({}, "--people must be at least 1");
  BenchScene s;
  scenarios::Component spec;
  spec.type = model;
  const size_t n = static_cast<size_t>(people);
  s.agents.resize(n);
  if (model == "orca") {
    spec.params = scenarios::parse_yaml(
        "{neighbor_dist: 15, max_neighbors: 10, time_horizon: 10, time_horizon_obst: 10, "
        "radius: 1.5, max_speed: 2, kinematic: true}",
        "bench");
    const double circle = 200.0 * static_cast<double>(n) / 250.0;
    for (size_t i = 0; i < n; ++i) {
      const double a = static_cast<double>(i) * 2.0 * M_PI / static_cast<double>(n);
      s.agents[i].position = circle * sim::Vec2(std::cos(a), std::sin(a));
      s.agents[i].radius = 1.5;
      s.agents[i].max_speed = 2.0;
      s.goals.push_back(-s.agents[i].position);
    }
    s.dt = 0.25;
    s.goal_speed = 1.0;
    s.description = "RVO2 Circle: " + std::to_string(n) + " agents on a " +
                    std::to_string(static_cast<int>(circle)) + " m circle, dt 0.25 s";
  } else {
    spec.params = scenarios::Value::empty_map();
    // A jittered grid at 0.3 people per m^2 (cell 1.83 m): no overlaps, fixed seed.
    const double cell = std::sqrt(1.0 / 0.3);
    const size_t side = static_cast<size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
    const double half = 0.5 * cell * static_cast<double>(side);
    Rng rng(42);
    for (size_t i = 0; i < n; ++i) {
      const double x = (static_cast<double>(i % side) + 0.5) * cell - half + rng.uniform(-0.4, 0.4);
      const double y = (static_cast<double>(i / side) + 0.5) * cell - half + rng.uniform(-0.4, 0.4);
      s.agents[i].position = {x, y};
      s.agents[i].radius = 0.25;
      s.agents[i].preferred_speed = 1.2;
      s.agents[i].max_speed = 1.8;
      s.goals.push_back(-s.agents[i].position);
    }
    s.dt = 0.05;
    s.goal_speed = 1.2;
    s.description = std::to_string(n) + " people crossing a " +
                    std::to_string(static_cast<int>(2 * half)) + " m square at 0.3/m^2, dt 0.05 s";
  }
  spec.params.where = {"bench", 0, 0};
  s.model = make_crowd_model(spec, sim::StaticMap{});
  return s;
}

}  // namespace socnav::agents
