#include "model/esocialnav.h"

#include <ATen/Parallel.h>
#include <c10/core/InferenceMode.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>

#include "model/checkpoint.h"
#include "model/kv_cache.h"
#include "model/language_model.h"
#include "model/tokenizer.h"
#include "model/vlm.h"
#include "sim/core/input_error.h"

#ifndef SOCNAV_SOURCE_DIR
#define SOCNAV_SOURCE_DIR ""
#endif

namespace socnav::model {
namespace fs = std::filesystem;

namespace {

constexpr const char* kImagePlaceholder = "<image>";
constexpr const char* kEmbeddedSubdir = "model/weights/esocialnav-tiny";

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\n\r");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\n\r");
  return s.substr(first, last - first + 1);
}

// The TinyLLaVA "phi" conversation (docs in /work/shared/reference/esocialnav.md):
//   SYSTEM " USER: <image>\nQ1 ASSISTANT: A1<|endoftext|>USER: Q2 ASSISTANT:"
// TODO(model io): use model/chat_template.h once it lands (it owns llama/zephyr too).
std::string render_dialog(const std::string& template_name, const std::vector<std::string>& questions,
                          const std::vector<std::string>& answers, const std::string& where) {
  if (template_name != "phi")
    throw InputError({where, 0, 0}, "chat template \"" + template_name + "\" is not supported yet (known: phi)");
  std::string s =
      "A chat between a curious user and an artificial intelligence assistant. The assistant "
      "gives helpful, detailed, and polite answers to the user's questions. ";
  for (size_t i = 0; i < questions.size(); ++i) {
    s += "USER: " + std::string(i == 0 ? "<image>\n" : "") + questions[i] + " ";
    if (i < answers.size())
      s += "ASSISTANT: " + answers[i] + "<|endoftext|>";
    else
      s += "ASSISTANT:";
  }
  return s;
}

}  // namespace

double AskTimings::per_token_ms() const {
  return generated_tokens > 0 ? (prefill_ms + decode_ms) / generated_tokens : 0;
}

struct EsocialnavModel::Impl {
  std::string dir;
  std::shared_ptr<Vlm> vlm;
  std::unique_ptr<Tokenizer> tokenizer;
  int eos_id = -1;
  // The text before the image is the same for every call: its KV entries stay in the cache.
  std::optional<KvCache> cache;
  std::vector<int> prefix_ids;
  int64_t prefix_length = 0;

  std::vector<int64_t> encode(const std::string& text) const {
    std::vector<int> ids = tokenizer->encode(text);
    return std::vector<int64_t>(ids.begin(), ids.end());
  }

  at::Tensor embed(std::vector<int64_t> ids) const {
    at::Tensor t = at::from_blob(ids.data(), {1, static_cast<int64_t>(ids.size())}, at::kLong).clone();
    return vlm->language_model().embed(t);
  }

  // Prefills embeds (1, T, C) into the cache without generating.
  void prefill(const at::Tensor& embeds) {
    const int64_t t = embeds.size(1);
    at::Tensor pos = cache->next_positions().view({1, 1}) + at::arange(t, at::kLong).view({1, t});
    vlm->language_model().forward(embeds, pos, cache->key_valid(), &*cache);
    cache->next_positions() = cache->next_positions() + t;
  }
};

EsocialnavModel::EsocialnavModel() : impl_(std::make_unique<Impl>()) {}
EsocialnavModel::~EsocialnavModel() = default;

std::unique_ptr<EsocialnavModel> EsocialnavModel::load(const std::string& dir,
                                                       const EsocialnavLoadOptions& options) {
  if (options.threads > 0) at::set_num_threads(options.threads);
  const CheckpointLayout layout = find_checkpoint(dir);
  if (layout.tokenizer.empty())
    throw InputError({dir, 0, 0}, "no tokenizer (tokenizer.json or tokenizer.model) in the folder");
  std::unique_ptr<EsocialnavModel> m(new EsocialnavModel());
  VlmLoadOptions vo;
  vo.merge_adapter = options.merge_adapter;
  if (options.drop_first_patch >= 0) vo.drop_first_patch = options.drop_first_patch == 1;
  m->impl_->dir = dir;
  m->impl_->vlm = Vlm::load(dir, vo);
  m->impl_->vlm->eval();
  m->impl_->tokenizer = load_tokenizer(layout.tokenizer);
  const Tokenizer& tok = *m->impl_->tokenizer;
  const int lm_vocab = m->impl_->vlm->config().lm.vocab_size;
  if (static_cast<int>(tok.vocab_size()) > lm_vocab)
    throw InputError({layout.tokenizer, 0, 0},
                     "tokenizer has " + std::to_string(tok.vocab_size()) +
                         " tokens but the language model's vocabulary is " + std::to_string(lm_vocab));
  m->impl_->eos_id = tok.eos_id >= 0 ? tok.eos_id : m->impl_->vlm->eos_id();
  return m;
}

