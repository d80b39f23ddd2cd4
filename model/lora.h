#pragma once
// Linear layers and LoRA (Hu et al. 2021, as Hugging Face PEFT implements it):
//   y = x W^T + b + dropout(x) A^T B^T * scaling,  A (r x in) Kaiming-uniform, B (out x r) zero,
//   scaling = alpha / r (alpha / sqrt(r) with use_rslora).
// Every linear layer of the towers, projector and language models is a model::Linear, so LoRA
// can wrap any set of them by name. Parameter names follow PEFT's saved adapters: a layer
// "x.q_proj" gains "x.q_proj.lora_A.weight" and "x.q_proj.lora_B.weight"; adapter folders are
// PEFT's (adapter_config.json + adapter_model.safetensors, keys "base_model.model.<path>...").
#include <ATen/ATen.h>
#include <torch/nn/module.h>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace socnav::model {

struct LoraConfig {
  int r = 64;
  double alpha = 16;
  double dropout = 0.05;  // on the adapter's input, training mode only
  // A layer matches when its name (path) equals an entry or ends in "." + entry; "all-linear"
  // matches every Linear under the root the adapter is added to.
  std::vector<std::string> target_modules = {"q_proj", "k_proj", "v_proj", "dense", "fc1", "fc2"};
  bool use_rslora = false;
  std::uint64_t seed = 0;  // lora_A initialisation
  double scaling() const;
  void validate(const std::string& where) const;  // InputError on r <= 0, dropout outside [0,1)
};

class Linear : public torch::nn::Module {
 public:
  Linear(int64_t in_features, int64_t out_features, bool bias);
  at::Tensor forward(const at::Tensor& x) const;

  int64_t in_features() const { return weight_.size(1); }
  int64_t out_features() const { return weight_.size(0); }
  const at::Tensor& weight() const { return weight_; }
  const at::Tensor& bias() const { return bias_; }  // undefined when the layer has none

  // Registers lora_A / lora_B (A seeded from `seed` and `name`). Throws if one exists already.
  void add_lora(int r, double scaling, double dropout, std::uint64_t seed, const std::string& name);
  void remove_lora();  // unmerges first when merged
  bool has_lora() const { return lora_a_.defined(); }
  bool merged() const { return merged_; }
  // W += scaling * B A (the adapter then costs nothing at inference) / W -= scaling * B A.
  void merge();
  void unmerge();
  const at::Tensor& lora_a() const { return lora_a_; }  // (r, in)
  const at::Tensor& lora_b() const { return lora_b_; }  // (out, r)
  double lora_scaling() const { return scaling_; }

 private:
  at::Tensor weight_, bias_;
  at::Tensor lora_a_, lora_b_;
  std::shared_ptr<torch::nn::Module> lora_a_holder_, lora_b_holder_;
  double scaling_ = 0, dropout_ = 0;
  bool merged_ = false;
};

// Every Linear under `root` with its path ("model.layers.0.self_attn.q_proj"), in module order.
std::vector<std::pair<std::string, std::shared_ptr<Linear>>> named_linears(torch::nn::Module& root);

// Adds an adapter to each matching Linear under `root`; returns how many. Throws
// std::invalid_argument when nothing matches (a typo in target_modules must not pass silently).
int add_lora(torch::nn::Module& root, const LoraConfig& config);
void remove_lora(torch::nn::Module& root);
void merge_lora(torch::nn::Module& root);
void unmerge_lora(torch::nn::Module& root);
std::vector<at::Tensor> lora_parameters(torch::nn::Module& root);

// PEFT adapter folders. `key_prefix` is the path of `root` inside the model the adapter belongs
// to, after PEFT's "base_model.model." (e.g. "language_model." when root is the LM of a TinyLLaVA
// model); saving writes F32 (or `dtype`) tensors with PEFT key names.
void save_lora_adapter(const std::string& dir, torch::nn::Module& root, const LoraConfig& config,
                       const std::string& key_prefix, at::ScalarType dtype = at::kFloat);
// Reads adapter_config.json (peft_type LORA; r, lora_alpha, lora_dropout, target_modules,
// use_rslora). Unsupported PEFT features (DoRA, rank/alpha patterns, fan_in_fan_out, bias
// training) are refused with an InputError naming the key.
LoraConfig read_lora_config(const std::string& dir);
// Adds adapters to the layers named by the adapter file and loads A and B. A key names its layer
// as "base_model.model." + key_prefix + path; keys without key_prefix are accepted too (an
// adapter trained on the bare language model). Errors name the file and tensor: unknown layer,
// wrong shape, a lora_A without lora_B. Returns the config read.
LoraConfig load_lora_adapter(const std::string& dir, torch::nn::Module& root,
                             const std::string& key_prefix);

}  // namespace socnav::model
