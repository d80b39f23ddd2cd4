// socnav bench crowd --model {sfm,orca,simple} --people N[,M...] --steps S [--repeats R]:
// crowd-model milliseconds per step on the scenes of agents/crowd/bench_scenes.h, printed as
// JSON; with several sizes, also how the cost grows from the first to the last.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>

#include "agents/crowd/bench_scenes.h"
#include "sim/cli/bench.h"
#include "sim/cli/option_ranges.h"

namespace socnav::cli {
namespace {

struct Args {
  std::string model = "orca";
  std::vector<int> people = {250};
  int steps = 200;
  int repeats = 5;
};

// CPU time of this thread (s): on a machine shared with other builds, closer to the unloaded
// cost than wall time.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Median ms per step of `people` people over `a.steps` steps, a.repeats fresh scenes.
nlohmann::json time_people(const Args& a, int people) {
  std::vector<double> runs, cpu_runs;
  std::string description;
  for (int r = 0; r < a.repeats; ++r) {
    auto scene = agents::make_bench_scene(a.model, people);  // fresh scene: same work each run
    description = scene.description;
    for (int k = 0; k < 20; ++k) scene.step();  // leave the start configuration
    const double cpu_start = thread_cpu_s();
    auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < a.steps; ++k) scene.step();
    double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    runs.push_back(ms / a.steps);
    cpu_runs.push_back(1e3 * (thread_cpu_s() - cpu_start) / a.steps);
  }
  return {{"people", people},
          {"scene", description},
          {"ms_per_step", median(runs)},
          {"ms_per_step_runs", runs},
          {"cpu_ms_per_step", median(cpu_runs)},
          {"cpu_ms_per_step_runs", cpu_runs}};
}

int run(const Args& a) {
  if (a.steps < 1 || a.repeats < 1) throw UsageError("--steps and --repeats must be at least 1");
  std::vector<nlohmann::json> sizes;
  for (int people : a.people) sizes.push_back(time_people(a, people));
  // One size: its figures at the top level. Several: each in by_people, plus how the cost grows
  // from the first to the last (linear growth would be last/first people).
  nlohmann::json out = sizes.size() == 1 ? sizes.front() : nlohmann::json::object();
  out.update({{"bench", "crowd"},
              {"model", a.model},
              {"steps", a.steps},
              {"repeats", a.repeats},
              {"threads", 1}});
  if (sizes.size() > 1) {
    const nlohmann::json& first = sizes.front();
    const nlohmann::json& last = sizes.back();
    out["by_people"] = sizes;
    out["scaling"] = {
        {"from_people", first["people"]},
        {"to_people", last["people"]},
        {"people_ratio", last["people"].get<double>() / first["people"].get<double>()},
        {"cpu_ms_ratio",
         last["cpu_ms_per_step"].get<double>() / first["cpu_ms_per_step"].get<double>()}};
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

BenchRegistrar reg("crowd", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("crowd", "Crowd-model ms per step (RVO2 Circle for orca)");
  cmd->add_option("--model", args->model, "Crowd model")
      ->check(CLI::IsMember({"orca", "sfm", "simple"}))
      ->capture_default_str();
  cmd->add_option("--people", args->people,
                  "Number of people; several (--people 100,1000) also report the cost ratio")
      ->delimiter(',')
      ->transform(IntRange(1, 100000))
      ->capture_default_str();
  cmd->add_option("--steps", args->steps, "Timed steps per run")
      ->transform(IntRange(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--repeats", args->repeats, "Runs; the median is reported")
      ->transform(IntRange(1, 1000))
      ->capture_default_str();
  return [args] { return run(*args); };
});

}  // namespace
}  // namespace socnav::cli
