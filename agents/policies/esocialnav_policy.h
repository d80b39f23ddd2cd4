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
#include <memory>

#include "agents/policies/policy.h"

namespace socnav::agents {

std::unique_ptr<Policy> make_esocialnav_policy(const scenarios::PolicySpec& spec,
                                               const PolicyOptions& options);

}  // namespace socnav::agents
