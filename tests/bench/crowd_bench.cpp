// Crowd-model cost per step (the model alone, kinematic). Scenes: agents/crowd/bench_scenes.h.
//   build/crowd_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "agents/crowd/bench_scenes.h"

namespace {

void run(benchmark::State& state, const char* model) {
  auto scene = socnav::agents::make_bench_scene(model, static_cast<int>(state.range(0)));
  for (int k = 0; k < 20; ++k) scene.step();  // leave the start configuration
  for (auto _ : state) scene.step();
  state.SetLabel(scene.description);
}

void BM_Orca(benchmark::State& state) { run(state, "orca"); }
void BM_Sfm(benchmark::State& state) { run(state, "sfm"); }
void BM_Simple(benchmark::State& state) { run(state, "simple"); }

BENCHMARK(BM_Orca)->Arg(100)->Arg(250)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sfm)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Simple)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
