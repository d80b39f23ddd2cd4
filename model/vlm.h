#pragma once
// The combined vision-language model (LLaVA / TinyLLaVA): image -> vision tower -> selected
// layer's patch features -> projector -> image tokens spliced into the language model's input
// at the image placeholder -> text. One module tree whose parameter names are exactly
// TinyLLaVA's merged checkpoint names ("language_model.model.layers.0.self_attn.q_proj.weight",
// "vision_tower._vision_tower.vision_model...", "connector._connector.0.weight"), so saving and
// loading are name-for-name.
//
// For training (model/train, issue 9): forward() over a batch of ids + images with labels,
// next_token_loss(), sequence_log_probs() (DPO), parameter groups and set_trainable(), LoRA on
// the language model, save_checkpoint(). For inference: encode_images(), embed_prompt(),
// generate(); model/esocialnav.h wraps it torch-free.
//
// Loading maps the safetensors files (model/safetensors.h) and points parameters at the mapped
// data: F32 weights are used in place (no copy; pages are shared with the page cache), F16/BF16
// weights are converted to F32 once (4 bytes per parameter of private memory).
#include <ATen/ATen.h>
#include <torch/nn/module.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/config.h"
#include "model/generate.h"
#include "model/lora.h"
#include "common/image.h"

namespace socnav::model {

class VisionTower;
class Projector;
class LanguageModel;
class KvCache;
class SafetensorsFile;

constexpr int kIgnoreIndex = -100;  // label of positions that carry no loss

struct VlmBatch {
  at::Tensor input_ids;       // (B, T) int64; config().image_token_index where row b's image goes
  at::Tensor attention_mask;  // (B, T) 1 real / 0 padding; undefined: every token real
  at::Tensor labels;          // (B, T) int64 targets aligned with input_ids, -100 ignored; optional
  at::Tensor pixel_values;    // (B, 3, H, W) float; undefined when no row has an image
  // (B, T) float per-token loss weights aligned with labels; undefined: every label weighs 1.
  // Training uses it to weigh the decision (the action answer) above the other answers.
  at::Tensor label_weights;
};

struct VlmOutput {
  at::Tensor logits;          // (B, T', V), T' = T - 1 + image tokens for rows with an image
  at::Tensor labels;          // (B, T') aligned with logits, -100 at image tokens and padding
  at::Tensor attention_mask;  // (B, T') bool
  at::Tensor loss;            // scalar: next_token_loss(logits, labels); undefined without labels
};

// Mean next-token cross entropy (logits[:, t] predicts labels[:, t + 1], as HF shifts) over
// labelled positions.
at::Tensor next_token_loss(const at::Tensor& logits, const at::Tensor& labels);
// The same with per-position weights (B, T') aligned with labels: sum(w * ce) / sum(w) over
// labelled positions.
at::Tensor weighted_next_token_loss(const at::Tensor& logits, const at::Tensor& labels,
                                    const at::Tensor& weights);
// Per row (B): sum (or mean, `average`) over labelled positions of log p(label | prefix).
at::Tensor sequence_log_probs(const at::Tensor& logits, const at::Tensor& labels,
                              bool average = false);

struct VlmLoadOptions {
  bool apply_adapter = true;             // load the PEFT adapter of the checkpoint, if any
  bool merge_adapter = true;             // and merge it into the weights (free at inference)
  std::optional<bool> drop_first_patch;  // override the config (TinyLLaVA compatibility)
};

struct VlmSaveOptions {
  at::ScalarType dtype = at::kFloat;  // kFloat, kHalf or kBFloat16
  // true: LoRA merged into the written weights (no adapter files); false: base weights plus
  // adapter_config.json + adapter_model.safetensors (PEFT) in the same folder.
  bool merge_lora = false;
};

// One prompt: token ids with image_token_index where the image goes (or none).
struct VlmPrompt {
  std::vector<int> ids;
  at::Tensor pixel_values;  // (3, H, W); undefined for text-only prompts
};

class Vlm : public torch::nn::Module {
 public:
  // Random weights (normal 0.02, deterministic for a seed).
  explicit Vlm(const VlmConfig& config, std::uint64_t seed = 0);
  // A TinyLLaVA-style checkpoint folder (model/checkpoint.h finds its parts), in eval mode.
  // Errors are InputError naming the file and tensor (missing, wrong shape, bad config). The
  // config is checked against the safetensors headers before anything is allocated
  // (check_checkpoint_tensors: every tensor present with the implied shape, none unexpected);
  // NaN / inf weights are refused by tensor name.
  static std::shared_ptr<Vlm> load(const std::string& dir, const VlmLoadOptions& options = {});
  // Loads weights into this model: a file's tensor NAME is the parameter prefix + NAME (merged
  // TinyLLaVA names, see model/checkpoint.h). Every parameter must be present with its exact
  // shape and finite values; extra tensors are not looked at here (load() refuses those that
  // are not ignorable_extra_tensor). `where` names the checkpoint for errors.
  struct WeightSource {
    std::shared_ptr<SafetensorsFile> file;
    std::string prefix;
  };
  void load_weights(const std::vector<WeightSource>& sources, const std::string& where);

