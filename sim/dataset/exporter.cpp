#include "sim/dataset/exporter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "agents/planning/route_words.h"
#include "agents/policies/policy.h"
#include "model/train/png_image.h"
#include "common/input_error.h"
#include "common/outside_file.h"
#include "common/rng.h"
#include "sim/episode.h"
#include "sim/dataset/facts.h"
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

// The text that opens a sample's first question: the image tag, then the observation sentences.
std::string question_prefix(const std::string& observation) {
  return "<image>\n" + (observation.empty() ? std::string() : observation + "\n");
}

Json conversations(const Dialog& d, const std::string& observation) {
  Json conv = Json::array();
  for (int q = 0; q < 5; ++q) {
    conv.push_back({{"from", "human"},
                    {"value", (q == 0 ? question_prefix(observation) : std::string()) + d.turns[q].question}});
    conv.push_back({{"from", "gpt"}, {"value", d.turns[q].answer}});
  }
  return conv;
}

// An earlier export's file, read as an outside file (regular files only, size-capped: a FIFO
// or a folder in its place is an error, not a hang).
std::string read_text(const fs::path& p) {
  try {
    return read_outside_file(p.string());
  } catch (const InputError& e) {
    throw std::invalid_argument(std::string("--append: cannot read the earlier export: ") + e.what());
  }
}

Json read_json(const fs::path& p) {
  Json j = Json::parse(read_text(p), nullptr, false);
  if (j.is_discarded()) throw std::invalid_argument("--append: " + p.string() + " is not valid JSON");
  return j;
}

// The files of the export being appended to (DAgger's aggregated data). Its frames must be
// labelled by the same teacher and carry the same observation, or the data would mix prompts.
Json read_earlier_export(const ExportOptions& o, const std::string& teacher, Json& sft, Json& test,
                         Json& dpo, std::string& eval_lines, std::string& sample_lines) {
  const fs::path dir(o.out_dir);
  if (!fs::exists(dir / "dataset.json"))
    throw std::invalid_argument("--append: " + o.out_dir + " holds no earlier dataset (dataset.json)");
  Json manifest = read_json(dir / "dataset.json");
  if (manifest.value("teacher", "") != teacher)
    throw std::invalid_argument("--append: the earlier dataset's teacher is '" + manifest.value("teacher", "") +
                                "', not '" + teacher + "'");
  if (manifest.value("observation", Json::array()) != Json(o.observation))
    throw std::invalid_argument("--append: the earlier dataset's observation is " +
                                manifest.value("observation", Json::array()).dump() + ", not " +
                                Json(o.observation).dump());
  sft = read_json(dir / "sft.json");
  test = read_json(dir / "test.json");
  dpo = read_json(dir / "dpo.json");
  if (!sft.is_array() || !test.is_array() || !dpo.is_array())
    throw std::invalid_argument("--append: " + o.out_dir + " has malformed sft/test/dpo files");
  eval_lines = read_text(dir / "eval.jsonl");
  sample_lines = read_text(dir / "samples.jsonl");
  return manifest;
}

