// socnav dataset SUITE.yaml --out DIR --samples N: the E-SocialNav data engine. Drives the suite's
// episodes with the teacher policy, renders decision frames, annotates them from the true state
// and writes sft.json / dpo.json / eval.jsonl / test.json + PNG frames (docs/dataset.md).
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "scenarios/scenario.h"
#include "scenarios/suite.h"
#include "scenarios/value.h"
#include "sim/cli/command.h"
#include "sim/cli/option_ranges.h"
#include "render/ego_renderer.h"
#include "sim/cli/frame_renderer.h"
#include "sim/cli/model_handoff.h"
#include "sim/dataset/exporter.h"

namespace socnav::cli {
namespace {

struct DatasetArgs {
  std::string suite;
  sim::dataset::ExportOptions options;
  std::string dpo = "action";
  bool fixed_wording = false;
};

// A suite file, or a single scenario file (then its episodes use seed 0, 1, ... per round).
scenarios::Suite load_suite_or_scenario(const std::string& path) {
  scenarios::Value doc = scenarios::parse_yaml_file(path);
  const scenarios::Value* format = doc.is_map() ? doc.find("format") : nullptr;
  if (format && format->is_scalar() && format->scalar == scenarios::kFormatV1) {
    scenarios::Scenario s = scenarios::load_scenario(path);
    scenarios::Suite suite;
    suite.name = s.name;
    suite.source_file = path;
    scenarios::EpisodeSpec e;
    e.scenario_file = path;
    e.scenario_name = s.name;
    suite.episodes.push_back(e);
    return suite;
  }
  return scenarios::load_suite(path);
}

// Frames from the OSMesa renderer with its instance-id image, so only people that actually show
// in the frame are described (field of view, walls, other people, size in pixels).
sim::dataset::DatasetRenderer dataset_renderer(std::uint64_t noise_seed) {
  return [noise_seed](const sim::Snapshot& snap, const scenarios::Scenario& scenario) {
    render::EgoOptions options;
    options.ids = true;
    options.noise_seed = frame_noise_seed(noise_seed, snap.t);
    render::EgoFrame frame = render::render_ego(snap, scenario, options);
    sim::dataset::DatasetFrame f;
    f.person_pixels = std::vector<int>(snap.people.size(), 0);
    for (std::uint16_t id : frame.ids) {
      const int person = render::person_of(id);
      if (person >= 0 && person < static_cast<int>(f.person_pixels->size())) (*f.person_pixels)[person] += 1;
    }
    f.rgb = std::move(frame.rgb);
    return f;
  };
}

int run(DatasetArgs& a) {
  hand_off_if_model_policy({a.options.teacher, a.options.driver});
  if (a.dpo == "all") a.options.dpo_scope = sim::dataset::DpoScope::kAll;
  else if (a.dpo == "action") a.options.dpo_scope = sim::dataset::DpoScope::kAction;
  else throw UsageError("--dpo must be 'action' or 'all', not '" + a.dpo + "'");
  a.options.annotator.vary_wording = !a.fixed_wording;
  if (!a.options.driver.empty()) a.options.driver_frames = default_frame_renderer(a.options.seed);
  scenarios::Suite suite = load_suite_or_scenario(a.suite);
  Progress progress("dataset", a.options.samples);
  sim::dataset::ExportSummary s;
  try {
    s = sim::dataset::export_dataset(suite, a.options, dataset_renderer(a.options.seed),
                                     [&](long done) { progress.update(done); });
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  progress.finish();
  std::printf("dataset %s: %ld train + %ld test frames from %ld episodes, %ld DPO pairs, teacher=%s, "
              "visibility=%s -> %s\n",
              suite.name.c_str(), s.train, s.test, s.episodes, s.dpo_pairs, s.teacher.c_str(),
              s.visibility_source.c_str(), a.options.out_dir.c_str());
  // Frames per action, beside the teacher's decisions per action (they differ where
  // --max-action-share skipped decisions; an export appended to one from before the decision
  // counts has fewer decisions than frames).
  std::set<std::string> actions;
  for (const auto* counts : {&s.action_counts, &s.decision_action_counts})
    for (const auto& entry : *counts) actions.insert(entry.first);
  auto count = [](const std::map<std::string, long>& counts, const std::string& action) {
    const auto found = counts.find(action);
    return found == counts.end() ? 0L : found->second;
  };
  std::printf("  frames  decisions  action\n");
  for (const std::string& action : actions)
    std::printf("  %6ld  %9ld  %s\n", count(s.action_counts, action),
                count(s.decision_action_counts, action), action.c_str());
  return 0;
}

CommandRegistrar reg("dataset", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<DatasetArgs>();
  auto& o = args->options;
  auto* cmd = app.add_subcommand("dataset", "Export an E-SocialNav dialog dataset (SFT, DPO, eval) from a suite");
  cmd->add_option("suite", args->suite, "Suite YAML (or a single scenario YAML)")->required();
  cmd->add_option("--out", o.out_dir, "Output folder")->required();
  cmd->add_option("--samples", o.samples, "Frames to export (train + test)")
      ->transform(IntRange(1, 100000000))
      ->capture_default_str();
  cmd->add_option("--split", o.split, "Share of frames in the train split")
      ->check(RealRange(0, 1))
      ->capture_default_str();
  cmd->add_option("--seed", o.seed, "Dataset seed (episode seeds and wording)")
      ->transform(SeedRange())
      ->capture_default_str();
  cmd->add_option("--stride", o.stride, "Take every N-th decision of an episode")
      ->transform(IntRange(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--skip", o.skip_decisions, "Decisions skipped at the start of each episode")
      ->transform(IntRange(0, 1000000))
      ->capture_default_str();
  cmd->add_option("--max-per-episode", o.max_per_episode, "Frames per episode at most")
      ->transform(IntRange(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--max-action-share", o.max_action_share,
                  "No action gets more than this share of the frames (1 = no cap)")
      ->check(RealRange(1e-9, 1))
      ->capture_default_str();
  cmd->add_option("--teacher", o.teacher, "Policy that labels the action (default: oracle if built, else goal-straight)");
  cmd->add_option("--dpo", args->dpo, "DPO pairs for the 'action' question or 'all' questions")
      ->capture_default_str();
  cmd->add_option("--max-described", o.annotator.max_described, "People described individually")
      ->transform(IntRange(0, 1000))
      ->capture_default_str();
  cmd->add_flag("--fixed-wording", args->fixed_wording, "Always the first phrasing (no variation)");
  cmd->add_option("--driver", o.driver,
                  "DAgger: the policy that drives while the teacher labels (e.g. esocialnav; "
                  "default: the teacher drives)");
  cmd->add_option("--driver-model", o.driver_model, "Checkpoint folder of a model-backed driver");
  cmd->add_flag("--append", o.append,
                "Add --samples train frames to the earlier export in --out (DAgger rounds)");
  cmd->add_option("--observation", o.observation,
                  "Sentences before the first question: route or route_around_people, speed, "
                  "people (comma-separated; default none: the image alone)")
      ->delimiter(',');
  return [args] { return run(*args); };
});

}  // namespace
}  // namespace socnav::cli
