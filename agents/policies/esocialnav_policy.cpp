#include "agents/policies/esocialnav_policy.h"

#include <chrono>
#include <filesystem>
#include <optional>

#include "agents/planning/route_words.h"
#include "model/esocialnav.h"
#include "common/input_error.h"
#include "common/rng.h"

namespace socnav::agents {
namespace {

constexpr const char* kActionQuestion = "What should the robot do?";
// The five SNEI question kinds in dialog order, worded as our dataset asks them
// (sim/dataset/annotator.h kQuestions; agents may not depend on sim, so they are repeated here).
const std::vector<std::string> kFiveQuestions = {
    "What do you perceive from the image?",
    "What do you predict these humans will do next?",
    "How do these humans affect the robot's path?",
    kActionQuestion,
    "Why should the robot take this action?",
};

class EsocialnavPolicy : public Policy {
 public:
  EsocialnavPolicy(const scenarios::PolicySpec& spec, const PolicyOptions& options) {
    const auto& p = spec.params;
    p.check_keys({"model", "dialog", "question", "max_new_tokens", "budget_s", "temperature",
                  "top_p", "threads", "task_prompt", "observation", "ensemble"});
    std::string question = p.string("question", kActionQuestion);
    questions_ = {question};
    if (const auto* dialog = p.find("dialog")) {
      if (dialog->is_list()) {
        questions_.clear();
        for (const auto& q : dialog->list) questions_.push_back(q.as_string());
        if (questions_.empty()) dialog->fail("expected at least one question");
      } else if (dialog->as_bool()) {
        questions_ = kFiveQuestions;
      }
    }
    action_turn_ = questions_.size() - 1;
    for (size_t i = 0; i < questions_.size(); ++i)
      if (questions_[i] == question) action_turn_ = i;
    generation_.max_new_tokens = static_cast<int>(p.integer("max_new_tokens", 128, 1, 4096));
    generation_.temperature = p.number("temperature", 0.0, 0.0, 10.0);
    generation_.top_p = p.number("top_p", 1.0, 0.01, 1.0);
    seed_ = derive_seed(options.seed, "esocialnav");
    budget_s_ = p.number("budget_s", 0.0, 0.0, 3600.0);

    model::EsocialnavLoadOptions load;
    load.threads = static_cast<int>(p.integer("threads", 1, 1, 64));
    load.task_system_prompt = p.boolean("task_prompt", false);
    std::vector<std::string> dirs;
    if (const auto* ensemble = p.find("ensemble")) {
      if (!ensemble->is_list() || ensemble->list.empty())
        ensemble->fail("expected a list of checkpoint folders (the members that vote)");
      for (const auto& m : ensemble->list) dirs.push_back(relative_to_scenario(m));
      if (!options.model.model_dir.empty())
        ensemble->fail("--model and an ensemble: pass one or the other");
    } else {
      std::string dir = options.model.model_dir;
      if (dir.empty() && p.has("model")) dir = relative_to_scenario(*p.find("model"));
      if (dir.empty()) dir = model::default_model_dir();
      dirs.push_back(dir);
    }
    // `observation: [kinds]` replaces the checkpoints' sentences (an ablation: what the model
    // does when told something else; [] is the image-only prompt).
    const auto observation_override = observation_key(p);
    for (const auto& dir : dirs) {
      Member member;
      try {
        member.model = model::EsocialnavModel::load(dir, load);
      } catch (const InputError& e) {
        throw InputError(e.where(), e.message() +
                                        " (esocialnav policy: pass --model DIR, or train the "
                                        "embedded model into model/weights/esocialnav-tiny/; "
                                        "see docs/model.md)");
      }
      try {
        check_observation_kinds(member.model->prompt_observation());
      } catch (const std::invalid_argument& e) {
        throw InputError({dir + "/config.json", 0, 0},
                         std::string("socnav_prompt_observation: ") + e.what());
      }
      member.observation = observation_override.value_or(member.model->prompt_observation());
      members_.push_back(std::move(member));
    }
  }

  std::string name() const override { return "esocialnav"; }
  bool needs_image() const override { return true; }

