#pragma once
// Sweeps: a suite's episodes (scenario x variation x policy x seed) run on N worker threads,
// each finished episode committed to DIR/results.sqlite in its own transaction, then
// DIR/results.csv written from the database. An episode that throws is stored as failed with its
// reason and the sweep goes on. Resume skips every stored episode; shards take every N-th
// episode of the expansion. Results do not depend on -j or sharding: every episode is a pure
// function of its spec (scenario, overrides, seed, policy).
#include <cstdint>
#include <functional>
#include <string>

#include "scenarios/suite.h"
#include "sim/episode.h"

namespace socnav::sim {

struct SweepOptions {
  int jobs = 1;                  // worker threads
  std::string out_dir = "out/sweep";
  bool resume = false;           // continue DIR/results.sqlite: run only what is missing
  bool retry_failed = false;     // with resume: run failed episodes again too
  int shard_index = 0;           // this process runs episodes with index % shard_count ==
  int shard_count = 1;           //   shard_index (0-based)
  std::string metrics_profile = "socnav";
  double max_time = 0;           // s; > 0 overrides every scenario's time limit (at most
                                 //   scenarios::kMaxEpisodeTime)
  std::string planner = agents::kDefaultPlanner;
  agents::ModelSettings model;   // --model, --endpoint, --api-model (agents/policies/policy.h)
  double trajectory_dt = 0.2;    // s between stored trajectory samples
  // Camera frames for policies that need them, made per episode from its seed (may be empty).
  std::function<FrameRenderer(std::uint64_t seed)> make_renderer;
  // Called once with the number of episodes about to run, then after each committed episode
  // (from worker threads, serialised).
  std::function<void(long total)> on_start;
  std::function<void(long done, long total)> on_progress;
};

struct SweepSummary {
  long suite_episodes = 0;   // in the whole suite
  long shard_episodes = 0;   // in this shard
  long already_stored = 0;   // skipped on resume
  long ran = 0;
  long failed = 0;           // of those that ran
  long plan_timeout_episodes = 0;  // of those, episodes where a plan hit its wall-clock budget
  double wall_s = 0;
  // Per-episode sweep overhead (ms): setup (scenario lookup, hash, options) + storage (one
  // transaction), medians over the episodes that ran. Diagnostic only.
  double setup_ms_median = 0, storage_ms_median = 0, metrics_ms_median = 0;
  double setup_ms_mean = 0, storage_ms_mean = 0;
  double episode_ms_total = 0, metrics_ms_total = 0;  // summed over the episodes that ran
  std::string db_path, csv_path;
};

// Throws InputError for bad options, a changed configuration on resume, or a database that is
// not ours; std::runtime_error when the disk fails.
SweepSummary run_sweep(const scenarios::Suite& suite, const SweepOptions& options);

// Makes the output folder `dir` (--out of sweep, merge and run) if missing. Throws InputError
// naming it when it is an existing file, cannot be made, or is not writable, so that the
// command fails before any work rather than after.
void prepare_output_folder(const std::string& dir);

// Rewrites DIR/results.csv from the database (also used by merge).
std::string write_results_csv(const std::string& db_path, const std::string& csv_path);

// Decimated paths of an episode as JSON, mm resolution (for report plots and approximate
// rescoring; trajectory.csv is the exact one): {"dt", "robot_radius", "goal": [x, y],
// "goal_radius", "start": [x, y, theta], "t": [...], "robot": [[x, y, theta, v, w]...],
// "people_radius": [...], "people": [[[x, y, vx, vy, heading, group] | null, ...], ...]}
// at every `every`-th step (and the last); null while a person is not in the scene.
std::string trajectory_json(const EpisodeLog& log, const scenarios::RobotSpec& robot, long every);
// The scenario's static map, start and goal as JSON (for trajectory plots).
std::string map_json(const scenarios::Scenario& scenario);

}  // namespace socnav::sim
