#include "sim/dataset/exporter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "agents/policies/policy.h"
#include "model/train/png_image.h"
#include "sim/core/rng.h"
#include "sim/episode.h"
#include "sim/episode_output.h"

namespace socnav::sim::dataset {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;  // keeps the reference formats' key order

std::string sample_id(long index) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06ld", index);
  return buf;
}

// One (scenario, variation, seed) of the suite; the suite's policies do not matter here because
// the teacher drives every episode.
struct EpisodeSlot {
  const scenarios::EpisodeSpec* spec;
  std::string key;
};

std::vector<EpisodeSlot> unique_slots(const scenarios::Suite& suite) {
  std::vector<EpisodeSlot> out;
  std::set<std::string> seen;
  for (const auto& e : suite.episodes) {
    std::string key = e.scenario_file + "|" + e.variation + "|" + std::to_string(e.seed);
    if (seen.insert(key).second) out.push_back({&e, key});
  }
  return out;
}

// A folder the exporter may (re)write: absent, empty, or an earlier export (has dataset.json).
void prepare_out_dir(const std::string& dir) {
  if (fs::exists(dir)) {
    if (!fs::is_directory(dir)) throw std::invalid_argument("--out " + dir + " is not a folder");
    bool empty = fs::directory_iterator(dir) == fs::directory_iterator();
    if (!empty && !fs::exists(fs::path(dir) / "dataset.json"))
      throw std::invalid_argument("--out " + dir +
                                  " is not empty and holds no earlier dataset (dataset.json); "
                                  "refusing to overwrite it");
    fs::remove_all(fs::path(dir) / "images");
  }
  fs::create_directories(fs::path(dir) / "images");
}

Json conversations(const Dialog& d) {
  Json conv = Json::array();
  for (int q = 0; q < 5; ++q) {
    conv.push_back({{"from", "human"},
                    {"value", (q == 0 ? std::string("<image>\n") : std::string()) + d.turns[q].question}});
    conv.push_back({{"from", "gpt"}, {"value", d.turns[q].answer}});
  }
  return conv;
}

}  // namespace

std::string default_teacher() {
  for (const auto& name : agents::policy_names())
    if (name == "oracle") return "oracle";
  return "goal-straight";
}