// The earlier manifest with the new totals and this export listed under "appended".
Json appended_manifest(const Json& earlier, const Json& now) {
  Json m = earlier;
  for (const char* key : {"train", "test", "action_counts", "decision_action_counts"})
    m[key] = now.at(key);
  m["samples"] = now.at("train").get<long>() + now.at("test").get<long>();
  m["episodes"] = earlier.value("episodes", 0L) + now.at("episodes").get<long>();
  m["dpo_pairs"] = earlier.value("dpo_pairs", 0L) + now.at("dpo_pairs").get<long>();
  Json round = {{"seed", now.at("seed")}, {"samples", now.at("samples")}, {"driver", now.at("driver")},
                {"suite", now.at("suite")}, {"episodes", now.at("episodes")}};
  if (!m.contains("appended")) m["appended"] = Json::array();
  m["appended"].push_back(round);
  return m;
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
  agents::check_observation_kinds(o.observation);
  const std::vector<EpisodeSlot> slots = unique_slots(suite);
  if (slots.empty()) throw std::invalid_argument("the suite has no episodes");

  ExportSummary summary;
  summary.teacher = o.teacher.empty() ? default_teacher() : o.teacher;
  summary.driver = o.driver.empty() ? summary.teacher : o.driver;
  const bool dagger = summary.driver != summary.teacher;
  Json sft = Json::array(), test = Json::array(), dpo = Json::array();
  std::string eval_lines, sample_lines;
  Json earlier;  // the earlier export's manifest when appending
  if (o.append) {
    earlier = read_earlier_export(o, summary.teacher, sft, test, dpo, eval_lines, sample_lines);
    summary.train = static_cast<long>(sft.size());
    summary.test = static_cast<long>(test.size());
    const Json counts = earlier.value("action_counts", Json::object());
    for (const auto& [action, n] : counts.items()) summary.action_counts[action] = n.get<long>();
    const Json offered = earlier.value("decision_action_counts", Json::object());
    for (const auto& [action, n] : offered.items())
      summary.decision_action_counts[action] = n.get<long>();
  } else {
    prepare_out_dir(o.out_dir);
  }
  bool used_ids = false, used_geometry = false;
  const long first = summary.train + summary.test;  // id of this export's first sample
  const long end = first + o.samples;
  long index = first;  // next sample id
  std::map<std::string, long> taken_per_action;  // this export's frames, for the share cap
  const long per_action_cap = std::max(
      1L, static_cast<long>(std::floor(o.max_action_share * static_cast<double>(o.samples) + 1e-9)));
  const std::uint64_t wording_base = derive_seed(o.seed, "dataset/wording");
  const std::uint64_t dpo_base = derive_seed(o.seed, "dataset/dpo");

  for (int round = 0; round < o.max_rounds && index < end; ++round) {
    const long before_round = index;
    for (const EpisodeSlot& slot : slots) {
      if (index >= end) break;
      // Whole episodes go to one split (frames of one episode are alike); an episode is a test
      // episode while the test share is below its target. Appended frames only train.
      const bool is_test = !o.append && static_cast<double>(summary.test) <
                           (1.0 - o.split) * static_cast<double>(summary.train + summary.test) - 1e-9;
      const std::uint64_t episode_seed =
          derive_seed(o.seed, "dataset/episode/" + slot.key + "/" + std::to_string(round));
      scenarios::Scenario scenario = scenarios::materialise(*slot.spec);
      RunOptions run;
      run.policy = summary.driver;
      run.seed = episode_seed;
      run.model.model_dir = o.driver_model;
      run.render_frame = o.driver_frames;
      // Under DAgger the teacher only labels: asked about the state the driver reached.
      std::unique_ptr<agents::Policy> teacher;
      if (dagger)
        teacher = agents::make_policy(
            summary.teacher,
            scenario.policy.name == summary.teacher ? scenario.policy : scenarios::PolicySpec{summary.teacher, {}, {}},
            scenario, agents::PolicyOptions{});
      long decision = 0, taken = 0;
      std::optional<agents::RouteField> route;  // built at the first frame that needs words
      run.on_decision = [&](const Snapshot& snap, const agents::Decision& driven,
                            const agents::Trajectory&, const Image&) {
        const long k = decision++;
        if (k < o.skip_decisions || (k - o.skip_decisions) % o.stride != 0) return;
        if (taken >= o.max_per_episode || index >= end) return;
        const agents::Decision dec = teacher ? teacher->decide({snap, scenario, nullptr}) : driven;
        const std::string action = agents::format_action(dec.action);
        summary.decision_action_counts[action] += 1;
        if (taken_per_action[action] >= per_action_cap) return;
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
        std::string observation;
        if (!o.observation.empty()) {
          if (!route) route.emplace(agents::robot_route_field(scenario, snap.robot.radius));
          observation = agents::observation_text(o.observation, *route, snap, scenario);
        }
        const std::string id = sample_id(index);
        const std::string image = "images/" + id + ".png";
        model::train::write_png((fs::path(o.out_dir) / image).string(), frame.rgb);

        Json entry = {{"id", id}, {"image", image}, {"conversations", conversations(dialog, observation)}};
        if (!observation.empty()) entry["observation"] = observation;
        if (is_test) {
          test.push_back(entry);
          for (int q = 0; q < 5; ++q) {
            Json line = {{"question_id", id + "_q" + std::to_string(q + 1)},
                         {"image", image},
                         {"text", (observation.empty() ? "" : observation + "\n") + dialog.turns[q].question}};
            eval_lines += line.dump() + "\n";
          }
          ++summary.test;
        } else {
          sft.push_back(entry);
          Json turns = Json::array();
          for (DpoTurn& t : dpo_turns(dialog, o.dpo_scope, mix64(dpo_base + index))) {
            // Each pair is asked on its own with the image, so it carries the observation too.
            const std::string tag = "<image>\n";
            if (t.human.rfind(tag, 0) == 0) t.human = t.human.substr(tag.size());
            t.human = question_prefix(observation) + t.human;
            turns.push_back({{"human", t.human}, {"chosen", t.chosen}, {"rejected", t.rejected}});
          }
          summary.dpo_pairs += static_cast<long>(turns.size());
          if (!turns.empty()) dpo.push_back({{"id", id}, {"image", image}, {"turns", turns}});
          ++summary.train;
        }
        summary.action_counts[action] += 1;
        taken_per_action[action] += 1;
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
                     {"driver", summary.driver},
                     {"driver_action", agents::format_action(driven.action)},
                     {"action", action},
                     {"maneuver", agents::to_string(dec.action.maneuver)},
                     {"speed", agents::to_string(dec.action.speed)},
                     {"visible", visible_ids},
                     {"facts", frame_facts(facts)},
                     {"observation", observation},
                     {"visibility", frame.person_pixels ? "id-image" : "geometry"}};
        sample_lines += meta.dump() + "\n";
        ++index;
        ++taken;
        if (progress) progress(index - first);
      };
      Episode episode(scenario, run);
      while (!episode.done() && taken < o.max_per_episode && index < end) episode.step();
      ++summary.episodes;
    }
    if (index == before_round && round > 0) break;  // the suite yields no frames at all
  }
  if (index < end)
    throw std::invalid_argument("the suite gave only " + std::to_string(index - first) + " of " +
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
  Json decision_counts = Json::object();
  for (const auto& [action, n] : summary.decision_action_counts) decision_counts[action] = n;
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
                   {"driver", summary.driver},
                   {"visibility", summary.visibility_source},
                   {"stride", o.stride},
                   {"max_per_episode", o.max_per_episode},
                   {"max_action_share", o.max_action_share},
                   {"observation", o.observation},
                   {"fact_names", fact_names()},
                   {"questions", questions},
                   {"action_counts", counts},
                   {"decision_action_counts", decision_counts},
                   {"socnav_version", socnav_version()}};
  if (o.append) manifest = appended_manifest(earlier, manifest);
  write_file_atomic((dir / "dataset.json").string(), manifest.dump(2) + "\n");
  return summary;
}

}  // namespace socnav::sim::dataset
