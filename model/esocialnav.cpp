#include "model/esocialnav.h"

#include <c10/core/InferenceMode.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>

#include "model/chat_template.h"
#include "model/checkpoint.h"
#include "model/kv_cache.h"
#include "model/language_model.h"
#include "model/runtime.h"
#include "model/tokenizer.h"
#include "model/vlm.h"
#include "common/input_error.h"

#ifndef SOCNAV_SOURCE_DIR
#define SOCNAV_SOURCE_DIR ""
#endif

namespace socnav::model {
namespace fs = std::filesystem;

namespace {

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

// What a cache position holds when it is not a token: image token i of this call's image.
constexpr int64_t kImageSlot = -(int64_t{1} << 40);
bool is_slot(int64_t v) { return v < 0; }  // token ids are never negative

}  // namespace

double AskTimings::per_token_ms() const {
  return generated_tokens > 0 ? (prefill_ms + decode_ms) / generated_tokens : 0;
}

struct EsocialnavModel::Impl {
  std::string dir;
  std::shared_ptr<Vlm> vlm;
  std::unique_ptr<Tokenizer> tokenizer;
  ChatTemplate chat;
  PromptOptions prompt_options;
  int eos_id = -1;
  // The KV cache and what each of its positions holds (token id or kImageSlot + i). A new
  // prompt reuses the longest common prefix: the system text across calls, the earlier turns
  // (and the model's own answer tokens) within a dialog.
  std::optional<KvCache> cache;
  std::vector<int64_t> cached;

  // Embeddings (1, T, C) of expanded[from:], image slots taken from image_tokens (N, C).
  at::Tensor embed(const std::vector<int64_t>& expanded, size_t from,
                   const at::Tensor& image_tokens) const {
    std::vector<at::Tensor> parts;
    size_t i = from;
    while (i < expanded.size()) {
      size_t j = i;
      const bool slot = is_slot(expanded[i]);
      while (j < expanded.size() && is_slot(expanded[j]) == slot) ++j;
      if (slot) {
        parts.push_back(
            image_tokens.narrow(0, expanded[i] - kImageSlot, static_cast<int64_t>(j - i)));
      } else {
        std::vector<int64_t> ids(expanded.begin() + i, expanded.begin() + j);
        parts.push_back(vlm->language_model().embed(
            at::from_blob(ids.data(), {static_cast<int64_t>(ids.size())}, at::kLong).clone()));
      }
      i = j;
    }
    return at::cat(parts, 0).unsqueeze(0);
  }
};

EsocialnavModel::EsocialnavModel() : impl_(std::make_unique<Impl>()) {}
EsocialnavModel::~EsocialnavModel() = default;

std::unique_ptr<EsocialnavModel> EsocialnavModel::load(const std::string& dir,
                                                       const EsocialnavLoadOptions& options) {
  configure_cpu_runtime(options.threads);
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
                         " tokens but the language model's vocabulary is " +
                         std::to_string(lm_vocab));
  m->impl_->eos_id = tok.eos_id >= 0 ? tok.eos_id : m->impl_->vlm->eos_id();
  try {
    m->impl_->chat = chat_template(m->impl_->vlm->config().chat_template);
  } catch (const std::invalid_argument& e) {
    throw InputError({layout.top.config_path, 0, 0}, std::string("conv_version: ") + e.what());
  }
  m->impl_->prompt_options.task_system_prompt = options.task_system_prompt;
  return m;
}

std::string EsocialnavModel::ask(const Image& image, const std::vector<std::string>& questions,
                                 const GenerationOptions& options, AskTimings* timings) {
  auto answers = ask_dialog(image, questions, options, timings);
  return answers.empty() ? std::string() : answers.back();
}

