#pragma once
// Autoregressive generation with a KV cache: prefill the prompt once, then one token per step.
// Greedy by default (the paper's evaluation setting); temperature / top-p sampling draws from
// socnav's own seeded RNG (same seed, same text). A deadline bounds the wall time: when it
// passes, the tokens so far are returned with status kDeadline (best-so-far, never an
// exception). Batched prompts are left-padded and masked, so each row decodes exactly as it
// would alone. The options and results are torch-free (used by model/esocialnav.h).
#include <chrono>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace at {
class Tensor;
}

namespace socnav::model {

struct GenerationOptions {
  int max_new_tokens = 128;
  double temperature = 0;  // <= 0: greedy (argmax)
  double top_p = 1;        // nucleus sampling when temperature > 0
  std::uint64_t seed = 0;  // sampling only
  // Wall-clock budget; time_point::max() = none.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  std::vector<int> stop_token_ids;  // empty: the model's eos
};

enum class GenerationStatus {
  kEos,          // a stop token was produced (not included in the tokens)
  kMaxTokens,    // max_new_tokens reached
  kDeadline,     // the deadline passed; tokens are the best so far
  kContextFull,  // the model's maximum context length was reached
};
const char* to_string(GenerationStatus status);

struct GenerationResult {
  std::vector<int> tokens;  // generated ids, stop token excluded
  GenerationStatus status = GenerationStatus::kMaxTokens;
};

// Where the time went (wall clock, diagnostic only).
struct GenerationStats {
  int prompt_tokens = 0;     // per row, padding included
  int generated_tokens = 0;  // decode steps run (max over rows)
  double prefill_ms = 0;     // prompt forward + first token
  double decode_ms = 0;      // all later steps
  double per_token_ms() const {
    return generated_tokens > 1 ? decode_ms / (generated_tokens - 1) : 0;
  }
};

class LanguageModel;
class KvCache;

// Generates from prompt embeddings (B, T, C) (text and image tokens already embedded), appended
// after whatever `cache` already holds (a prefix: system prompt, earlier turns). prompt_valid
// (B, T) bool marks real tokens of left-padded rows (undefined: all real). On return the cache
// holds the prompt and every generated token that was fed back (all but the last one produced).
// `eos_id` is the default stop token. Runs under inference mode.
std::vector<GenerationResult> generate(const LanguageModel& lm, const at::Tensor& prompt_embeds,
                                       const at::Tensor& prompt_valid, KvCache& cache,
                                       const GenerationOptions& options, int eos_id,
                                       GenerationStats* stats = nullptr);

// Picks the next token from logits (V) float: argmax, or a seeded temperature / top-p draw with
// `uniform` in [0, 1). Exposed for tests.
int pick_token(const at::Tensor& logits, double temperature, double top_p, double uniform);

}  // namespace socnav::model
