// The language models (Phi, Llama, StableLM) against a reference forward composed here from the
// parameters by name, cached vs uncached forward and generation, batched (left-padded) vs one at
// a time, stopping rules, the deadline and seeded sampling.
#include "model/language_model.h"

#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <c10/core/InferenceMode.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "model/config.h"
#include "model/generate.h"
#include "model/kv_cache.h"
#include "model/layers.h"

namespace socnav::model {
namespace {

void expect_close(const at::Tensor& a, const at::Tensor& b, double tol) {
  ASSERT_EQ(a.sizes(), b.sizes());
  double diff = (a - b).abs().max().item<double>();
  EXPECT_LE(diff, tol) << "max abs difference " << diff;
}

std::shared_ptr<LanguageModel> tiny_lm(const std::string& preset, uint64_t seed = 1) {
  auto lm = std::make_shared<LanguageModel>(lm_preset(preset));
  init_module(*lm, 0.2, seed);
  return lm;
}

// Reference forward written from the architecture descriptions, reading parameters by HF name.
at::Tensor reference_logits(const LanguageModel& lm, const at::Tensor& ids) {
  const LmConfig& c = lm.config();
  const auto p = lm.named_parameters();
  auto P = [&](const std::string& n) { return p[n]; };
  auto has = [&](const std::string& n) { return p.contains(n); };
  auto lin = [&](const at::Tensor& x, const std::string& n) {
    at::Tensor y = at::matmul(x, P(n + ".weight").t());
    return has(n + ".bias") ? y + P(n + ".bias") : y;
  };
  auto norm = [&](const at::Tensor& x, const std::string& n) {
    if (c.rms_norm()) return x / at::sqrt(x.pow(2).mean(-1, true) + c.norm_eps) * P(n + ".weight");
    at::Tensor mu = x.mean(-1, true), var = (x - mu).pow(2).mean(-1, true);
    return (x - mu) / at::sqrt(var + c.norm_eps) * P(n + ".weight") + P(n + ".bias");
  };
  auto act = [&](const at::Tensor& x) {
    if (c.hidden_act == "silu") return x * at::sigmoid(x);
    return 0.5 * x * (1 + at::tanh(std::sqrt(2 / M_PI) * (x + 0.044715 * x * x * x)));
  };
  const int64_t t = ids.size(1), d = c.head_dim, rot = c.rotary_dim();
  // Rotation of dim pairs (i, i + rot/2) by pos * theta^(-2i/rot).
  at::Tensor pos = at::arange(t, at::kDouble).view({t, 1});
  at::Tensor freq = at::pow(c.rope_theta, -at::arange(0, rot, 2, at::kDouble) / rot).view({1, -1});
  at::Tensor ang = (pos * freq).to(at::kFloat);  // (T, rot/2)
  auto rope = [&](const at::Tensor& x) {         // (1, H, T, D)
    at::Tensor a = x.narrow(-1, 0, rot / 2), b = x.narrow(-1, rot / 2, rot / 2);
    at::Tensor r = at::cat({a * ang.cos() - b * ang.sin(), b * ang.cos() + a * ang.sin()}, -1);
    return rot == d ? r : at::cat({r, x.narrow(-1, rot, d - rot)}, -1);
  };
  at::Tensor x = at::embedding(P("model.embed_tokens.weight"), ids);
  at::Tensor causal = at::ones({t, t}).triu(1).to(at::kBool);
  for (int l = 0; l < c.num_layers; ++l) {
    const std::string L = "model.layers." + std::to_string(l) + ".";
    at::Tensor h = norm(x, L + "input_layernorm");
    auto heads = [&](const at::Tensor& y, int n) { return y.view({1, t, n, d}).transpose(1, 2); };
    at::Tensor q = rope(heads(lin(h, L + "self_attn.q_proj"), c.num_heads));
    at::Tensor k = rope(heads(lin(h, L + "self_attn.k_proj"), c.num_kv_heads));
    at::Tensor v = heads(lin(h, L + "self_attn.v_proj"), c.num_kv_heads);
    k = k.repeat_interleave(c.num_heads / c.num_kv_heads, 1);
    v = v.repeat_interleave(c.num_heads / c.num_kv_heads, 1);
    at::Tensor s = at::matmul(q, k.transpose(-1, -2)) / std::sqrt(static_cast<double>(d));
    s = s.masked_fill(causal, -1e30);
    at::Tensor a = at::matmul(at::softmax(s, -1), v).transpose(1, 2).reshape({1, t, -1});
    a = lin(a, L + (c.arch == LmArch::kPhi ? "self_attn.dense" : "self_attn.o_proj"));
    auto mlp = [&](const at::Tensor& y) {
      if (c.arch == LmArch::kPhi) return lin(act(lin(y, L + "mlp.fc1")), L + "mlp.fc2");
      return lin(act(lin(y, L + "mlp.gate_proj")) * lin(y, L + "mlp.up_proj"), L + "mlp.down_proj");
    };
    if (c.parallel_residual) {
      x = x + a + mlp(h);
    } else {
      x = x + a;
      x = x + mlp(norm(x, L + "post_attention_layernorm"));
    }
  }
  x = norm(x, c.arch == LmArch::kPhi ? "model.final_layernorm" : "model.norm");
  return lin(x, "lm_head");
}

at::Tensor some_ids(int64_t t, uint64_t seed, int vocab = 96) {
  return at::randint(3, vocab, {1, t}, at::detail::createCPUGenerator(seed), at::kLong);
}

at::Tensor full_logits(const LanguageModel& lm, const at::Tensor& ids) {
  const int64_t t = ids.size(1);
  at::Tensor pos = at::arange(t, at::kLong).view({1, t});
  return lm.logits(lm.forward(lm.embed(ids), pos, {}, nullptr));
}

class EachArch : public ::testing::TestWithParam<const char*> {};

TEST_P(EachArch, ForwardMatchesReference) {
  auto lm = tiny_lm(GetParam());
  at::Tensor ids = some_ids(7, 2);
  at::NoGradGuard g;
  expect_close(full_logits(*lm, ids), reference_logits(*lm, ids), 2e-4);
}

TEST_P(EachArch, CachedForwardEqualsUncached) {
  auto lm = tiny_lm(GetParam());
  at::Tensor ids = some_ids(9, 3);
  at::NoGradGuard g;
  at::Tensor full = full_logits(*lm, ids);
  KvCache cache = lm->make_cache(1, 4);  // too small on purpose: it must grow
  std::vector<at::Tensor> parts;
  // A 5-token prefill, then one token at a time.
  at::Tensor pre = ids.narrow(1, 0, 5);
  parts.push_back(
      lm->logits(lm->forward(lm->embed(pre), at::arange(5, at::kLong).view({1, 5}), {}, &cache)));
  for (int64_t i = 5; i < 9; ++i)
    parts.push_back(lm->logits(
        lm->forward(lm->embed(ids.narrow(1, i, 1)), at::full({1, 1}, i, at::kLong), {}, &cache)));
  EXPECT_EQ(cache.length(), 9);
  expect_close(at::cat(parts, 1), full, 1e-4);
}

// Greedy decoding the slow way: rerun the whole sequence for every token.
std::vector<int> greedy_uncached(const LanguageModel& lm, std::vector<int64_t> ids, int n) {
  std::vector<int> out;
  for (int i = 0; i < n; ++i) {
    at::Tensor t = at::tensor(ids, at::kLong).view({1, -1});
    at::Tensor logits = full_logits(lm, t);
    int next = static_cast<int>(logits[0][t.size(1) - 1].argmax().item<int64_t>());
    out.push_back(next);
    ids.push_back(next);
  }
  return out;
}

TEST_P(EachArch, CachedGenerationEqualsUncached) {
  auto lm = tiny_lm(GetParam(), 4);
  at::Tensor ids = some_ids(6, 5);
  std::vector<int64_t> v(ids.data_ptr<int64_t>(), ids.data_ptr<int64_t>() + 6);
  std::vector<int> expected;
  {
    at::NoGradGuard g;
    expected = greedy_uncached(*lm, v, 12);
  }
  GenerationOptions opt;
  opt.max_new_tokens = 12;
  KvCache cache = lm->make_cache(1, 18);
  GenerationStats stats;
  auto result = generate(*lm, lm->embed(ids).detach(), {}, cache, opt, /*eos=*/-1, &stats);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].tokens, expected);
  EXPECT_EQ(result[0].status, GenerationStatus::kMaxTokens);
  EXPECT_EQ(stats.prompt_tokens, 6);
  EXPECT_EQ(stats.generated_tokens, 12);
  EXPECT_EQ(cache.length(), 6 + 11);  // the last token is never fed back
}

