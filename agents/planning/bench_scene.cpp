#include "agents/planning/bench_scene.h"

#include <cmath>

#include "common/rng.h"

namespace socnav::agents {

void make_bench_scene(BenchScene& scene, int people, std::uint64_t seed, const Action& action) {
  scene.map = sim::StaticMap{};
  const double w = 20.0, h = 8.0;
  auto wall = [&](double x0, double y0, double x1, double y1) {
    sim::Wall wl;
    wl.segment = {{x0, y0}, {x1, y1}};
    scene.map.walls.push_back(wl);
  };
  wall(0, 0, w, 0);
  wall(w, 0, w, h);
  wall(w, h, 0, h);
  wall(0, h, 0, 0);
  // A pillar in the middle, so routes are not all straight lines.
  scene.map.obstacles.push_back({{4.6, 3.6}, {5.4, 3.6}, {5.4, 4.4}, {4.6, 4.4}});

  Rng rng(derive_seed(seed, "bench-scene"));
  PlanRequest& r = scene.request;
  r = PlanRequest{};
  r.t = 0;
  r.robot.pose = {1.0, rng.uniform(1.5, h - 1.5), rng.uniform(-0.3, 0.3)};
  r.robot.v = rng.uniform(0.0, 0.6);
  r.robot.radius = 0.3;
  r.goal = {w - 1.0, rng.uniform(1.0, h - 1.0)};
  r.action = action;
  r.map = &scene.map;
  r.horizon = 2.0;
  r.budget_ms = 20.0;
  r.seed = seed;
  for (int i = 0; i < people; ++i) {
    PredictedPerson p;
    // Keep people off the robot's own disc and out of the walls and pillar.
    for (int tries = 0; tries < 100; ++tries) {
      p.position = {rng.uniform(0.5, w - 0.5), rng.uniform(0.5, h - 0.5)};
      bool ok = (p.position - r.robot.pose.position()).norm() > 1.5 &&
                !sim::inside_obstacle(p.position, scene.map) &&
                sim::distance_to_map(p.position, scene.map) > 0.35;
      if (ok) break;
    }
    double heading = rng.uniform(-M_PI, M_PI);
    double speed = rng.bernoulli(0.2) ? 0.0 : rng.uniform(0.5, 1.4);
    p.velocity = {speed * std::cos(heading), speed * std::sin(heading)};
    p.radius = 0.25;
    p.id = i;
    r.people.push_back(p);
  }
}

}  // namespace socnav::agents
