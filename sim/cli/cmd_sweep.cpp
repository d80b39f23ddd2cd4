// socnav sweep SUITE.yaml: every episode of a suite on N worker threads, stored in
// DIR/results.sqlite (one transaction per episode) and DIR/results.csv. See docs/sweeps.md.
#include <cstdio>
#include <memory>

#include "eval/metrics.h"
#include "sim/cli/command.h"
#include "sim/cli/frame_renderer.h"
#include "sim/cli/model_handoff.h"
#include "sim/cli/option_ranges.h"
#include "sim/results_db.h"
#include "sim/sweep.h"

namespace socnav::cli {
namespace {

struct SweepArgs {
  std::string suite;
  int jobs = 1;
  std::string out = "out/sweep";
  bool resume = false;
  bool retry_failed = false;
  std::string shard = "0/1";
  std::string metrics_profile = eval::kDefaultProfile;
  double max_time = 0;
  std::string planner = agents::kDefaultPlanner;
  agents::ModelSettings model;
};

constexpr long kMaxShards = 1000000;

// "I/N" -> (I, N), 0 <= I < N <= kMaxShards, both in decimal digits (no wrap-around); false
// when `s` is not that.
bool parse_shard(const std::string& s, int* index, int* count) {
  const size_t slash = s.find('/');
  if (slash == std::string::npos) return false;
  auto number = [](const std::string& digits, long* out) {
    if (digits.empty() || digits.size() > 7 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      return false;
    *out = std::stol(digits);
    return true;
  };
  long i = 0, n = 0;
  if (!number(s.substr(0, slash), &i) || !number(s.substr(slash + 1), &n)) return false;
  if (n < 1 || n > kMaxShards || i >= n) return false;
  *index = static_cast<int>(i);
  *count = static_cast<int>(n);
  return true;
}

std::string shard_expected(const std::string& s) {
  return "expected I/N with 0 <= I < N <= " + std::to_string(kMaxShards) + " (e.g. 0/4), got '" +
         s + "'";
}

int run(const SweepArgs& a) {
  int shard_index = 0, shard_count = 1;
  if (!parse_shard(a.shard, &shard_index, &shard_count))
    throw UsageError("--shard: " + shard_expected(a.shard));
  scenarios::Suite suite = scenarios::load_suite(a.suite);
  std::vector<std::string> policies;
  for (const auto& e : suite.episodes) policies.push_back(e.policy);
  hand_off_if_model_policy(policies);
  sim::SweepOptions o;
  o.jobs = a.jobs;
  o.out_dir = a.out;
  o.resume = a.resume;
  o.retry_failed = a.retry_failed;
  o.shard_index = shard_index;
  o.shard_count = shard_count;
  o.metrics_profile = a.metrics_profile;
  o.max_time = a.max_time;
  o.planner = a.planner;
  o.model = a.model;
  if (const RendererLink* renderer = linked_renderer())  // socnav-model only (model_handoff.h)
    o.make_renderer = renderer->frame_renderer;
  std::unique_ptr<Progress> progress;
  o.on_start = [&](long total) {
    if (total > 0) progress = std::make_unique<Progress>("sweep " + suite.name, total);
  };
  o.on_progress = [&](long done, long) { progress->update(done); };
  sim::SweepSummary s = sim::run_sweep(suite, o);
  if (progress) progress->finish();
  std::printf("sweep %s: %ld episodes in the suite, %ld in shard %d/%d, %ld already stored, "
              "ran %ld (%ld failed) in %.1f s with -j %d\n",
              suite.name.c_str(), s.suite_episodes, s.shard_episodes, shard_index, shard_count,
              s.already_stored, s.ran, s.failed, s.wall_s, a.jobs);
  if (s.ran > 0)
    std::printf("per-episode overhead (medians): setup %.3f ms, storage %.3f ms; metrics %.2f ms\n",
                s.setup_ms_median, s.storage_ms_median, s.metrics_ms_median);
  std::printf("-> %s, %s\n", s.db_path.c_str(), s.csv_path.c_str());
  if (s.plan_timeout_episodes > 0) {
    std::fprintf(stderr, "socnav: warning: in %ld episode(s) a plan hit the planner's wall-clock "
                 "budget and became a safe stop; those results can depend on machine load "
                 "(column plan_timeouts; try a lower -j)\n", s.plan_timeout_episodes);
  }
  if (s.failed > 0) {
    std::fprintf(stderr, "socnav: warning: %ld episode(s) failed; their reasons are in the "
                 "'error' column (socnav report lists them)\n", s.failed);
  }
  return 0;
}

CommandRegistrar reg("sweep", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep", "Run every episode of a suite in parallel into a "
                                          "results database");
  cmd->add_option("suite", a->suite, "Suite YAML file")->required();
  cmd->add_option("-j,--jobs", a->jobs, "Worker threads")
      ->transform(IntRange(1, 256))
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output folder (results.sqlite, results.csv)")
      ->capture_default_str();
  cmd->add_flag("--resume", a->resume, "Continue the folder's results: run only what is missing");
  cmd->add_flag("--retry-failed", a->retry_failed, "With --resume: run failed episodes again");
  cmd->add_option("--shard", a->shard, "Run shard I of N (0-based, every N-th episode)")
      ->check(CLI::Validator(
          [](std::string& s) {
            int i = 0, n = 0;
            return parse_shard(s, &i, &n) ? std::string() : shard_expected(s);
          },
          "I/N"))
      ->capture_default_str();
  cmd->add_option("--metrics-profile", a->metrics_profile,
                  "Metric definitions: socnav, hunav, socnavbench, crowdnav, sean, francis")
      ->capture_default_str();
  cmd->add_option("--max-time", a->max_time, "Time limit in s for every episode (default: each "
                                             "scenario's)")
      ->check(RealRange(0, scenarios::kMaxEpisodeTime));
  cmd->add_option("--planner", a->planner, "Planner name")->capture_default_str();
  add_model_options(cmd, &a->model);
  return [a] { return run(*a); };
});

}  // namespace
}  // namespace socnav::cli
