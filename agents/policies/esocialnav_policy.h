#pragma once
// `--policy esocialnav`: the E-SocialNav vision-language model drives the robot. Each decision
// shows the model the egocentric frame, asks "What should the robot do?" (or the five-question
// dialog, whose fourth answer is the action), parses the answer with the action language and
// hands the Action to the planner. An answer the action language cannot parse makes the robot
// stop, with the reason in Decision::status. Decision::text is the answer; timings_ms carries
// image_ms, prefill_ms, decode_ms, total_ms, prompt_tokens and generated_tokens (diagnostic).
//
// Policy block keys (scenario YAML, `policy: {name: esocialnav, ...}`):
//   model: DIR            checkpoint folder, relative to the scenario file (--model on the
//                         command line wins; default: the embedded model, default_model_dir())
//   dialog: false|true|[questions...]  true = the five SNEI questions in order
//   question: TEXT        the action question (default "What should the robot do?")
//   max_new_tokens: 128   budget_s: 0 (no deadline; else a wall-clock budget per decision)
//   temperature: 0        top_p: 1   (sampling is seeded from the episode seed)
//   threads: 1            task_prompt: false (prepend the paper's task system prompt)
//   observation: [kinds]  replaces the checkpoint's observation sentences (docs/model.md)
//   ensemble: [DIR, ...]  several checkpoints answer each decision and their actions vote
//                         (vote_on_actions); each member gets its own checkpoint's sentences.
//                         Timings are the members' sums. Not with --model.
#include <memory>
#include <optional>
#include <vector>

#include "agents/action.h"

#include "agents/policies/policy.h"

namespace socnav::agents {

// The ensemble's decision: the action of a member whose maneuver most members said; among
// those, one whose maneuver and speed most members said; then the member listed first. Returns
// that member's index (its answer becomes the decision's text), or nothing when no member's
// answer parsed (nullopt entries).
std::optional<size_t> vote_on_actions(const std::vector<std::optional<Action>>& votes);

std::unique_ptr<Policy> make_esocialnav_policy(const scenarios::PolicySpec& spec,
                                               const PolicyOptions& options);

}  // namespace socnav::agents
