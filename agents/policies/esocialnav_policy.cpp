#include "agents/policies/esocialnav_policy.h"

#include <chrono>
#include <filesystem>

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
                  "top_p", "threads", "task_prompt", "observation"});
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
    std::string dir = options.model.model_dir;
    if (dir.empty() && p.has("model")) {
      // A relative `model:` is relative to the scenario file that names it.
      const scenarios::Value& m = *p.find("model");
      std::filesystem::path path(m.as_string());
      if (path.is_relative() && !m.where.file.empty())
        path = std::filesystem::path(m.where.file).parent_path() / path;
      dir = path.string();
    }
    if (dir.empty()) dir = model::default_model_dir();
    try {
      model_ = model::EsocialnavModel::load(dir, load);
    } catch (const InputError& e) {
      throw InputError(e.where(), e.message() +
                                      " (esocialnav policy: pass --model DIR, or train the "
                                      "embedded model into model/weights/esocialnav-tiny/; "
                                      "see docs/model.md)");
    }
    try {
      check_observation_kinds(model_->prompt_observation());
    } catch (const std::invalid_argument& e) {
      throw InputError({dir + "/config.json", 0, 0},
                       std::string("socnav_prompt_observation: ") + e.what());
    }
    // `observation: [kinds]` replaces the checkpoint's sentences (an ablation: what the model
    // does when told something else; [] is the image-only prompt).
    observation_ = observation_key(p).value_or(model_->prompt_observation());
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
    model::AskTimings t;
    std::vector<std::string> answers = model_->ask_dialog(*obs.image, prompt(obs), gen, &t);
    d.text = action_turn_ < answers.size() ? answers[action_turn_] : std::string();
    d.timings_ms = {{"image_ms", t.image_ms},           {"prefill_ms", t.prefill_ms},
                    {"decode_ms", t.decode_ms},         {"total_ms", t.total_ms},
                    {"prompt_tokens", t.prompt_tokens}, {"generated_tokens", t.generated_tokens}};
    if (action_turn_ >= answers.size()) {
      d.status = "model: " + t.status + " before the action question";
      return d;
    }
    ParseResult parsed = parse_action(d.text);
    if (!parsed.ok) {
      d.status = "unparseable answer (" + parsed.status + "); stopping";
      return d;
    }
    d.action = parsed.action;
    if (t.status == "deadline") d.status = "deadline: answer cut short";
    return d;
  }

 private:
  // The questions of this decision: a model trained with observation sentences gets them
  // before its first question, exactly as the dataset wrote them.
  std::vector<std::string> prompt(const Observation& obs) {
    const std::vector<std::string>& kinds = observation_;
    if (kinds.empty()) return questions_;
    if (!route_) route_ = std::make_unique<RouteField>(
                     robot_route_field(obs.scenario, obs.snapshot.robot.radius));
    std::vector<std::string> q = questions_;
    q.front() = observation_text(kinds, *route_, obs.snapshot, obs.scenario) + "\n" + q.front();
    return q;
  }

  std::unique_ptr<model::EsocialnavModel> model_;
  std::unique_ptr<RouteField> route_;  // built at the first decision (the scenario's map)
  std::vector<std::string> observation_;  // the kinds of sentence each prompt opens with
  std::vector<std::string> questions_;
  size_t action_turn_ = 0;
  model::GenerationOptions generation_;
  std::uint64_t seed_ = 0;
  std::uint64_t decisions_ = 0;
  double budget_s_ = 0;
};

}  // namespace

std::unique_ptr<Policy> make_esocialnav_policy(const scenarios::PolicySpec& spec,
                                               const PolicyOptions& options) {
  return std::make_unique<EsocialnavPolicy>(spec, options);
}

namespace {
// Links the factory into the registry in every program that links agents_model (policy.h).
[[maybe_unused]] const bool kRegistered = (set_model_policy_maker(&make_esocialnav_policy), true);
}  // namespace

}  // namespace socnav::agents