TEST_P(EachArch, BatchedLeftPaddedEqualsOneByOne) {
  auto lm = tiny_lm(GetParam(), 6);
  std::vector<at::Tensor> prompts = {some_ids(7, 7), some_ids(3, 8), some_ids(5, 9)};
  GenerationOptions opt;
  opt.max_new_tokens = 6;
  std::vector<std::vector<int>> alone;
  for (auto& p : prompts) {
    KvCache cache = lm->make_cache(1, 16);
    alone.push_back(generate(*lm, lm->embed(p).detach(), {}, cache, opt, -1)[0].tokens);
  }
  at::Tensor embeds = at::zeros({3, 7, lm->config().hidden_size});
  at::Tensor valid = at::zeros({3, 7}, at::kBool);
  for (int r = 0; r < 3; ++r) {
    const int64_t n = prompts[r].size(1);
    embeds[r].narrow(0, 7 - n, n).copy_(lm->embed(prompts[r]).detach()[0]);
    valid[r].narrow(0, 7 - n, n).fill_(true);
  }
  KvCache cache = lm->make_cache(3, 16);
  auto batched = generate(*lm, embeds, valid, cache, opt, -1);
  for (int r = 0; r < 3; ++r) EXPECT_EQ(batched[r].tokens, alone[r]) << "row " << r;
}

