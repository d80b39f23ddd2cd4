// The OpenAI-compatible API policy. See openai_policy.h.
#include "agents/policies/openai_policy.h"

#include <cstdlib>
#include <stdexcept>

#include "agents/planning/route_words.h"
#include "model/http_client.h"

namespace socnav::agents {
namespace {

constexpr const char* kActionQuestion = "What should the robot do?";

class OpenAiPolicy : public Policy {
 public:
  OpenAiPolicy(model::ChatClientOptions options, std::string question,
               std::vector<std::string> observation)
      : client_(std::move(options)),
        question_(std::move(question)),
        observation_(std::move(observation)) {}

  std::string name() const override { return "openai-compatible"; }
  bool needs_image() const override { return true; }

  Decision decide(const Observation& obs) override {
    Decision d;
    d.action = {Maneuver::kStop, Speed::kNone, ""};
    if (!obs.image || obs.image->empty()) {
      d.status = "no_image: the episode gave the policy no frame";
      return d;
    }
    model::ChatReply reply = client_.ask(*obs.image, prompt(obs));
    d.timings_ms["api_ms"] = reply.ms;
    d.timings_ms["attempts"] = reply.attempts;
    if (!reply.ok) {
      d.status = "api_error: " + reply.status;
      return d;
    }
    d.text = reply.text;
    ParseResult parsed = parse_action(reply.text);
    if (!parsed.ok) {
      d.status = "unparsed: " + parsed.status;
      return d;
    }
    d.action = parsed.action;
    return d;
  }

 private:
  // A served model trained with observation sentences (its config's socnav_prompt_observation)
  // must be asked with them, as the esocialnav policy asks in process.
  std::string prompt(const Observation& obs) {
    if (observation_.empty()) return question_;
    if (!route_) route_ = std::make_unique<RouteField>(
                     robot_route_field(obs.scenario, obs.snapshot.robot.radius));
    return observation_text(observation_, *route_, obs.snapshot, obs.scenario) + "\n" + question_;
  }

  model::ChatClient client_;
  std::string question_;
  std::vector<std::string> observation_;
  std::unique_ptr<RouteField> route_;  // built at the first decision (the scenario's map)
};

}  // namespace

std::unique_ptr<Policy> make_openai_policy(const scenarios::PolicySpec& spec,
                                           const PolicyOptions& options) {
  const auto& p = spec.params;
  p.check_keys({"endpoint", "api_model", "question", "timeout_s", "connect_timeout_s", "retries",
                "backoff_s", "max_tokens", "temperature", "observation"});
  model::ChatClientOptions o;
  o.endpoint = !options.model.endpoint.empty() ? options.model.endpoint : p.string("endpoint", "");
  if (o.endpoint.empty())
    throw std::invalid_argument(
        "policy openai-compatible needs an endpoint: --endpoint URL (or policy.endpoint in the "
        "scenario), e.g. http://127.0.0.1:8080 for `socnav serve`");
  o.model = !options.model.api_model.empty() ? options.model.api_model : p.string("api_model", o.model);
  o.timeout_s = p.number("timeout_s", o.timeout_s, 0.001, 3600);
  o.connect_timeout_s = p.number("connect_timeout_s", o.connect_timeout_s, 0.001, 600);
  o.retries = static_cast<int>(p.integer("retries", o.retries, 0, 20));
  o.backoff_s = p.number("backoff_s", o.backoff_s, 0, 600);
  o.max_tokens = static_cast<int>(p.integer("max_tokens", o.max_tokens, 1, 4096));
  o.temperature = p.number("temperature", o.temperature, 0, 2);
  if (const char* key = std::getenv("SOCNAV_API_KEY")) o.api_key = key;
  std::string question = p.string("question", kActionQuestion);
  return std::make_unique<OpenAiPolicy>(o, question, observation_key(p).value_or(
                                                          std::vector<std::string>{}));
}

}  // namespace socnav::agents
