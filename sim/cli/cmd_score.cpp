// socnav score TRAJ.csv [--episode FILE | --scenario FILE] [--profile P]... [--all-profiles]
// [--format text|json]: scores a trajectory written by socnav or by any tool in the same column
// layout, under one or every metric profile, side by side, so the tools' definitions can be
// compared on the same motion (docs/metrics.md, "Rescoring").
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "eval/metrics.h"
#include "scenarios/scenario.h"
#include "sim/cli/command.h"
#include "common/outside_file.h"
#include "sim/episode_output.h"
#include "sim/trajectory_file.h"

namespace socnav::cli {
namespace {

struct ScoreArgs {
  std::string trajectory;
  std::string episode;
  std::string scenario;
  std::vector<std::string> profiles;
  bool all_profiles = false;
  std::string format = "text";
};

struct Scored {
  std::string profile;
  eval::MetricValues values;
};

// The robot, goal and walls: from --scenario, else --episode or the episode.json beside TRAJ.
sim::EpisodeFacts episode_facts(const ScoreArgs& a, scenarios::Scenario& scenario) {
  if (!a.scenario.empty()) {
    scenario = scenarios::load_scenario(a.scenario);
    sim::EpisodeFacts f;
    *f.map = scenario.map;
    f.info = sim::episode_info(scenario);
    f.info.map = f.map.get();
    return f;
  }
  std::string path = a.episode;
  if (path.empty()) {
    path = (std::filesystem::path(a.trajectory).parent_path() / "episode.json").string();
    if (!std::filesystem::exists(path))
      throw UsageError("no episode.json beside " + a.trajectory +
                       ": give --episode FILE or --scenario FILE (the robot's radius and goal)");
  }
  return sim::episode_facts_from_json(read_outside_file(path), path);
}

std::string format_value(double v) {
  if (std::isnan(v)) return "undefined";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void print_text(const std::vector<Scored>& scored, const sim::EpisodeLog& log) {
  std::vector<std::string> names;  // every output once, in first-seen order
  for (const auto& s : scored)
    for (const auto& [name, v] : s.values)
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  size_t width = 6;
  for (const auto& n : names) width = std::max(width, n.size());
  std::printf("%zu steps, dt %.4g s, outcome %s\n", log.steps.size(), log.dt,
              sim::to_string(log.outcome));
  std::printf("%-*s", static_cast<int>(width), "output");
  for (const auto& s : scored) std::printf("  %14s", s.profile.c_str());
  std::printf("\n");
  for (const auto& n : names) {
    std::printf("%-*s", static_cast<int>(width), n.c_str());
    for (const auto& s : scored) {
      std::string cell;
      for (const auto& [name, v] : s.values)
        if (name == n) cell = format_value(v);
      std::printf("  %14s", cell.c_str());
    }
    std::printf("\n");
  }
}

int run(const ScoreArgs& a) {
  std::vector<std::string> profiles = a.all_profiles ? eval::metric_profile_names() : a.profiles;
  if (profiles.empty()) profiles = {eval::kDefaultProfile};
  for (const auto& p : profiles) {
    try {
      eval::metric_profile(p);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
  if (a.format != "text" && a.format != "json")
    throw UsageError("--format must be text or json, got '" + a.format + "'");
  sim::EpisodeLog log =
      sim::parse_trajectory_csv(read_outside_file(a.trajectory), a.trajectory);
  scenarios::Scenario scenario;  // owns the map when the facts come from a scenario
  sim::EpisodeFacts facts = episode_facts(a, scenario);
  sim::apply_facts(log, facts);
  std::vector<Scored> scored;
  for (const auto& p : profiles) scored.push_back({p, eval::compute_metrics(log, facts.info, p)});
  if (a.format == "json") {
    nlohmann::json j = {{"trajectory", a.trajectory},
                        {"steps", log.steps.size()},
                        {"outcome", sim::to_string(log.outcome)},
                        {"events_derived", !facts.events.has_value()}};
    for (const auto& s : scored) j["profiles"][s.profile] = sim::metrics_json(s.values);
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    print_text(scored, log);
  }
  return 0;
}

CommandRegistrar reg("score", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<ScoreArgs>();
  auto* cmd = app.add_subcommand(
      "score", "Score a trajectory CSV (socnav's or any tool's) under metric profiles");
  cmd->add_option("trajectory", a->trajectory, "trajectory.csv in socnav's column layout")
      ->required();
  auto* episode = cmd->add_option("--episode", a->episode,
                                  "episode.json with the robot, goal, walls and events "
                                  "(default: the one beside the trajectory)");
  cmd->add_option("--scenario", a->scenario,
                  "Scenario giving the robot, goal and map instead (events are then derived "
                  "from the geometry)")
      ->excludes(episode);
  auto* profile = cmd->add_option("--profile", a->profiles, "Profile (repeatable; default socnav)");
  cmd->add_flag("--all-profiles", a->all_profiles, "Every profile, side by side")
      ->excludes(profile);
  cmd->add_option("--format", a->format, "text or json")->capture_default_str();
  return [a] { return run(*a); };
});

}  // namespace
}  // namespace socnav::cli