  Decision decide(const Observation& obs) override {
    Decision d;
    d.action = {Maneuver::kStop, Speed::kNone, ""};
    if (!obs.image || obs.image->empty()) {
      d.status = "no camera frame (the esocialnav policy needs the renderer)";
      d.text = format_action(d.action);
      return d;
    }
    model::GenerationOptions gen = generation_;
    gen.seed = derive_seed(seed_, "decision" + std::to_string(decisions_++));
    if (budget_s_ > 0)
      gen.deadline = std::chrono::steady_clock::now() +
                     std::chrono::microseconds(static_cast<long long>(budget_s_ * 1e6));
    // Each member answers in turn; the parsed actions vote (vote_on_actions). One member is the
    // plain policy.
    model::AskTimings total;
    std::vector<std::string> texts;
    std::vector<std::optional<Action>> votes;
    std::string failure;
    for (auto& member : members_) {
      model::AskTimings t;
      std::vector<std::string> answers =
          member.model->ask_dialog(*obs.image, prompt(member, obs), gen, &t);
      total.image_ms += t.image_ms, total.prefill_ms += t.prefill_ms;
      total.decode_ms += t.decode_ms, total.total_ms += t.total_ms;
      total.prompt_tokens += t.prompt_tokens, total.generated_tokens += t.generated_tokens;
      if (t.status == "deadline") total.status = t.status;
      texts.push_back(action_turn_ < answers.size() ? answers[action_turn_] : std::string());
      votes.emplace_back();
      if (action_turn_ >= answers.size()) {
        failure = "model: " + t.status + " before the action question";
        continue;
      }
      ParseResult parsed = parse_action(texts.back());
      if (parsed.ok) votes.back() = parsed.action;
      else failure = "unparseable answer (" + parsed.status + "); stopping";
    }
    d.timings_ms = {{"image_ms", total.image_ms},       {"prefill_ms", total.prefill_ms},
                    {"decode_ms", total.decode_ms},     {"total_ms", total.total_ms},
                    {"prompt_tokens", total.prompt_tokens},
                    {"generated_tokens", total.generated_tokens}};
    std::optional<size_t> winner = vote_on_actions(votes);
    if (!winner) {
      d.text = texts.front();
      d.status = failure;
      return d;
    }
    d.text = texts[*winner];
    d.action = *votes[*winner];
    if (total.status == "deadline") d.status = "deadline: answer cut short";
    return d;
  }

 private:
  struct Member {
    std::unique_ptr<model::EsocialnavModel> model;
    std::vector<std::string> observation;  // the kinds of sentence its prompts open with
  };

  // A relative path is relative to the scenario file that names it.
  static std::string relative_to_scenario(const scenarios::Value& v) {
    std::filesystem::path path(v.as_string());
    if (path.is_relative() && !v.where.file.empty())
      path = std::filesystem::path(v.where.file).parent_path() / path;
    return path.string();
  }

  // The questions of this decision: a model trained with observation sentences gets them
  // before its first question, exactly as the dataset wrote them.
  std::vector<std::string> prompt(const Member& member, const Observation& obs) {
    const std::vector<std::string>& kinds = member.observation;
    if (kinds.empty()) return questions_;
    if (!route_) route_ = std::make_unique<RouteField>(
                     robot_route_field(obs.scenario, obs.snapshot.robot.radius));
    std::vector<std::string> q = questions_;
    q.front() = observation_text(kinds, *route_, obs.snapshot, obs.scenario) + "\n" + q.front();
    return q;
  }

  std::vector<Member> members_;
  std::unique_ptr<RouteField> route_;  // built at the first decision (the scenario's map)
  std::vector<std::string> questions_;
  size_t action_turn_ = 0;
  model::GenerationOptions generation_;
  std::uint64_t seed_ = 0;
  std::uint64_t decisions_ = 0;
  double budget_s_ = 0;
};

}  // namespace

std::optional<size_t> vote_on_actions(const std::vector<std::optional<Action>>& votes) {
  auto count = [&](auto same) {
    std::vector<int> n(votes.size(), 0);
    for (size_t i = 0; i < votes.size(); ++i)
      for (size_t j = 0; j < votes.size(); ++j)
        if (votes[i] && votes[j] && same(*votes[i], *votes[j])) ++n[i];
    return n;
  };
  std::vector<int> maneuver = count([](const Action& a, const Action& b) {
    return a.maneuver == b.maneuver;
  });
  std::vector<int> action = count([](const Action& a, const Action& b) {
    return a.maneuver == b.maneuver && a.speed == b.speed;
  });
  std::optional<size_t> best;
  for (size_t i = 0; i < votes.size(); ++i) {
    if (!votes[i]) continue;
    if (!best || maneuver[i] > maneuver[*best] ||
        (maneuver[i] == maneuver[*best] && action[i] > action[*best]))
      best = i;
  }
  return best;
}

std::unique_ptr<Policy> make_esocialnav_policy(const scenarios::PolicySpec& spec,
                                               const PolicyOptions& options) {
  return std::make_unique<EsocialnavPolicy>(spec, options);
}

namespace {
// Links the factory into the registry in every program that links agents_model (policy.h).
[[maybe_unused]] const bool kRegistered = (set_model_policy_maker(&make_esocialnav_policy), true);
}  // namespace

}  // namespace socnav::agents
