// Google Benchmark of the egocentric renderer (frames of 384 x 384 with N walking people on a
// sidewalk, ids and depth on or off) and of the top-down view. `socnav bench render` reports
// the same egocentric figure as JSON for CI logs.
#include <benchmark/benchmark.h>

#include <cmath>

#include "render/ego_renderer.h"
#include "render/topdown.h"
#include "scenarios/scenario.h"
#include "common/rng.h"

namespace {

using namespace socnav;

scenarios::Scenario street() {
  return scenarios::load_scenario_text(R"(
format: socnav/scenario@1
name: render_bench
map:
  surface: sidewalk
  walls:
    - {points: [[-10, 6], [60, 6]], height: 8, thickness: 0.3}
  regions:
    - {surface: road, polygon: [[-10, -16], [60, -16], [60, -6], [-10, -6]]}
robot:
  start: [0, 0, 0]
  goal: [50, 0]
time_limit: 120
policy:
  name: stop
)",
                                       "render_bench.yaml");
}

sim::Snapshot crowd(int n) {
  sim::Snapshot s;
  Rng rng(3);
  for (int i = 0; i < n; ++i) {
    sim::PersonState p;
    p.id = i;
    double range = rng.uniform(2.0, 30.0), bearing = rng.uniform(-0.87, 0.87);
    p.position = {range * std::cos(bearing), range * std::sin(bearing) * 0.4};
    p.heading = rng.uniform(-M_PI, M_PI);
    p.velocity = 1.2 * sim::Vec2(std::cos(p.heading), std::sin(p.heading));
    p.gait_phase = rng.uniform(0, 2 * M_PI);
    s.people.push_back(p);
    sim::PersonAttributes a;
    a.hat = rng.bernoulli(0.3);
    a.bag = rng.bernoulli(0.3);
    s.attributes.push_back(a);
  }
  return s;
}

void BM_EgoFrame(benchmark::State& state) {
  const auto scenario = street();
  sim::Snapshot s = crowd(static_cast<int>(state.range(0)));
  render::EgoOptions options;
  options.ids = options.depth = state.range(1) != 0;
  render::EgoRenderer renderer;
  renderer.render(s, scenario, options);  // warm-up: shader variants compile on first use
  for (auto _ : state) {
    for (auto& p : s.people) p.gait_phase = std::fmod(p.gait_phase + 0.2, 2 * M_PI);
    benchmark::DoNotOptimize(renderer.render(s, scenario, options).rgb.rgb.data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EgoFrame)
    ->ArgsProduct({{0, 10, 50}, {0, 1}})
    ->ArgNames({"people", "ids_depth"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_TopDown(benchmark::State& state) {
  const auto scenario = street();
  const sim::Snapshot s = crowd(50);
  render::TopDownOverlay overlay;
  overlay.text = "The robot should keep moving forward at a moderate speed.";
  for (auto _ : state) benchmark::DoNotOptimize(render::render_topdown(s, scenario, overlay).rgb.data());
}
BENCHMARK(BM_TopDown)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
