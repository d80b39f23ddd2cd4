// socnav render SCENARIO.yaml --t SECONDS --out frame.png: runs the episode (scenario policy,
// or --policy) up to time t and writes what the robot's camera sees then, optionally with its
// depth and instance-id images and the top-down view.
#include <cmath>
#include <cstdio>

#include "render/ego_renderer.h"
#include "render/image_io.h"
#include "render/topdown.h"
#include "scenarios/scenario.h"
#include "scenarios/suite.h"
#include "sim/cli/command.h"
#include "sim/cli/option_ranges.h"
#include "sim/cli/frame_renderer.h"
#include "sim/cli/model_handoff.h"
#include "sim/episode.h"

namespace socnav::cli {
namespace {

struct RenderArgs {
  std::string scenario;
  double t = 0;
  std::string out;
  std::string depth, ids, topdown;
  std::uint64_t seed = 0;
  std::string policy;
  std::string planner = agents::kDefaultPlanner;  // the same episode `socnav run` gives
  agents::ModelSettings model;
};

int run(const RenderArgs& a) {
  if (!(a.t >= 0) || !std::isfinite(a.t))
    throw UsageError("--t must be a time >= 0 s (got " + std::to_string(a.t) + ")");
  scenarios::Scenario scenario = scenarios::load_scenario(a.scenario);
  hand_off_if_model_policy({a.policy.empty() ? scenario.policy.name : a.policy});
  sim::RunOptions options;
  options.policy = a.policy;
  options.seed = a.seed;
  options.planner = a.planner;
  options.model = a.model;
  options.render_frame = default_frame_renderer(a.seed);
  sim::Episode episode(scenario, options);
  constexpr double kTimeTolerance = 1e-9;  // s
  while (!episode.done() && episode.snapshot().t < a.t - kTimeTolerance) episode.step();
  const sim::Snapshot snapshot = episode.snapshot();
  if (snapshot.t < a.t - kTimeTolerance) {
    std::fprintf(stderr, "socnav render: the episode ended (%s) at t=%.2f s; rendering that state\n",
                 sim::to_string(episode.log().outcome), snapshot.t);
  }

  render::EgoOptions ego;
  ego.depth = !a.depth.empty();
  ego.ids = true;  // counts the visible people for the summary line
  ego.noise_seed = frame_noise_seed(a.seed, snapshot.t);
  render::EgoFrame frame = render::render_ego(snapshot, scenario, ego);
  render::write_png(a.out, frame.rgb);
  if (!a.depth.empty()) render::write_depth_png(a.depth, frame.depth, frame.width(), frame.height());
  if (!a.ids.empty()) render::write_ids_png(a.ids, frame.ids, frame.width(), frame.height());
  if (!a.topdown.empty()) {
    render::TopDownOverlay overlay;
    for (const auto& p : episode.trajectory().points) overlay.plan.push_back(p.pose);
    if (!episode.log().decisions.empty()) overlay.text = episode.log().decisions.back().text;
    render::TopDownOptions td;
    td.size = frame.height();
    render::write_png(a.topdown, render::render_topdown(snapshot, scenario, overlay, td));
  }

  std::vector<bool> seen(snapshot.people.size(), false);
  for (std::uint16_t id : frame.ids) {
    int person = render::person_of(id);
    if (person >= 0 && person < static_cast<int>(seen.size())) seen[person] = true;
  }
  int visible = 0;
  for (bool s : seen) visible += s ? 1 : 0;
  std::printf("%s  t=%.2fs  %dx%d  people visible=%d of %zu  -> %s\n", scenario.name.c_str(),
              snapshot.t, frame.width(), frame.height(), visible, snapshot.people.size(),
              a.out.c_str());
  return 0;
}

CommandRegistrar reg("render", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render", "Render the robot's camera frame at time t of an episode");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option("--t", args->t, "Episode time to render, s (>= 0)")
      ->check(RealRange(0, scenarios::kMaxEpisodeTime))
      ->required();
  cmd->add_option("--out", args->out, "Egocentric frame, PNG")->required();
  cmd->add_option("--depth", args->depth, "Depth image, 16-bit PNG in mm (0 = nothing)");
  cmd->add_option("--ids", args->ids, "Instance ids, 16-bit PNG (0 background, 1+id people, ...)");
  cmd->add_option("--topdown", args->topdown, "Top-down view, PNG");
  cmd->add_option("--seed", args->seed, "Episode seed")->transform(SeedRange());
  cmd->add_option("--policy", args->policy, "Policy name (default: the scenario's policy)");
  cmd->add_option("--planner", args->planner, "Planner name")->capture_default_str();
  add_model_options(cmd, &args->model);
  return [args] { return run(*args); };
});

}  // namespace
}  // namespace socnav::cli
