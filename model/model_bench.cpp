#include "model/model_bench.h"

#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <c10/core/InferenceMode.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "model/config.h"
#include "model/esocialnav.h"
#include "model/generate.h"
#include "model/kv_cache.h"
#include "model/language_model.h"
#include "model/runtime.h"
#include "model/tokenizer_trainer.h"
#include "model/vlm.h"
#include "common/rng.h"

namespace socnav::model {
namespace {

using Clock = std::chrono::steady_clock;

// Process CPU time (all threads), to tell the model's own cost from waiting on a loaded machine.
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

nlohmann::json summary(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return {{"median", median}, {"min", v.front()}, {"max", v.back()}};
}

Image synthetic_frame(int side) {
  // A smooth seeded pattern (not noise): sky, floor and a few blobs, like a rendered frame.
  Image im;
  im.width = im.height = side;
  im.rgb.resize(static_cast<size_t>(side) * side * 3);
  Rng rng(7);
  double cx[4], cy[4];
  for (int i = 0; i < 4; ++i) cx[i] = rng.uniform(0, side), cy[i] = rng.uniform(side * 0.4, side);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      uint8_t* p = &im.rgb[(static_cast<size_t>(y) * side + x) * 3];
      const bool floor = y > side / 2;
      p[0] = floor ? 90 : 170, p[1] = floor ? 90 : 200, p[2] = floor ? 80 : 235;
      for (int i = 0; i < 4; ++i)
        if (std::hypot(x - cx[i], y - cy[i]) < side / 20.0)
          p[0] = 200, p[1] = 40 + 40 * i, p[2] = 40;
    }
  return im;
}

const std::vector<std::string> kFiveQuestions = {
    "What do you perceive from the image?", "What do you predict these humans will do next?",
    "How do these humans affect the robot's path?", "What should the robot do?",
    "Why should the robot take this action?"};

nlohmann::json bench_checkpoint(const ModelBenchOptions& o) {
  EsocialnavLoadOptions load;
  load.threads = o.threads;
  const auto t_load = Clock::now();
  auto model = EsocialnavModel::load(o.model_dir, load);
  const double load_ms = ms_since(t_load);
  const Image frame = o.image.empty() ? synthetic_frame(384) : o.image;
  const std::vector<std::string> questions =
      o.dialog ? kFiveQuestions : std::vector<std::string>{o.question};
  GenerationOptions gen;
  gen.max_new_tokens = o.max_new_tokens;
  std::vector<double> image_ms, prefill_ms, per_token_ms, total_ms, tokens, cpu;
  std::string answer, status;
  for (int run = -1; run < o.runs; ++run) {  // run -1: warm-up (fills the prefix cache)
    AskTimings t;
    const double c0 = cpu_ms();
    answer = model->ask(frame, questions, gen, &t);
    const double c1 = cpu_ms();
    status = t.status;
    if (run < 0) continue;
    cpu.push_back(c1 - c0);
    image_ms.push_back(t.image_ms);
    prefill_ms.push_back(t.prefill_ms);
    if (t.generated_tokens > 1) per_token_ms.push_back(t.decode_ms / (t.generated_tokens - 1));
    total_ms.push_back(t.total_ms);
    tokens.push_back(t.generated_tokens);
  }
  nlohmann::json j = {{"bench", "model"},
                      {"model", o.model_dir},
                      {"describe", model->describe()},
                      {"parameters", model->parameter_count()},
                      {"threads", o.threads},
                      {"runs", o.runs},
                      {"questions", questions},
                      {"load_ms", load_ms},
                      {"image_encode_ms", summary(image_ms)},
                      {"prefill_ms", summary(prefill_ms)},
                      {"per_token_ms", summary(per_token_ms)},
                      {"decision_ms", summary(total_ms)},
                      {"decision_cpu_ms", summary(cpu)},
                      {"generated_tokens", summary(tokens)},
                      {"status", status},
                      {"answer", answer}};
  if (!total_ms.empty()) j["answers_per_s"] = 1000.0 / j["decision_ms"]["median"].get<double>();
  return j;
}

nlohmann::json bench_phi2_random(const ModelBenchOptions& o) {
  c10::InferenceMode inference;
  configure_cpu_runtime(o.threads);
  LmConfig c = lm_preset("phi2");
  if (o.layers > 0) c.num_layers = o.layers;
  const auto t_init = Clock::now();
  LanguageModel lm(c);
  // Random weights, cheaply: one seeded block of uniform values tiled over every parameter (the
  // values only need to be finite and varied; drawing 2.7 billion numbers took minutes).
  int64_t params = 0, streamed = 0;
  const int64_t block = int64_t{1} << 20;
  at::Tensor noise = at::empty({block}).uniform_(-0.02, 0.02, at::detail::createCPUGenerator(1));
  for (auto& item : lm.named_parameters()) {
    at::Tensor& p = item.value();
    at::Tensor flat = p.view({-1});
    for (int64_t at_ = 0; at_ < flat.numel(); at_ += block) {
      const int64_t n = std::min(block, flat.numel() - at_);
      flat.narrow(0, at_, n).copy_(noise.narrow(0, (at_ / block * 7919) % (block - n + 1), n));
    }
    params += p.numel();
    // A decode step reads every weight once, except the embedding table (one row).
    if (item.key() != "model.embed_tokens.weight") streamed += p.numel();
  }
  const double init_ms = ms_since(t_init);
  at::Tensor ids = at::randint(0, c.vocab_size, {1, o.random_prompt_tokens},
                               at::detail::createCPUGenerator(2), at::kLong);
  GenerationOptions gen;
  gen.max_new_tokens = o.random_new_tokens;
  std::vector<double> prefill_ms, per_token_ms, total_ms, cpu;
  for (int run = -1; run < o.runs; ++run) {
    const auto t0 = Clock::now();
    const double c0 = cpu_ms();
    KvCache cache = lm.make_cache(1, o.random_prompt_tokens + o.random_new_tokens);
    GenerationStats stats;
    generate(lm, lm.embed(ids), {}, cache, gen, /*eos=*/-1, &stats);
    if (run < 0) continue;
    prefill_ms.push_back(stats.prefill_ms);
    per_token_ms.push_back(stats.per_token_ms());
    total_ms.push_back(ms_since(t0));
    cpu.push_back(cpu_ms() - c0);
  }
  nlohmann::json per_token = summary(per_token_ms);
  const double tokens_per_s = 1000.0 / per_token["median"].get<double>();
  const double weight_gb = streamed * 4.0 / 1e9;
  return {{"bench", "model"},
          {"config", "phi2-random"},
          {"layers", c.num_layers},
          {"parameters", params},
          {"weights_read_per_token_gb", weight_gb},
          {"threads", o.threads},
          {"runs", o.runs},
          {"init_ms", init_ms},
          {"prompt_tokens", o.random_prompt_tokens},
          {"new_tokens", o.random_new_tokens},
          {"prefill_ms", summary(prefill_ms)},
          {"per_token_ms", per_token},
          {"generation_ms", summary(total_ms)},
          {"generation_cpu_ms", summary(cpu)},
          {"tokens_per_s", tokens_per_s},
          {"prefill_gflops", 2.0 * streamed * o.random_prompt_tokens / 1e9 /
                                 (summary(prefill_ms)["median"].get<double>() / 1000.0)}};
}

// The embedded model's architecture with random weights and a small BPE tokenizer, saved to a
// temporary folder and benchmarked exactly like a checkpoint (random weights never say eos, so
// each answer is random_new_tokens long: set it to a typical answer's length).
nlohmann::json bench_tiny_random(const ModelBenchOptions& o) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("socnav_bench_model_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    BpeTrainOptions bo;
    bo.vocab_size = 768;
    bo.min_frequency = 1;
    auto tok = train_bpe({"A chat between a curious user and an artificial intelligence assistant.",
                          "The robot should continue moving forward at a moderate speed.",
                          "What should the robot do? What do you perceive from the image?"},
                         bo);
    VlmConfig c = vlm_preset("esocialnav-tiny");
    c.lm.eos_token_id = c.lm.bos_token_id = c.lm.pad_token_id = tok->eos_id;
    Vlm vlm(c, 1);
    vlm.save_checkpoint(dir.string());
    tok->save((dir / "tokenizer.json").string());
  }
  ModelBenchOptions run = o;
  run.model_dir = dir.string();
  run.max_new_tokens = o.random_new_tokens;
  nlohmann::json j = bench_checkpoint(run);
  fs::remove_all(dir);
  j["model"] = nullptr;
  j["config"] = "esocialnav-tiny-random";
  j.erase("answer");
  return j;
}

}  // namespace

