// socnav run SCENARIO.yaml: one closed-loop episode, written to DIR/episode.json and
// DIR/trajectory.csv.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "eval/metrics.h"
#include "scenarios/scenario.h"
#include "sim/cli/command.h"
#include "sim/cli/frame_renderer.h"
#include "sim/cli/model_handoff.h"
#include "sim/cli/option_ranges.h"
#include "sim/episode.h"
#include "sim/episode_output.h"
#include "sim/sweep.h"

namespace socnav::cli {
namespace {

struct RunArgs {
  std::string scenario;
  std::string policy;
  std::uint64_t seed = 0;
  std::string out = "out/run";
  double max_time = 0;
  bool profile = false;
  agents::ModelSettings model;
  std::string planner = agents::kDefaultPlanner;
  std::string metrics_profile = eval::kDefaultProfile;
  bool video = false, frames = false;
  std::string video_rate = "decision";
};

int run(const RunArgs& a) {
  eval::metric_profile(a.metrics_profile);  // unknown names fail before the episode runs
  scenarios::Scenario scenario = scenarios::load_scenario(a.scenario);
  hand_off_if_model_policy({a.policy.empty() ? scenario.policy.name : a.policy});
  if (a.video || a.frames) hand_off_to_model();  // they draw frames
  sim::prepare_output_folder(a.out);  // a file or an unwritable place fails before the episode
  sim::RunOptions options;
  options.policy = a.policy;
  options.seed = a.seed;
  options.max_time = a.max_time;
  options.model = a.model;
  options.planner = a.planner;
  // Only socnav-model links a renderer; socnav has handed off every run that would draw.
  std::unique_ptr<EpisodeRecorder> recorder;
  if (const RendererLink* renderer = linked_renderer()) {
    options.render_frame = renderer->frame_renderer(a.seed);
    if (a.video || a.frames)
      recorder = renderer->recorder({a.video ? a.out + "/episode.mp4" : "",
                                     a.frames ? a.out + "/frames" : "", a.video_rate == "physics",
                                     a.seed});
  }
  if (recorder) recorder->attach(options, scenario);
  sim::EpisodeResult result = sim::run_episode(scenario, options);
  if (recorder) recorder->finish(result, scenario);
  eval::MetricValues metrics =
      eval::compute_metrics(result.log, sim::episode_info(scenario), a.metrics_profile);

  auto summary =
      sim::with_timings(sim::episode_summary(scenario, options, result, metrics), result);
  summary["metrics_profile"] = a.metrics_profile;
  sim::write_file_atomic(a.out + "/episode.json", summary.dump(2) + "\n");
  sim::write_file_atomic(a.out + "/trajectory.csv", sim::trajectory_csv(result.log));

  // The one-line summary uses socnav's names whatever profile the file got.
  eval::MetricValues basic = eval::compute_basic_metrics(result.log, sim::episode_info(scenario));
  std::printf("%s  policy=%s  seed=%llu  outcome=%s  t=%.2fs  path=%.2fm  -> %s\n",
              scenario.name.c_str(), result.policy.c_str(), static_cast<unsigned long long>(a.seed),
              sim::to_string(result.log.outcome), eval::metric(basic, "duration"),
              eval::metric(basic, "path_length"), a.out.c_str());
  if (a.profile) {
    std::printf("%-10s %10s %8s %10s\n", "stage", "total_ms", "calls", "ms/call");
    for (const auto& [stage, ms] : result.profile.total_ms) {
      long calls = result.profile.calls.at(stage);
      std::printf("%-10s %10.2f %8ld %10.4f\n", stage.c_str(), ms, calls, ms / calls);
    }
    std::printf("%-10s %10.2f\n", "wall", result.wall_ms);
  }
  return 0;
}

CommandRegistrar reg("run", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run one closed-loop episode of a scenario");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option("--policy", args->policy, "Policy name (default: the scenario's policy)");
  cmd->add_option("--seed", args->seed, "Episode seed")->transform(SeedRange());
  cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
  cmd->add_option("--max-time", args->max_time, "Time limit in s (default: the scenario's)")
      ->check(RealRange(0, scenarios::kMaxEpisodeTime));
  add_model_options(cmd, &args->model);
  cmd->add_option("--planner", args->planner, "Planner name")->capture_default_str();
  cmd->add_flag("--profile", args->profile, "Print wall time per pipeline stage");
  cmd->add_flag("--video", args->video, "Write DIR/episode.mp4: camera and top-down side by side");
  cmd->add_flag("--frames", args->frames, "Write the decision frames to DIR/frames/*.png");
  cmd->add_option("--video-rate", args->video_rate, "Video frames at each decision or physics step")
      ->check(CLI::IsMember({"decision", "physics"}))
      ->capture_default_str();
  cmd->add_option("--metrics-profile", args->metrics_profile,
                  "Metric definitions: socnav, hunav, socnavbench, crowdnav, sean, francis")
      ->capture_default_str();
  return [args] { return run(*args); };
});

}  // namespace
}  // namespace socnav::cli
