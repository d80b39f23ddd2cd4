// Planning benchmarks (Google Benchmark): one decision of the default OMPL planner with N
// people (agents/planning/bench_scene.h), per algorithm at its deterministic iteration cap, the
// straight planner, and the oracle's action choice. `socnav bench plan` reports the same scene
// as JSON with medians and statuses; this program gives per-iteration timings.
#include <benchmark/benchmark.h>

#include "agents/planning/bench_scene.h"
#include "agents/planning/ompl_planner.h"

namespace {

using namespace socnav::agents;

const Action kActions[] = {{Maneuver::kContinueForward, Speed::kModerate, ""},
                           {Maneuver::kVeerLeft, Speed::kModerate, ""},
                           {Maneuver::kTurnRight, Speed::kSlow, ""}};

void run(benchmark::State& state, std::unique_ptr<Planner> planner) {
  const int people = static_cast<int>(state.range(0));
  std::vector<BenchScene> scenes(24);
  for (size_t i = 0; i < scenes.size(); ++i) {
    make_bench_scene(scenes[i], people, i, kActions[i % 3]);
    scenes[i].request.budget_ms = 1e6;  // measure the work, not the cut-off
  }
  size_t i = 0;
  int exact = 0, plans = 0;
  for (auto _ : state) {
    Plan p = planner->plan(scenes[i++ % scenes.size()].request);
    benchmark::DoNotOptimize(p.trajectory.points.data());
    exact += p.status == PlanStatus::kExact;
    ++plans;
  }
  state.counters["exact_share"] = plans ? static_cast<double>(exact) / plans : 0.0;
}

void BM_PlanOmplDefault(benchmark::State& state) { run(state, make_planner("ompl")); }
void BM_PlanRRTstar(benchmark::State& state) {
  OmplPlannerConfig c;
  c.algorithm = "rrtstar";
  run(state, make_ompl_planner(c));
}
void BM_PlanBITstar(benchmark::State& state) {
  OmplPlannerConfig c;
  c.algorithm = "bitstar";
  run(state, make_ompl_planner(c));
}
void BM_PlanPRMstar(benchmark::State& state) {
  OmplPlannerConfig c;
  c.algorithm = "prmstar";
  run(state, make_ompl_planner(c));
}
void BM_PlanStraight(benchmark::State& state) { run(state, make_planner("straight")); }

BENCHMARK(BM_PlanOmplDefault)->Arg(0)->Arg(5)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanRRTstar)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanBITstar)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanPRMstar)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanStraight)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