INSTANTIATE_TEST_SUITE_P(Lm, EachArch,
                         ::testing::Values("tiny-phi", "tiny-llama", "tiny-stablelm"));

TEST(Generate, StopsAtEosAndExcludesIt) {
  auto lm = tiny_lm("tiny-phi", 10);
  at::Tensor ids = some_ids(5, 11);
  GenerationOptions opt;
  opt.max_new_tokens = 10;
  KvCache c1 = lm->make_cache(1, 16);
  auto free_run = generate(*lm, lm->embed(ids).detach(), {}, c1, opt, -1)[0].tokens;
  ASSERT_EQ(free_run.size(), 10u);
  const int stop = free_run[3];
  size_t first = std::find(free_run.begin(), free_run.end(), stop) - free_run.begin();
  KvCache c2 = lm->make_cache(1, 16);
  auto stopped = generate(*lm, lm->embed(ids).detach(), {}, c2, opt, stop)[0];
  EXPECT_EQ(stopped.status, GenerationStatus::kEos);
  EXPECT_EQ(stopped.tokens, std::vector<int>(free_run.begin(), free_run.begin() + first));
  // Explicit stop ids override eos.
  opt.stop_token_ids = {stop};
  KvCache c3 = lm->make_cache(1, 16);
  EXPECT_EQ(generate(*lm, lm->embed(ids).detach(), {}, c3, opt, -1)[0].tokens, stopped.tokens);
}

TEST(Generate, DeadlineReturnsBestSoFar) {
  auto lm = tiny_lm("tiny-phi", 12);
  at::Tensor ids = some_ids(5, 13);
  GenerationOptions opt;
  opt.max_new_tokens = 50;
  opt.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  KvCache cache = lm->make_cache(1, 64);
  auto r = generate(*lm, lm->embed(ids).detach(), {}, cache, opt, -1)[0];
  EXPECT_EQ(r.status, GenerationStatus::kDeadline);
  EXPECT_EQ(r.tokens.size(), 1u);  // the prefill's token is free; no further step was started
  EXPECT_STREQ(to_string(r.status), "deadline");
}

TEST(Generate, ContextLimitIsAStatus) {
  LmConfig c = lm_preset("tiny-phi");
  c.max_position_embeddings = 8;
  LanguageModel lm(c);
  init_module(lm, 0.2, 14);
  GenerationOptions opt;
  opt.max_new_tokens = 20;
  KvCache cache = lm.make_cache(1, 8);
  auto r = generate(lm, lm.embed(some_ids(5, 15)).detach(), {}, cache, opt, -1)[0];
  EXPECT_EQ(r.status, GenerationStatus::kContextFull);
  EXPECT_EQ(r.tokens.size(), 4u);  // positions 5, 6, 7 fed; the 4th token needs none
}

TEST(Generate, SamplingIsSeededAndTopPCuts) {
  auto lm = tiny_lm("tiny-llama", 16);
  at::Tensor ids = some_ids(4, 17);
  GenerationOptions opt;
  opt.max_new_tokens = 16;
  opt.temperature = 1.5;
  opt.seed = 42;
  auto run = [&](uint64_t seed) {
    opt.seed = seed;
    KvCache cache = lm->make_cache(1, 32);
    return generate(*lm, lm->embed(ids).detach(), {}, cache, opt, -1)[0].tokens;
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
  // top_p: a token holding 90% of the mass is the only candidate for top_p = 0.5.
  at::Tensor logits = at::full({10}, 0.0);
  logits[7] = std::log(9.0 * 9);  // p(7) = 81 / 90
  for (double u : {0.0, 0.3, 0.999}) EXPECT_EQ(pick_token(logits, 1.0, 0.5, u), 7);
  EXPECT_NE(pick_token(logits, 1.0, 1.0, 0.999), 7);  // without the cut the tail is reachable
  EXPECT_EQ(pick_token(logits, 0.0, 1.0, 0.999), 7);  // greedy
}

TEST(Generate, SameTokensForAnyThreadCount) {
  auto lm = tiny_lm("tiny-phi", 19);
  at::Tensor ids = some_ids(40, 20);
  GenerationOptions opt;
  opt.max_new_tokens = 12;
  auto run = [&](int threads) {
    at::set_num_threads(threads);
    KvCache cache = lm->make_cache(1, 64);
    return generate(*lm, lm->embed(ids).detach(), {}, cache, opt, -1)[0].tokens;
  };
  const int before = at::get_num_threads();
  auto one = run(1), two = run(2);
  at::set_num_threads(before);
  EXPECT_EQ(one, two);
}

TEST(Generate, TiedEmbeddingsShareTheTable) {
  LmConfig c = lm_preset("tiny-llama");
  c.tie_word_embeddings = true;
  LanguageModel lm(c);
  EXPECT_FALSE(lm.named_parameters().contains("lm_head.weight"));
  init_module(lm, 0.2, 18);
  at::Tensor h = at::randn({1, 2, c.hidden_size});
  expect_close(lm.logits(h), at::matmul(h, lm.embedding_weight().t()), 1e-5);
}

}  // namespace
}  // namespace socnav::model
