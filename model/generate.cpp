#include "model/generate.h"

#include <ATen/ATen.h>
#include <c10/core/InferenceMode.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <stdexcept>

#include "model/kv_cache.h"
#include "model/language_model.h"
#include "common/rng.h"

namespace socnav::model {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

const char* to_string(GenerationStatus status) {
  switch (status) {
    case GenerationStatus::kEos:
      return "eos";
    case GenerationStatus::kMaxTokens:
      return "max_tokens";
    case GenerationStatus::kDeadline:
      return "deadline";
    case GenerationStatus::kContextFull:
      return "context_full";
  }
  return "?";
}

int pick_token(const at::Tensor& logits, double temperature, double top_p, double uniform) {
  if (temperature <= 0) return static_cast<int>(logits.argmax().item<int64_t>());
  at::Tensor l = logits.to(at::kDouble).contiguous();
  const double* p = l.data_ptr<double>();
  const int64_t n = l.numel();
  const double top = *std::max_element(p, p + n);
  std::vector<double> prob(n);
  double total = 0;
  for (int64_t i = 0; i < n; ++i) total += prob[i] = std::exp((p[i] - top) / temperature);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  // Most probable first; ties by id so the order never depends on the sort implementation.
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return prob[a] != prob[b] ? prob[a] > prob[b] : a < b; });
  // Nucleus: the smallest prefix whose mass reaches top_p (at least one token).
  size_t keep = 0;
  double mass = 0;
  while (keep < order.size() && (keep == 0 || mass < top_p * total)) mass += prob[order[keep++]];
  double target = uniform * mass, acc = 0;
  for (size_t i = 0; i < keep; ++i) {
    acc += prob[order[i]];
    if (target < acc) return order[i];
  }
  return order[keep - 1];
}

std::vector<GenerationResult> generate(const LanguageModel& lm, const at::Tensor& embeds,
                                       const at::Tensor& prompt_valid, KvCache& cache,
                                       const GenerationOptions& options, int eos_id,
                                       GenerationStats* stats) {
  c10::InferenceMode inference;
  const auto t0 = std::chrono::steady_clock::now();
  if (embeds.dim() != 3 || embeds.size(1) == 0 || cache.batch() != embeds.size(0))
    throw std::invalid_argument(
        "generate: prompt embeddings must be (B, T > 0, C) with a cache of B rows");
  const int64_t b = embeds.size(0), t = embeds.size(1), past = cache.length();
  const auto long_opts = at::TensorOptions().dtype(at::kLong);
  const auto bool_opts = at::TensorOptions().dtype(at::kBool);

  // Positions continue each row's sequence; padding takes the position of the next real token
  // (it is masked anyway), as HF's cumsum rule does.
  at::Tensor start = cache.next_positions().view({b, 1});
  at::Tensor positions = prompt_valid.defined()
                             ? start + (prompt_valid.to(at::kLong).cumsum(1) - 1).clamp_min(0)
                             : start + at::arange(t, long_opts).view({1, t});
  at::Tensor key_valid;
  if (cache.key_valid().defined() || prompt_valid.defined()) {
    at::Tensor before =
        cache.key_valid().defined() ? cache.key_valid() : at::ones({b, past}, bool_opts);
    key_valid = at::cat(
        {before, prompt_valid.defined() ? prompt_valid.to(at::kBool) : at::ones({b, t}, bool_opts)},
        1);
  }
  at::Tensor hidden = lm.forward(embeds, positions, key_valid, &cache);
  cache.set_key_valid(key_valid);
  at::Tensor next_pos =
      cache.next_positions() +
      (prompt_valid.defined() ? prompt_valid.to(at::kLong).sum(1) : at::full({b}, t, long_opts));
  cache.next_positions() = next_pos;
  at::Tensor logits = lm.logits(hidden.select(1, t - 1)).to(at::kFloat);  // (B, V)

  std::set<int> stops(options.stop_token_ids.begin(), options.stop_token_ids.end());
  if (stops.empty() && eos_id >= 0) stops.insert(eos_id);
  std::vector<GenerationResult> results(b);
  std::vector<bool> done(b, false);
  std::vector<Rng> rngs;
  for (int64_t i = 0; i < b; ++i)
    rngs.emplace_back(derive_seed(options.seed, "generate/row" + std::to_string(i)));
  if (options.max_new_tokens <= 0) std::fill(done.begin(), done.end(), true);

  double prefill_ms = 0;
  auto first_token_at = std::chrono::steady_clock::now();
  int steps = 0;
  std::vector<int64_t> fed(b, 0);
  while (true) {
    // Choose one token per unfinished row.
    for (int64_t i = 0; i < b; ++i) {
      if (done[i]) continue;
      const double u = options.temperature > 0 ? rngs[i].uniform() : 0.0;
      const int token = pick_token(logits[i], options.temperature, options.top_p, u);
      if (stops.count(token)) {
        results[i].status = GenerationStatus::kEos;
        done[i] = true;
        continue;
      }
      results[i].tokens.push_back(token);
      fed[i] = token;
      if (static_cast<int>(results[i].tokens.size()) >= options.max_new_tokens) {
        results[i].status = GenerationStatus::kMaxTokens;
        done[i] = true;
      }
    }
    ++steps;
    if (steps == 1) {
      prefill_ms = ms_since(t0);
      first_token_at = std::chrono::steady_clock::now();
    }
    if (std::all_of(done.begin(), done.end(), [](bool d) { return d; })) break;
    if (std::chrono::steady_clock::now() >= options.deadline) {
      for (int64_t i = 0; i < b; ++i)
        if (!done[i]) results[i].status = GenerationStatus::kDeadline;
      break;
    }
    if (next_pos.max().item<int64_t>() >= lm.config().max_position_embeddings) {
      for (int64_t i = 0; i < b; ++i)
        if (!done[i]) results[i].status = GenerationStatus::kContextFull;
      break;
    }
    // Feed the new tokens back. Finished rows feed a dummy key marked invalid and keep their
    // position, so the cache stays a correct prefix for every row.
    std::vector<bool> active(b);
    for (int64_t i = 0; i < b; ++i) active[i] = !done[i];
    const bool all_active = std::all_of(active.begin(), active.end(), [](bool a) { return a; });
    at::Tensor ids = at::from_blob(fed.data(), {b, 1}, long_opts).clone();
    at::Tensor step_valid;
    if (!all_active) {
      std::vector<std::uint8_t> flags(active.begin(), active.end());
      step_valid =
          at::from_blob(flags.data(), {b, 1}, at::TensorOptions().dtype(at::kByte)).to(at::kBool);
    }
    if (key_valid.defined() || !all_active) {
      at::Tensor before =
          key_valid.defined() ? key_valid : at::ones({b, cache.length()}, bool_opts);
      key_valid =
          at::cat({before, step_valid.defined() ? step_valid : at::ones({b, 1}, bool_opts)}, 1);
    }
    hidden = lm.forward(lm.embed(ids), next_pos.view({b, 1}), key_valid, &cache);
    cache.set_key_valid(key_valid);
    next_pos = step_valid.defined() ? next_pos + step_valid.view({b}).to(at::kLong) : next_pos + 1;
    cache.next_positions() = next_pos;
    logits = lm.logits(hidden.select(1, 0)).to(at::kFloat);
  }
  if (stats) {
    stats->prompt_tokens = static_cast<int>(t);
    stats->generated_tokens = steps;
    stats->prefill_ms = prefill_ms;
    stats->decode_ms = ms_since(first_token_at);
  }
  return results;
}

}  // namespace socnav::model
