// socnav bench sweep: the sweep's own per-episode overhead (setup + storage), measured on a
// real sweep of short episodes into a real results.sqlite in a temporary folder.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "sim/cli/bench.h"
#include "sim/cli/option_ranges.h"
#include "sim/sweep.h"

namespace socnav::cli {
namespace {

struct BenchSweepArgs {
  std::string scenario = "scenarios/canonical/frontal_approach.yaml";
  int seeds = 200;
  int repeats = 5;
  int jobs = 1;
  double max_time = 0.5;
  std::string dir = "";
};

int run(const BenchSweepArgs& a) {
  namespace fs = std::filesystem;
  fs::path dir = a.dir.empty() ? fs::temp_directory_path() / "socnav_bench_sweep" : fs::path(a.dir);
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::path suite_file = dir / "suite.yaml";
  {
    std::ofstream s(suite_file);
    s << "format: socnav/suite@1\nname: bench_sweep\nscenarios: [" << fs::absolute(a.scenario).string()
      << "]\nseeds: " << a.seeds << "\npolicies: [goal-straight]\n";
  }
  scenarios::Suite suite = scenarios::load_suite(suite_file.string());
  std::vector<double> setup, storage, overhead, overhead_mean, unaccounted, episode, metrics;
  for (int r = 0; r < a.repeats; ++r) {
    sim::SweepOptions o;
    o.jobs = a.jobs;
    o.out_dir = (dir / ("run" + std::to_string(r))).string();
    o.max_time = a.max_time;
    sim::SweepSummary s = sim::run_sweep(suite, o);
    setup.push_back(s.setup_ms_median);
    storage.push_back(s.storage_ms_median);
    overhead.push_back(s.setup_ms_median + s.storage_ms_median);
    overhead_mean.push_back(s.setup_ms_mean + s.storage_ms_mean);
    metrics.push_back(s.metrics_ms_median);
    episode.push_back(s.episode_ms_total / s.ran);
    // Everything a sweep spends besides running and scoring episodes, per episode (includes
    // planning the shard, resume checks, progress and the final CSV export).
    unaccounted.push_back((s.wall_s * 1000 - s.episode_ms_total - s.metrics_ms_total) / s.ran);
  }
  nlohmann::json j = {{"bench", "sweep"},
                      {"episodes_per_run", a.seeds},
                      {"repeats", a.repeats},
                      {"jobs", a.jobs},
                      {"episode_sim_time_s", a.max_time},
                      {"setup_ms_median", median(setup)},
                      {"storage_ms_median", median(storage)},
                      {"overhead_ms_median", median(overhead)},
                      {"overhead_ms_mean", median(overhead_mean)},
                      {"wall_minus_episodes_ms_per_episode", median(unaccounted)},
                      {"episode_ms_mean", median(episode)},
                      {"metrics_ms_median", median(metrics)},
                      {"target_overhead_ms", 5.0}};
  std::printf("%s\n", j.dump(2).c_str());
  fs::remove_all(dir);
  return 0;
}

BenchRegistrar reg("sweep", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<BenchSweepArgs>();
  auto* cmd = app.add_subcommand("sweep", "Per-episode sweep overhead (setup + storage)");
  cmd->add_option("--scenario", a->scenario, "Scenario of the episodes")->capture_default_str();
  cmd->add_option("--seeds", a->seeds, "Episodes per run")
      ->transform(IntRange(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--repeats", a->repeats, "Runs (figures are medians over runs)")
      ->transform(IntRange(1, 1000))
      ->capture_default_str();
  cmd->add_option("-j,--jobs", a->jobs, "Worker threads")
      ->transform(IntRange(1, 256))
      ->capture_default_str();
  cmd->add_option("--max-time", a->max_time, "Simulated seconds per episode")
      ->check(RealRange(0, scenarios::kMaxEpisodeTime))
      ->capture_default_str();
  cmd->add_option("--dir", a->dir, "Scratch folder (default: a temp folder, removed after)");
  return [a] { return run(*a); };
});

}  // namespace
}  // namespace socnav::cli