  const VlmConfig& config() const { return config_; }
  VisionTower& vision_tower() const { return *vision_; }
  Projector& projector() const { return *projector_; }
  LanguageModel& language_model() const { return *lm_; }

  // Pixel values (3, H, W) float for an RGB frame, as the tower's processor makes them.
  at::Tensor pixel_values(const Image& image) const;
  // (B, 3, H, W) -> projected image tokens (B, N, lm hidden).
  at::Tensor encode_images(const at::Tensor& pixel_values) const;
  // Embeddings (T', C) of one prompt: ids with the placeholder replaced by `image_tokens`
  // (N, C) (undefined: the ids must have no placeholder). Throws std::invalid_argument on more
  // than one placeholder, or a placeholder without image.
  at::Tensor embed_prompt(const std::vector<int>& ids, const at::Tensor& image_tokens) const;

  VlmOutput forward(const VlmBatch& batch) const;

  // Batched generation (left padding). `encode_ms` receives the image-encoding time.
  std::vector<GenerationResult> generate(const std::vector<VlmPrompt>& prompts,
                                         const GenerationOptions& options,
                                         GenerationStats* stats = nullptr,
                                         double* encode_ms = nullptr) const;
  int eos_id() const { return config_.lm.eos_token_id; }

  // Parameter groups for the optimiser (LoRA parameters are in lora_parameters() only).
  std::vector<at::Tensor> projector_parameters() const;
  std::vector<at::Tensor> vision_parameters() const;
  std::vector<at::Tensor> lm_parameters() const;
  std::vector<at::Tensor> lora_parameters() const;
  // requires_grad on each group; everything else is frozen.
  void set_trainable(bool projector, bool vision, bool lm, bool lora);

  // LoRA on the language model's linear layers (TinyLLaVA adapts the LM only). Returns the number
  // of adapted layers.
  int add_lora(const LoraConfig& config);
  const std::optional<LoraConfig>& lora_config() const { return lora_; }
  void merge_lora();
  void unmerge_lora();

  // Writes config.json and model.safetensors (TinyLLaVA merged layout), plus the PEFT adapter
  // files when the model has an unmerged adapter and !merge_lora. Tokenizer files are the
  // caller's (the model does not own a tokenizer).
  void save_checkpoint(const std::string& dir, const VlmSaveOptions& options = {});

 private:
  VlmConfig config_;
  std::shared_ptr<VisionTower> vision_;
  std::shared_ptr<Projector> projector_;
  std::shared_ptr<LanguageModel> lm_;
  std::optional<LoraConfig> lora_;
};

}  // namespace socnav::model
