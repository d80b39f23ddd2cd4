#pragma once
// `--policy openai-compatible`: the zero-shot API baseline of the paper's GPT-4o / Claude rows.
// Each decision sends the egocentric frame (base64 PNG) and the action question to any
// OpenAI-compatible chat-completions server (socnav serve, llama.cpp server, vLLM, Ollama, a
// hosted API) and parses the answer with the action language. The policy renders nothing
// itself (needs_image() is true: the episode hands it the frame). Timeouts and retries are the
// client's (model/http_client.h); when the call still fails, or the answer cannot be parsed,
// the robot stops and Decision::status says why ("api_error: timeout: ...", "unparsed: ...").
// Decision::text is the answer; timings_ms has api_ms and attempts (diagnostic only).
//
// Policy block keys (scenario YAML, `policy: {name: openai-compatible, ...}`); the command
// line's --endpoint / --api-model win over the YAML:
//   endpoint: URL       (required somewhere) e.g. http://127.0.0.1:8080 or https://host/v1
//   api_model: NAME     the request's "model" (default "esocialnav")
//   question: TEXT      default "What should the robot do?"
//   timeout_s: 60  connect_timeout_s: 5  retries: 2  backoff_s: 0.5
//   max_tokens: 128  temperature: 0
// The API key, if the server wants one, comes from the SOCNAV_API_KEY environment variable.
#include <memory>

#include "agents/policies/policy.h"

namespace socnav::agents {

std::unique_ptr<Policy> make_openai_policy(const scenarios::PolicySpec& spec,
                                           const PolicyOptions& options);

}  // namespace socnav::agents