ExportSummary export_dataset(const scenarios::Suite& suite, const ExportOptions& o,
                             const DatasetRenderer& render,
                             const std::function<void(long)>& progress) {
  if (o.out_dir.empty()) throw std::invalid_argument("no output folder given");
  if (o.samples < 1) throw std::invalid_argument("--samples must be at least 1");
  if (!(o.split >= 0.0 && o.split <= 1.0)) throw std::invalid_argument("--split must be in [0, 1]");
  if (o.stride < 1 || o.max_per_episode < 1 || o.skip_decisions < 0)
    throw std::invalid_argument("stride and max-per-episode must be >= 1, skip >= 0");
  if (!(o.max_action_share > 0.0 && o.max_action_share <= 1.0))
    throw std::invalid_argument("--max-action-share must be in (0, 1]");
  if (!render) throw std::invalid_argument("no renderer is built in: cannot draw dataset frames");
  const std::vector<EpisodeSlot> slots = unique_slots(suite);
  if (slots.empty()) throw std::invalid_argument("the suite has no episodes");

  ExportSummary summary;
  summary.teacher = o.teacher.empty() ? default_teacher() : o.teacher;
  prepare_out_dir(o.out_dir);

  Json sft = Json::array(), test = Json::array(), dpo = Json::array();
  std::string eval_lines, sample_lines;
  bool used_ids = false, used_geometry = false;
  long index = 0;
  const long per_action_cap = std::max(
      1L, static_cast<long>(std::floor(o.max_action_share * static_cast<double>(o.samples) + 1e-9)));
  const std::uint64_t wording_base = derive_seed(o.seed, "dataset/wording");
  const std::uint64_t dpo_base = derive_seed(o.seed, "dataset/dpo");

  for (int round = 0; round < o.max_rounds && index < o.samples; ++round) {
    const long before_round = index;
    for (const EpisodeSlot& slot : slots) {
      if (index >= o.samples) break;
      // Whole episodes go to one split (frames of one episode are alike); an episode is a test
      // episode while the test share is below its target.
      const bool is_test = static_cast<double>(summary.test) <
                           (1.0 - o.split) * static_cast<double>(summary.train + summary.test) - 1e-9;
      const std::uint64_t episode_seed =
          derive_seed(o.seed, "dataset/episode/" + slot.key + "/" + std::to_string(round));
      scenarios::Scenario scenario = scenarios::materialise(*slot.spec);
      RunOptions run;
      run.policy = summary.teacher;
      run.seed = episode_seed;
      long decision = 0, taken = 0;
      run.on_decision = [&](const Snapshot& snap, const agents::Decision& dec,
                            const agents::Trajectory&, const Image&) {
        const long k = decision++;
        if (k < o.skip_decisions || (k - o.skip_decisions) % o.stride != 0) return;
        if (taken >= o.max_per_episode || index >= o.samples) return;
        if (summary.action_counts[agents::format_action(dec.action)] >= per_action_cap) return;
        DatasetFrame frame = render(snap, scenario);
        std::vector<VisiblePerson> visible;
        if (frame.person_pixels) {
          visible = visible_from_pixel_counts(snap, *frame.person_pixels, o.visibility);
          used_ids = true;
        } else {
          visible = visible_by_geometry(snap, scenario, o.visibility);
          used_geometry = true;
        }
        const SceneFacts facts = scene_facts(snap, scenario, visible, o.annotator);
        const Dialog dialog = annotate(facts, dec.action, mix64(wording_base + index), o.annotator);
        const std::string id = sample_id(index);
        const std::string image = "images/" + id + ".png";
        model::train::write_png((fs::path(o.out_dir) / image).string(), frame.rgb);

        Json entry = {{"id", id}, {"image", image}, {"conversations", conversations(dialog)}};
        if (is_test) {
          test.push_back(entry);
          for (int q = 0; q < 5; ++q) {
            Json line = {{"question_id", id + "_q" + std::to_string(q + 1)},
                         {"image", image},
                         {"text", dialog.turns[q].question}};
            eval_lines += line.dump() + "\n";
          }
          ++summary.test;
        } else {
          sft.push_back(entry);
          Json turns = Json::array();
          for (const DpoTurn& t : dpo_turns(dialog, o.dpo_scope, mix64(dpo_base + index)))
            turns.push_back({{"human", t.human}, {"chosen", t.chosen}, {"rejected", t.rejected}});
          summary.dpo_pairs += static_cast<long>(turns.size());
          if (!turns.empty()) dpo.push_back({{"id", id}, {"image", image}, {"turns", turns}});
          ++summary.train;
        }
        const std::string action = agents::format_action(dec.action);
        summary.action_counts[action] += 1;
        Json visible_ids = Json::array();
        for (const auto& p : facts.people) visible_ids.push_back(p.id);
        Json meta = {{"id", id},
                     {"image", image},
                     {"split", is_test ? "test" : "train"},
                     {"scenario", scenario.name},
                     {"scenario_file", slot.spec->scenario_file},
                     {"variation", slot.spec->variation},
                     {"episode_seed", episode_seed},
                     {"t", snap.t},
                     {"robot", {snap.robot.pose.x, snap.robot.pose.y, snap.robot.pose.theta}},
                     {"teacher", summary.teacher},
                     {"action", action},
                     {"maneuver", agents::to_string(dec.action.maneuver)},
                     {"speed", agents::to_string(dec.action.speed)},
                     {"visible", visible_ids},
                     {"visibility", frame.person_pixels ? "id-image" : "geometry"}};
        sample_lines += meta.dump() + "\n";
        ++index;
        ++taken;
        if (progress) progress(index);
      };
      Episode episode(scenario, run);
      while (!episode.done() && taken < o.max_per_episode && index < o.samples) episode.step();
      ++summary.episodes;
    }
    if (index == before_round && round > 0) break;  // the suite yields no frames at all
  }
  if (index < o.samples)
    throw std::invalid_argument("the suite gave only " + std::to_string(index) + " of " +
                                std::to_string(o.samples) + " frames");

  summary.visibility_source = used_ids && used_geometry ? "mixed" : (used_ids ? "id-image" : "geometry");
  const fs::path dir(o.out_dir);
  write_file_atomic((dir / "sft.json").string(), sft.dump(2) + "\n");
  write_file_atomic((dir / "test.json").string(), test.dump(2) + "\n");
  write_file_atomic((dir / "dpo.json").string(), dpo.dump(2) + "\n");
  write_file_atomic((dir / "eval.jsonl").string(), eval_lines);
  write_file_atomic((dir / "samples.jsonl").string(), sample_lines);
  Json counts = Json::object();
  for (const auto& [action, n] : summary.action_counts) counts[action] = n;
  Json questions = Json::array();
  for (int q = 0; q < 5; ++q) questions.push_back({{"category", kCategories[q]}, {"text", kQuestions[q]}});
  Json manifest = {{"format", "socnav/dataset@1"},
                   {"suite", suite.name},
                   {"suite_file", suite.source_file},
                   {"seed", o.seed},
                   {"samples", o.samples},
                   {"split", o.split},
                   {"train", summary.train},
                   {"test", summary.test},
                   {"episodes", summary.episodes},
                   {"dpo_pairs", summary.dpo_pairs},
                   {"dpo_scope", o.dpo_scope == DpoScope::kAll ? "all" : "action"},
                   {"teacher", summary.teacher},
                   {"visibility", summary.visibility_source},
                   {"stride", o.stride},
                   {"max_per_episode", o.max_per_episode},
                   {"max_action_share", o.max_action_share},
                   {"questions", questions},
                   {"action_counts", counts},
                   {"socnav_version", socnav_version()}};
  write_file_atomic((dir / "dataset.json").string(), manifest.dump(2) + "\n");
  return summary;
}

}  // namespace socnav::sim::dataset