std::vector<std::string> EsocialnavModel::ask_dialog(const Image& image,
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

  at::Tensor image_tokens =
      m.vlm->encode_images(m.vlm->pixel_values(image).unsqueeze(0));  // (1, N, C)
  t.image_ms = ms_since(t0);

  // The image is new: keep only the cached text before the previous image.
  if (!m.cache) m.cache.emplace(lm.make_cache(1, 512));
  size_t keep = 0;
  while (keep < m.cached.size() && !is_slot(m.cached[keep])) ++keep;
  m.cache->truncate(static_cast<int64_t>(keep));
  m.cached.resize(keep);

  std::vector<std::string> answers;
  std::vector<ChatTurn> dialog;
  try {
    for (size_t turn = 0; turn < questions.size(); ++turn) {
      if (turn > 0) dialog.back().answer = answers.back(), dialog.back().answered = true;
      dialog.push_back(
          {turn == 0 ? std::string(kImagePlaceholder) + "\n" + questions[turn] : questions[turn],
           "", false});
      // Tokenised exactly as training tokenises (model/chat_template.h), then expanded: the
      // placeholder becomes the N image token slots.
      TokenizedPrompt prompt =
          tokenize_segments(*m.tokenizer, render_segments(m.chat, dialog, m.prompt_options),
                            config.image_token_index);
      std::vector<int64_t> expanded;
      for (int id : prompt.ids) {
        if (id != config.image_token_index) {
          expanded.push_back(id);
          continue;
        }
        for (int64_t i = 0; i < image_tokens.size(1); ++i) expanded.push_back(kImageSlot + i);
      }
      if (expanded.size() >= static_cast<size_t>(lm.config().max_position_embeddings))
        throw std::invalid_argument("ask: the prompt is " + std::to_string(expanded.size()) +
                                    " tokens (image included), the model's context is " +
                                    std::to_string(lm.config().max_position_embeddings));
      size_t common = 0;
      while (common < m.cached.size() && common < expanded.size() &&
             m.cached[common] == expanded[common])
        ++common;
      if (common == expanded.size())
        --common;  // feed at least one token: generation needs its logits
      m.cache->truncate(static_cast<int64_t>(common));
      m.cached.resize(common);
      at::Tensor embeds = m.embed(expanded, common, image_tokens[0]);
      const int64_t before = m.cache->length();
      GenerationStats stats;
      auto result = generate(lm, embeds, {}, *m.cache, options, m.eos_id, &stats)[0];
      // Record what the cache now holds: the new prompt part and the answer tokens fed back.
      m.cached.insert(m.cached.end(), expanded.begin() + common, expanded.end());
      const int64_t fed = m.cache->length() - before - embeds.size(1);
      m.cached.insert(m.cached.end(), result.tokens.begin(), result.tokens.begin() + fed);
      t.prompt_tokens += stats.prompt_tokens;
      t.generated_tokens += static_cast<int>(result.tokens.size());
      t.prefill_ms += stats.prefill_ms;
      t.decode_ms += stats.decode_ms;
      t.status = to_string(result.status);
      answers.push_back(trim(m.tokenizer->decode(result.tokens, /*skip_special_tokens=*/true)));
      if (result.status == GenerationStatus::kDeadline) break;  // no time for later turns
    }
  } catch (...) {
    // The cache may hold part of a prompt that `cached` does not describe: start afresh.
    m.cache.reset();
    m.cached.clear();
    throw;
  }
  t.total_ms = ms_since(t0);
  if (timings) *timings = t;
  return answers;
}

const std::string& EsocialnavModel::dir() const { return impl_->dir; }

const std::vector<std::string>& EsocialnavModel::prompt_observation() const {
  return impl_->vlm->config().prompt_observation;
}

long long EsocialnavModel::parameter_count() const {
  long long n = 0;
  for (const auto& p : impl_->vlm->parameters()) n += p.numel();
  return n;
}

std::string EsocialnavModel::describe() const {
  const VlmConfig& c = impl_->vlm->config();
  std::ostringstream s;
  s << to_string(c.vision.arch) << " " << c.vision.num_layers << "x" << c.vision.hidden_size << " ("
    << c.image_tokens() << " image tokens) + " << c.projector.type << " + " << to_string(c.lm.arch)
    << " " << c.lm.num_layers << "x" << c.lm.hidden_size << ", " << parameter_count()
    << " parameters";
  return s.str();
}

std::string default_model_dir() {
  if (const char* env = std::getenv("SOCNAV_MODEL_DIR"); env && *env) return env;
  const fs::path source = fs::path(SOCNAV_SOURCE_DIR) / kEmbeddedSubdir;
  std::error_code ec;
  if (!std::string(SOCNAV_SOURCE_DIR).empty() && fs::is_directory(source, ec))
    return source.string();
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = exe.parent_path() / kEmbeddedSubdir;
    if (fs::is_directory(beside, ec)) return beside.string();
  }
  return source.string();
}

}  // namespace socnav::model