double measure_memcpy_bandwidth_gbs(size_t bytes) {
  std::vector<char> a(bytes, 1), b(bytes, 2);
  double best = 1e300;
  for (int i = 0; i < 4; ++i) {
    const auto t0 = Clock::now();
    std::memcpy(b.data(), a.data(), bytes);
    best = std::min(best, ms_since(t0));
    a[i] = b[bytes - 1 - i];  // keep the copies observable
  }
  return 2.0 * bytes / (best / 1000.0) / 1e9;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux reports KiB
}

nlohmann::json run_model_bench(const ModelBenchOptions& o) {
  if (o.runs < 1) throw std::invalid_argument("bench model: --runs must be >= 1");
  nlohmann::json j;
  if (!o.model_dir.empty())
    j = bench_checkpoint(o);
  else if (o.config == "phi2-random")
    j = bench_phi2_random(o);
  else if (o.config == "esocialnav-tiny-random")
    j = bench_tiny_random(o);
  else
    throw std::invalid_argument(
        "bench model: unknown --config '" + o.config +
        "' (known: phi2-random, esocialnav-tiny-random), or pass --model DIR");
  j["peak_rss_mb"] = peak_rss_mb();  // before the bandwidth probe's buffers
  const double bandwidth = measure_memcpy_bandwidth_gbs();
  j["memcpy_bandwidth_gbs"] = bandwidth;
  if (j.contains("weights_read_per_token_gb")) {
    // A decode step streams every weight once: bandwidth / bytes bounds tokens/s. memcpy
    // counts read + write traffic, the same bus a decode step's reads use.
    const double bound = bandwidth / j["weights_read_per_token_gb"].get<double>();
    j["bandwidth_bound_tokens_per_s"] = bound;
    j["share_of_bandwidth_bound"] = j["tokens_per_s"].get<double>() / bound;
  }
  return j;
}

}  // namespace socnav::model
