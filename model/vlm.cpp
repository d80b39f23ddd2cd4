#include "model/vlm.h"

#include <c10/core/InferenceMode.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "model/checkpoint.h"
#include "model/image_preprocess.h"
#include "model/kv_cache.h"
#include "model/language_model.h"
#include "model/layers.h"
#include "model/projector.h"
#include "model/safetensors.h"
#include "model/vision.h"
#include "common/input_error.h"

namespace socnav::model {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kLmPrefix = "language_model.";
constexpr const char* kVisionPrefix = "vision_tower._vision_tower.";
constexpr const char* kConnectorPrefix = "connector._connector.";
constexpr const char* kWeightsFile = "model.safetensors";
constexpr const char* kConfigFile = "config.json";

bool is_lora(const std::string& name) {
  return name.find(".lora_A.") != std::string::npos || name.find(".lora_B.") != std::string::npos;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

std::vector<at::Tensor> params_with_prefix(const torch::nn::Module& m, const char* prefix) {
  std::vector<at::Tensor> out;
  for (const auto& item : m.named_parameters())
    if (starts_with(item.key(), prefix) && !is_lora(item.key())) out.push_back(item.value());
  return out;
}

void write_json_atomic(const fs::path& path, const json& j) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
at::Tensor next_token_loss(const at::Tensor& logits, const at::Tensor& labels) {
  const int64_t t = logits.size(1), v = logits.size(2);
  at::Tensor l = logits.narrow(1, 0, t - 1).reshape({-1, v});
  at::Tensor y = labels.narrow(1, 1, t - 1).reshape({-1});
  return at::cross_entropy_loss(l, y, {}, at::Reduction::Mean, kIgnoreIndex);
}

at::Tensor weighted_next_token_loss(const at::Tensor& logits, const at::Tensor& labels,
                                    const at::Tensor& weights) {
  const int64_t t = logits.size(1), v = logits.size(2);
  at::Tensor l = logits.narrow(1, 0, t - 1).reshape({-1, v});
  at::Tensor y = labels.narrow(1, 1, t - 1).reshape({-1});
  at::Tensor w = weights.narrow(1, 1, t - 1).reshape({-1}) * y.ne(kIgnoreIndex);
  at::Tensor ce = at::cross_entropy_loss(l, y, {}, at::Reduction::None, kIgnoreIndex);
  return (ce * w).sum() / w.sum().clamp_min(1e-12);
}

at::Tensor sequence_log_probs(const at::Tensor& logits, const at::Tensor& labels, bool average) {
  const int64_t t = logits.size(1);
  at::Tensor logp = at::log_softmax(logits.narrow(1, 0, t - 1), -1);
  at::Tensor y = labels.narrow(1, 1, t - 1);
  at::Tensor keep = y.ne(kIgnoreIndex);
  // Gather with ignored labels clamped to 0, then zero them: never index with -100.
  at::Tensor picked = logp.gather(-1, y.clamp_min(0).unsqueeze(-1)).squeeze(-1) * keep;
  at::Tensor sum = picked.sum(1);
  return average ? sum / keep.sum(1).clamp_min(1) : sum;
}

// ---------------------------------------------------------------------------------------------
Vlm::Vlm(const VlmConfig& config, std::uint64_t seed) : config_(config) {
  config_.validate("model config");
  lm_ = register_module("language_model", std::make_shared<LanguageModel>(config_.lm));
  auto vt = register_module("vision_tower", std::make_shared<torch::nn::Module>());
  vision_ = vt->register_module(
      "_vision_tower", std::make_shared<VisionTower>(config_.vision, config_.layers_to_run()));
  auto conn = register_module("connector", std::make_shared<torch::nn::Module>());
  projector_ = conn->register_module("_connector", std::make_shared<Projector>(config_.projector));
  init_module(*this, 0.02, seed, config_.vision.layerscale_value);
}

void Vlm::load_weights(const std::vector<WeightSource>& sources, const std::string& where) {
  // Merged name -> (source, name in its file).
  std::map<std::string, std::pair<const WeightSource*, std::string>> index;
  for (const auto& source : sources)
    for (const auto& raw : source.file->names()) {
      auto [it, fresh] = index.emplace(source.prefix + raw, std::make_pair(&source, raw));
      if (!fresh)
        throw InputError({source.file->path(), 0, 0},
                         "tensor " + raw + ": also in " + it->second.first->file->path());
    }
  at::NoGradGuard no_grad;
  for (auto& item : named_parameters()) {
    const std::string& name = item.key();
    if (is_lora(name)) continue;
    at::Tensor& param = item.value();
    auto found = index.find(name);
    if (found == index.end())
      throw InputError({where, 0, 0}, "tensor " + name + ": missing (expected shape " +
                                          shape_string(param.sizes().vec()) + ")");
    const SafetensorsFile& file = *found->second.first->file;
    const std::string& raw = found->second.second;
    at::Tensor t = file.tensor(raw);
    if (t.sizes() != param.sizes())
      throw InputError({file.path(), 0, 0}, "tensor " + raw + ": expected shape " +
                                                shape_string(param.sizes().vec()) + ", got " +
                                                shape_string(t.sizes().vec()));
    if (!at::isFloatingType(t.scalar_type()))
      throw InputError({file.path(), 0, 0}, "tensor " + raw +
                                                ": expected a floating-point dtype, got " +
                                                std::string(c10::toString(t.scalar_type())));
    expect_finite(file.path(), raw, t);  // NaN / inf weights answer garbage without a word
    // F32: use the mapped data in place; F16 / BF16: one conversion to F32.
    param.set_data(t.scalar_type() == at::kFloat ? t : t.to(at::kFloat));
  }
}

std::shared_ptr<Vlm> Vlm::load(const std::string& dir, const VlmLoadOptions& options) {
  const CheckpointLayout layout = find_checkpoint(dir);
  const bool sub = layout.kind == CheckpointLayout::Kind::kSubfolders;
  const nlohmann::json* vision_json =
      sub && !layout.vision_tower.config.is_null() ? &layout.vision_tower.config : nullptr;
  const nlohmann::json* lm_json =
      sub && !layout.language_model.config.is_null() ? &layout.language_model.config : nullptr;
  VlmConfig config =
      parse_vlm_config(layout.top.config, layout.top.config_path, vision_json, lm_json);
  if (!layout.preprocessor_config.empty())
    config.processor = parse_processor_config(read_json_file(layout.preprocessor_config),
                                              config.processor, layout.preprocessor_config);
  if (options.drop_first_patch) config.drop_first_patch = *options.drop_first_patch;
  config.validate(layout.top.config_path);

  std::vector<WeightSource> sources;
  for (const auto& [path, prefix] : layout.weight_files())
    sources.push_back({SafetensorsFile::open(path), prefix});
  // The config against the headers before a byte is allocated: a config whose sizes do not
  // describe these tensors (or describe 50 GB of them) is refused here, not by the allocator.
  std::vector<HeaderTensor> header;
  for (const auto& source : sources)
    for (const auto& raw : source.file->names())
      header.push_back({source.file->path(), raw, source.prefix + raw, source.file->shape(raw),
                        safetensors_dtype_name(source.file->dtype(raw))});
  check_checkpoint_tensors(config, layout, header);
  auto vlm = std::make_shared<Vlm>(config);
  vlm->load_weights(sources, dir);
  if (options.apply_adapter && layout.adapter) {
    vlm->lora_ = load_lora_adapter(layout.adapter->dir, *vlm->lm_, kLmPrefix);
    if (options.merge_adapter) vlm->merge_lora();
  }
  vlm->eval();  // as Hugging Face's from_pretrained: dropout off until a trainer calls train()
  return vlm;
}

// ---------------------------------------------------------------------------------------------
at::Tensor Vlm::pixel_values(const Image& image) const {
  std::vector<float> pixels = preprocess_image(image, config_.processor);
  return at::from_blob(pixels.data(),
                       {3, config_.processor.out_height(), config_.processor.out_width()},
                       at::TensorOptions().dtype(at::kFloat))
      .clone();
}

at::Tensor Vlm::encode_images(const at::Tensor& pixel_values) const {
  const auto& p = config_.processor;
  if (pixel_values.dim() != 4 || pixel_values.size(2) != p.out_height() ||
      pixel_values.size(3) != p.out_width())
    throw std::invalid_argument("encode_images: expected pixel values (B, 3, " +
                                std::to_string(p.out_height()) + ", " +
                                std::to_string(p.out_width()) + ")");
  at::Tensor hidden = vision_->forward(pixel_values);
  return projector_->forward(select_image_features(hidden, config_));
}

at::Tensor Vlm::embed_prompt(const std::vector<int>& ids, const at::Tensor& image_tokens) const {
  std::vector<int64_t> before, after;
  int placeholders = 0;
  for (int id : ids) {
    if (id == config_.image_token_index) {
      ++placeholders;
      continue;
    }
    (placeholders ? after : before).push_back(id);
  }
  auto opts = at::TensorOptions().dtype(at::kLong);
  auto embed = [&](std::vector<int64_t>& v) {
    return lm_->embed(at::from_blob(v.data(), {static_cast<int64_t>(v.size())}, opts).clone());
  };
  if (placeholders > 1)
    throw std::invalid_argument("embed_prompt: more than one image placeholder in a prompt");
  if (placeholders == 1 && !image_tokens.defined())
    throw std::invalid_argument("embed_prompt: the prompt has an image placeholder but no image");
  if (placeholders == 0) {
    if (image_tokens.defined())
      throw std::invalid_argument(
          "embed_prompt: an image was given but the prompt has no placeholder");
    return embed(before);
  }
  return at::cat({embed(before), image_tokens, embed(after)}, 0);
}

VlmOutput Vlm::forward(const VlmBatch& batch) const {
  const at::Tensor& ids = batch.input_ids;
  if (ids.dim() != 2) throw std::invalid_argument("Vlm::forward: input_ids must be (B, T)");
  const int64_t b = ids.size(0), t = ids.size(1);
  at::Tensor image_tokens;
  if (batch.pixel_values.defined()) {
    if (batch.pixel_values.size(0) != b)
      throw std::invalid_argument("Vlm::forward: one image per row expected");
    image_tokens = encode_images(batch.pixel_values);  // (B, N, C)
  }
  at::Tensor ids_cpu = ids.to(at::kLong).contiguous();
  at::Tensor mask = batch.attention_mask.defined() ? batch.attention_mask.to(at::kBool)
                                                   : at::ones({b, t}, at::kBool);
  const bool with_labels = batch.labels.defined();
  const bool with_weights = with_labels && batch.label_weights.defined();

  // Splice row by row: [text before, image tokens, text after]; labels -100 at image tokens.
  std::vector<at::Tensor> row_embeds, row_labels, row_mask, row_weights;
  int64_t longest = 0;
  for (int64_t r = 0; r < b; ++r) {
    const int64_t* row = ids_cpu[r].data_ptr<int64_t>();
    int64_t at_pos = -1;
    for (int64_t i = 0; i < t; ++i)
      if (row[i] == config_.image_token_index) {
        if (at_pos >= 0)
          throw std::invalid_argument("Vlm::forward: two image placeholders in a row");
        at_pos = i;
      }
    if (at_pos < 0) {
      row_embeds.push_back(lm_->embed(ids_cpu[r]));
      row_mask.push_back(mask[r]);
      if (with_labels) row_labels.push_back(batch.labels[r].to(at::kLong));
      if (with_weights) row_weights.push_back(batch.label_weights[r].to(at::kFloat));
    } else {
      if (!image_tokens.defined())
        throw std::invalid_argument("Vlm::forward: a row has an image placeholder but no image");
      const int64_t n = image_tokens.size(1);
      at::Tensor before = ids_cpu[r].narrow(0, 0, at_pos);
      at::Tensor after = ids_cpu[r].narrow(0, at_pos + 1, t - at_pos - 1);
      row_embeds.push_back(at::cat({lm_->embed(before), image_tokens[r], lm_->embed(after)}, 0));
      row_mask.push_back(at::cat({mask[r].narrow(0, 0, at_pos), at::ones({n}, at::kBool),
                                  mask[r].narrow(0, at_pos + 1, t - at_pos - 1)}));
      if (with_labels) {
        at::Tensor l = batch.labels[r].to(at::kLong);
        row_labels.push_back(
            at::cat({l.narrow(0, 0, at_pos), at::full({n}, kIgnoreIndex, at::kLong),
                     l.narrow(0, at_pos + 1, t - at_pos - 1)}));
      }
      if (with_weights) {
        at::Tensor w = batch.label_weights[r].to(at::kFloat);
        row_weights.push_back(at::cat({w.narrow(0, 0, at_pos), at::zeros({n}, at::kFloat),
                                       w.narrow(0, at_pos + 1, t - at_pos - 1)}));
      }
    }
    longest = std::max(longest, row_embeds.back().size(0));
  }
  // Right-pad rows to the longest.
  for (int64_t r = 0; r < b; ++r) {
    const int64_t pad = longest - row_embeds[r].size(0);
    if (pad == 0) continue;
    row_embeds[r] =
        at::cat({row_embeds[r], at::zeros({pad, row_embeds[r].size(1)}, row_embeds[r].options())});
    row_mask[r] = at::cat({row_mask[r], at::zeros({pad}, at::kBool)});
    if (with_labels)
      row_labels[r] = at::cat({row_labels[r], at::full({pad}, kIgnoreIndex, at::kLong)});
    if (with_weights) row_weights[r] = at::cat({row_weights[r], at::zeros({pad}, at::kFloat)});
  }
  VlmOutput out;
  at::Tensor embeds = at::stack(row_embeds);
  out.attention_mask = at::stack(row_mask);
  at::Tensor positions = (out.attention_mask.to(at::kLong).cumsum(1) - 1).clamp_min(0);
  const bool all_real = out.attention_mask.all().item<bool>();
  at::Tensor hidden =
      lm_->forward(embeds, positions, all_real ? at::Tensor() : out.attention_mask, nullptr);
  out.logits = lm_->logits(hidden);
  if (with_labels) {
    out.labels = at::stack(row_labels);
    out.loss = with_weights ? weighted_next_token_loss(out.logits, out.labels, at::stack(row_weights))
                            : next_token_loss(out.logits, out.labels);
  }
  return out;
}

std::vector<GenerationResult> Vlm::generate(const std::vector<VlmPrompt>& prompts,
                                            const GenerationOptions& options,
                                            GenerationStats* stats, double* encode_ms) const {
  c10::InferenceMode inference;
  if (prompts.empty()) return {};
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<at::Tensor> pixels;
  for (const auto& p : prompts)
    if (p.pixel_values.defined()) pixels.push_back(p.pixel_values);
  at::Tensor image_tokens = pixels.empty() ? at::Tensor() : encode_images(at::stack(pixels));
  if (encode_ms) *encode_ms = ms_since(t0);

  std::vector<at::Tensor> rows;
  int64_t longest = 0, with_image = 0;
  for (const auto& p : prompts) {
    rows.push_back(
        embed_prompt(p.ids, p.pixel_values.defined() ? image_tokens[with_image++] : at::Tensor()));
    longest = std::max(longest, rows.back().size(0));
  }
  if (longest == 0) throw std::invalid_argument("Vlm::generate: empty prompt");
  const int64_t b = static_cast<int64_t>(rows.size()), c = rows[0].size(1);
  at::Tensor embeds = at::zeros({b, longest, c});
  at::Tensor valid = at::zeros({b, longest}, at::kBool);
  bool padded = false;
  for (int64_t r = 0; r < b; ++r) {
    const int64_t n = rows[r].size(0);
    embeds[r].narrow(0, longest - n, n).copy_(rows[r]);
    valid[r].narrow(0, longest - n, n).fill_(true);
    padded = padded || n < longest;
  }
  KvCache cache = lm_->make_cache(b, longest + std::max(options.max_new_tokens, 0));
  return model::generate(*lm_, embeds, padded ? valid : at::Tensor(), cache, options, eos_id(),
                         stats);
}

// ---------------------------------------------------------------------------------------------
std::vector<at::Tensor> Vlm::projector_parameters() const {
  return params_with_prefix(*this, "connector.");
}
std::vector<at::Tensor> Vlm::vision_parameters() const {
  return params_with_prefix(*this, "vision_tower.");
}
std::vector<at::Tensor> Vlm::lm_parameters() const { return params_with_prefix(*this, kLmPrefix); }

std::vector<at::Tensor> Vlm::lora_parameters() const {
  std::vector<at::Tensor> out;
  for (const auto& item : named_parameters())
    if (is_lora(item.key())) out.push_back(item.value());
  return out;
}

void Vlm::set_trainable(bool projector, bool vision, bool lm, bool lora) {
  for (auto& item : named_parameters()) {
    const std::string& name = item.key();
    bool on = is_lora(name)                        ? lora
              : starts_with(name, "connector.")    ? projector
              : starts_with(name, "vision_tower.") ? vision
                                                   : lm;
    item.value().set_requires_grad(on);
  }
}

int Vlm::add_lora(const LoraConfig& config) {
  if (lora_) throw std::logic_error("add_lora: the model already has an adapter");
  const int n = model::add_lora(*lm_, config);
  lora_ = config;
  return n;
}

void Vlm::merge_lora() { model::merge_lora(*lm_); }
void Vlm::unmerge_lora() { model::unmerge_lora(*lm_); }

void Vlm::save_checkpoint(const std::string& dir, const VlmSaveOptions& options) {
  if (options.dtype != at::kFloat && options.dtype != at::kHalf && options.dtype != at::kBFloat16)
    throw std::invalid_argument("save_checkpoint: dtype must be F32, F16 or BF16");
  const fs::path root(dir);
  fs::create_directories(root);
  bool was_merged = false;
  for (auto& [path, lin] : named_linears(*lm_)) was_merged = was_merged || lin->merged();
  const bool write_adapter = lora_ && !options.merge_lora;
  // The base file holds merged weights only when asked; an adapter is always written unmerged.
  if (lora_) {
    if (options.merge_lora)
      merge_lora();
    else
      unmerge_lora();
  }
  std::vector<std::pair<std::string, at::Tensor>> tensors;
  {
    at::NoGradGuard no_grad;
    for (const auto& item : named_parameters())
      if (!is_lora(item.key()))
        tensors.emplace_back(item.key(), item.value().detach().to(options.dtype).contiguous());
  }
  save_safetensors((root / kWeightsFile).string(), tensors, {{"format", "pt"}});
  write_json_atomic(root / kConfigFile, to_json(config_));
  if (write_adapter) {
    save_lora_adapter(dir, *lm_, *lora_, kLmPrefix, options.dtype);
  } else {
    // A stale adapter beside merged weights would be applied twice on load.
    fs::remove(root / "adapter_config.json");
    fs::remove(root / "adapter_model.safetensors");
  }
  if (lora_) {
    if (was_merged)
      merge_lora();
    else
      unmerge_lora();
  }
}

}  // namespace socnav::model
