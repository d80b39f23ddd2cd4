#pragma once
// Decoder-only language models with Hugging Face parameter names (so real checkpoints load):
//   Phi (PhiForCausalLM, Phi-2): one shared input_layernorm per block, attention and MLP in
//     parallel (out = attn + mlp + x), partial rotary, gelu_new, biases everywhere,
//     "model.layers.N.self_attn.{q,k,v}_proj", "self_attn.dense", "mlp.fc1/fc2",
//     "model.final_layernorm", "lm_head.{weight,bias}".
//   Llama (TinyLlama): RMSNorm, SwiGLU "mlp.{gate,up,down}_proj", full rotary, grouped-query
//     attention, "self_attn.o_proj", "post_attention_layernorm", "model.norm".
//   StableLM-2: as Llama with LayerNorm (weight and bias), partial rotary, optional q/k/v bias
//     and optional parallel residual.
// "model.embed_tokens.weight" everywhere; tied embeddings reuse it for the output layer.
#include <ATen/ATen.h>
#include <torch/nn/module.h>

#include <memory>
#include <vector>

#include "model/config.h"

namespace socnav::model {

class DecoderLayer;
class KvCache;
class Norm;
class Linear;

class LanguageModel : public torch::nn::Module {
 public:
  explicit LanguageModel(const LmConfig& config);
  const LmConfig& config() const { return config_; }

  at::Tensor embed(const at::Tensor& ids) const;  // (B, T) int64 -> (B, T, C)
  // Runs every layer over embeds (B, T, C) at positions (B, T) int64 and returns the final-normed
  // hidden states (B, T, C). key_valid (B, past + T) bool marks real tokens (undefined: all
  // real). With a cache the new keys/values are appended after its `past` tokens and committed;
  // without one the call sees only these T tokens (training).
  at::Tensor forward(const at::Tensor& embeds, const at::Tensor& positions,
                     const at::Tensor& key_valid, KvCache* cache) const;
  at::Tensor logits(const at::Tensor& hidden) const;  // (..., C) -> (..., V)

  // An empty cache for `batch` rows with room for `capacity` tokens.
  KvCache make_cache(int64_t batch, int64_t capacity) const;
  const at::Tensor& embedding_weight() const { return embed_; }

 private:
  LmConfig config_;
  at::Tensor embed_;  // (V, C)
  std::vector<std::shared_ptr<DecoderLayer>> layers_;
  std::shared_ptr<Norm> final_norm_;
  at::Tensor lm_head_weight_, lm_head_bias_;  // (V, C), (V) or undefined
};

}  // namespace socnav::model
