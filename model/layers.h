#pragma once
// Building blocks shared by the vision towers and the language models: activations by their
// Hugging Face names, LayerNorm / RMSNorm, rotary position embeddings (full and partial),
// attention as matmul + softmax (libtorch 1.13 has no fused kernel) with grouped-query heads and a
// boolean mask, and small parameter-holding modules whose parameter names match HF's.
// Shapes: B batch, T tokens, H heads, D head dim, C channels / model width.
// Loading replaces parameter values in place (Tensor::set_data), so modules keep their
// parameters as members and never look them up by name on the hot path.
#include <ATen/ATen.h>
#include <torch/nn/module.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace socnav::model {

// "gelu" (erf), "gelu_new" and "gelu_pytorch_tanh" (tanh approximation; gelu_new is HF's explicit
// formula), "quick_gelu" (x * sigmoid(1.702 x)), "silu", "relu".
enum class Activation { kGelu, kGeluNew, kGeluTanh, kQuickGelu, kSilu, kRelu };
Activation parse_activation(const std::string& name, const std::string& where);
at::Tensor activate(const at::Tensor& x, Activation act);

// Normalisation over the last dimension (computed in float32, as HF does).
at::Tensor layer_norm(const at::Tensor& x, const at::Tensor& weight, const at::Tensor& bias,
                      double eps);
at::Tensor rms_norm(const at::Tensor& x, const at::Tensor& weight, double eps);

// Rotary embeddings (HF "rotate_half" convention: the rotated dims are split in two halves).
// cos/sin for positions (B, T) -> each (B, 1, T, rotary_dim), float32.
struct RotaryTables {
  at::Tensor cos, sin;
};
RotaryTables rotary_tables(const at::Tensor& positions, int rotary_dim, double theta);
// Rotates the first rotary_dim dims of x (B, H, T, D) and passes the rest through.
at::Tensor apply_rotary(const at::Tensor& x, const RotaryTables& tables);

// Scaled dot-product attention. q (B, H, Tq, D); k, v (B, Hkv, Tk, D) with H a multiple of Hkv
// (query head h uses kv head h / (H / Hkv), as HF repeat_kv); allowed (B, 1, Tq, Tk) bool, or
// undefined for "attend to every key". Returns (B, H, Tq, D).
at::Tensor attention(const at::Tensor& q, const at::Tensor& k, const at::Tensor& v,
                     const at::Tensor& allowed, double scale);

// A causal mask (B, 1, T, past + T) from key validity (B, past + T) (undefined: every key real).
// Returns undefined when nothing needs masking (T == 1 and every key real).
at::Tensor causal_mask(int64_t batch, int64_t past, int64_t t, const at::Tensor& key_valid);

// --- modules ---------------------------------------------------------------------------------

// LayerNorm (weight, optional bias) or RMSNorm (weight only), parameter names as HF.
class Norm : public torch::nn::Module {
 public:
  Norm(int64_t dim, bool rms, bool bias, double eps);
  at::Tensor forward(const at::Tensor& x) const;

 private:
  bool rms_;
  double eps_;
  at::Tensor weight_, bias_;
};

// A module holding one parameter under a given name (embeddings, class tokens, layer scales).
class ParamHolder : public torch::nn::Module {
 public:
  ParamHolder(const std::string& name, at::Tensor value);
  const at::Tensor& value() const { return value_; }

 private:
  at::Tensor value_;
};

// Children registered as "0", "1", ... so parameter names read "layers.3.mlp.fc1.weight".
template <typename T>
class ModuleVector : public torch::nn::Module {
 public:
  void push_back(std::shared_ptr<T> m) {
    items_.push_back(register_module(std::to_string(items_.size()), std::move(m)));
  }
  size_t size() const { return items_.size(); }
  T& operator[](size_t i) const { return *items_[i]; }

 private:
  std::vector<std::shared_ptr<T>> items_;
};

// Deterministic initialisation: a CPU generator seeded per tensor from (seed, tensor name), so
// adding a parameter never changes another's values.
void init_normal(at::Tensor& t, double stddev, std::uint64_t seed, const std::string& name);
void init_uniform(at::Tensor& t, double bound, std::uint64_t seed, const std::string& name);
// Initialises every parameter of `module`: matrices and embeddings N(0, stddev), norm weights 1,
// biases 0, names ending "lambda1" (layer scale) to `layer_scale`, lora_B 0.
void init_module(torch::nn::Module& module, double stddev, std::uint64_t seed,
                 double layer_scale = 1.0);

}  // namespace socnav::model