std::string EsocialnavModel::ask(const sim::Image& image, const std::vector<std::string>& questions,
                                 const GenerationOptions& options, AskTimings* timings) {
  auto answers = ask_dialog(image, questions, options, timings);
  return answers.empty() ? std::string() : answers.back();
}

std::vector<std::string> EsocialnavModel::ask_dialog(const sim::Image& image,
                                                     const std::vector<std::string>& questions,
                                                     const GenerationOptions& options,
                                                     AskTimings* timings) {
  if (questions.empty()) throw std::invalid_argument("ask: no question");
  c10::InferenceMode inference;
  Impl& m = *impl_;
  const VlmConfig& config = m.vlm->config();
  const LanguageModel& lm = m.vlm->language_model();
  AskTimings t;
  const auto t0 = std::chrono::steady_clock::now();

  at::Tensor image_tokens = m.vlm->encode_images(m.vlm->pixel_values(image).unsqueeze(0));  // (1, N, C)
  t.image_ms = ms_since(t0);

  std::vector<std::string> answers;
  std::string previous_prompt;
  int64_t previous_length = 0;
  for (size_t turn = 0; turn < questions.size(); ++turn) {
    const std::vector<std::string> asked(questions.begin(), questions.begin() + turn + 1);
    const std::string prompt = render_dialog(config.chat_template, asked, answers, m.dir);
    at::Tensor embeds;
    if (turn == 0) {
      const size_t at_image = prompt.find(kImagePlaceholder);
      const std::string before = prompt.substr(0, at_image);
      const std::string after = prompt.substr(at_image + std::string(kImagePlaceholder).size());
      std::vector<int64_t> before_ids = m.encode(before);
      std::vector<int> before_int(before_ids.begin(), before_ids.end());
      if (!m.cache || m.prefix_ids != before_int) {
        const auto t_prefix = std::chrono::steady_clock::now();
        m.cache.emplace(lm.make_cache(1, 512));
        m.prefix_ids = before_int;
        if (!before_ids.empty()) m.prefill(m.embed(before_ids));
        t.prefill_ms += ms_since(t_prefix);
        m.prefix_length = m.cache->length();
        t.prompt_tokens += static_cast<int>(before_ids.size());
      } else {
        m.cache->truncate(m.prefix_length);
      }
      embeds = at::cat({image_tokens, m.embed(m.encode(after))}, 1);
    } else {
      // The cache holds the previous turn's prompt; append only what this turn adds (the
      // answer as text, its end-of-text token, the next question).
      m.cache->truncate(previous_length);
      if (prompt.compare(0, previous_prompt.size(), previous_prompt) != 0)
        throw std::logic_error("chat template is not incremental");
      embeds = m.embed(m.encode(prompt.substr(previous_prompt.size())));
    }
    previous_length = m.cache->length() + embeds.size(1);
    previous_prompt = prompt;
    GenerationStats stats;
    auto result = generate(lm, embeds, {}, *m.cache, options, m.eos_id, &stats)[0];
    t.prompt_tokens += stats.prompt_tokens;
    t.generated_tokens += static_cast<int>(result.tokens.size());
    t.prefill_ms += stats.prefill_ms;
    t.decode_ms += stats.decode_ms;
    t.status = to_string(result.status);
    answers.push_back(trim(m.tokenizer->decode(result.tokens, /*skip_special_tokens=*/true)));
    if (result.status == GenerationStatus::kDeadline) break;  // no time for later turns
  }
  t.total_ms = ms_since(t0);
  if (timings) *timings = t;
  return answers;
}

const std::string& EsocialnavModel::dir() const { return impl_->dir; }

long long EsocialnavModel::parameter_count() const {
  long long n = 0;
  for (const auto& p : impl_->vlm->parameters()) n += p.numel();
  return n;
}

std::string EsocialnavModel::describe() const {
  const VlmConfig& c = impl_->vlm->config();
  std::ostringstream s;
  s << to_string(c.vision.arch) << " " << c.vision.num_layers << "x" << c.vision.hidden_size
    << " (" << c.image_tokens() << " image tokens) + " << c.projector.type << " + "
    << to_string(c.lm.arch) << " " << c.lm.num_layers << "x" << c.lm.hidden_size << ", "
    << parameter_count() << " parameters";
  return s.str();
}

std::string default_model_dir() {
  if (const char* env = std::getenv("SOCNAV_MODEL_DIR"); env && *env) return env;
  const fs::path source = fs::path(SOCNAV_SOURCE_DIR) / kEmbeddedSubdir;
  std::error_code ec;
  if (!std::string(SOCNAV_SOURCE_DIR).empty() && fs::is_directory(source, ec)) return source.string();
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = exe.parent_path() / kEmbeddedSubdir;
    if (fs::is_directory(beside, ec)) return beside.string();
  }
  return source.string();
}

}  // namespace socnav::model
