#include "model/language_model.h"

#include <cmath>

#include "model/kv_cache.h"
#include "model/layers.h"
#include "model/lora.h"

namespace socnav::model {
namespace {

using Module = torch::nn::Module;

std::shared_ptr<Module> group(Module& parent, const std::string& name) {
  return parent.register_module(name, std::make_shared<Module>());
}

std::shared_ptr<Linear> linear(Module& parent, const char* name, int64_t in, int64_t out,
                               bool bias) {
  return parent.register_module(name, std::make_shared<Linear>(in, out, bias));
}

}  // namespace

class DecoderLayer : public Module {
 public:
  explicit DecoderLayer(const LmConfig& c)
      : c_(c), act_(parse_activation(c.hidden_act, "language model config")) {
    const int64_t h = c.hidden_size, q = int64_t{c.num_heads} * c.head_dim,
                  kv = int64_t{c.num_kv_heads} * c.head_dim;
    auto norm = [&](const char* name) {
      return register_module(name, std::make_shared<Norm>(h, c.rms_norm(), true, c.norm_eps));
    };
    input_norm_ = norm("input_layernorm");
    auto attn = group(*this, "self_attn");
    q_ = linear(*attn, "q_proj", h, q, c.qkv_bias);
    k_ = linear(*attn, "k_proj", h, kv, c.qkv_bias);
    v_ = linear(*attn, "v_proj", h, kv, c.qkv_bias);
    o_ = linear(*attn, c.arch == LmArch::kPhi ? "dense" : "o_proj", q, h, c.o_bias);
    auto mlp = group(*this, "mlp");
    if (c.gated_mlp()) {
      gate_ = linear(*mlp, "gate_proj", h, c.intermediate_size, c.mlp_bias);
      up_ = linear(*mlp, "up_proj", h, c.intermediate_size, c.mlp_bias);
      down_ = linear(*mlp, "down_proj", c.intermediate_size, h, c.mlp_bias);
    } else {
      up_ = linear(*mlp, "fc1", h, c.intermediate_size, c.mlp_bias);
      down_ = linear(*mlp, "fc2", c.intermediate_size, h, c.mlp_bias);
    }
    if (!c.parallel_residual) post_norm_ = norm("post_attention_layernorm");
  }

  at::Tensor forward(const at::Tensor& x, const RotaryTables& rotary, const at::Tensor& masked,
                     KvCache* cache, int index) const {
    at::Tensor h = input_norm_->forward(x);
    at::Tensor a = attend(h, rotary, masked, cache, index);
    if (c_.parallel_residual) {
      at::Tensor m = mlp(h);
      if (c_.resid_dropout > 0 && is_training()) {
        a = at::dropout(a, c_.resid_dropout, true);
        m = at::dropout(m, c_.resid_dropout, true);
      }
      // HF orders the sums differently (Phi: attn + mlp + x; StableLM: x + attn + mlp).
      return c_.arch == LmArch::kPhi ? a + m + x : x + a + m;
    }
    at::Tensor y = x + a;
    return y + mlp(post_norm_->forward(y));
  }

 private:
  at::Tensor attend(const at::Tensor& h, const RotaryTables& rotary, const at::Tensor& masked,
                    KvCache* cache, int index) const {
    const int64_t b = h.size(0), t = h.size(1), d = c_.head_dim;
    auto heads = [&](const at::Tensor& y, int64_t n) {
      return y.view({b, t, n, d}).transpose(1, 2);
    };
    at::Tensor q = apply_rotary(heads(q_->forward(h), c_.num_heads), rotary);
    at::Tensor k = apply_rotary(heads(k_->forward(h), c_.num_kv_heads), rotary);
    at::Tensor v = heads(v_->forward(h), c_.num_kv_heads);
    if (cache) std::tie(k, v) = cache->append(index, k, v);
    at::Tensor o = attention(q, k, v, masked, 1.0 / std::sqrt(static_cast<double>(d)));
    return o_->forward(o.transpose(1, 2).reshape({b, t, int64_t{c_.num_heads} * d}));
  }

  at::Tensor mlp(const at::Tensor& h) const {
    if (gate_) return down_->forward(activate(gate_->forward(h), act_) * up_->forward(h));
    return down_->forward(activate(up_->forward(h), act_));
  }

  const LmConfig& c_;
  Activation act_;
  std::shared_ptr<Norm> input_norm_, post_norm_;
  std::shared_ptr<Linear> q_, k_, v_, o_, gate_, up_, down_;
};

LanguageModel::LanguageModel(const LmConfig& c) : config_(c) {
  auto model = group(*this, "model");
  embed_ = group(*model, "embed_tokens")
               ->register_parameter("weight", at::zeros({c.vocab_size, c.hidden_size}));
  auto layers = group(*model, "layers");
  for (int i = 0; i < c.num_layers; ++i)
    layers_.push_back(
        layers->register_module(std::to_string(i), std::make_shared<DecoderLayer>(config_)));
  final_norm_ =
      model->register_module(c.arch == LmArch::kPhi ? "final_layernorm" : "norm",
                             std::make_shared<Norm>(c.hidden_size, c.rms_norm(), true, c.norm_eps));
  if (!c.tie_word_embeddings) {
    auto head = group(*this, "lm_head");
    lm_head_weight_ = head->register_parameter("weight", at::zeros({c.vocab_size, c.hidden_size}));
    if (c.lm_head_bias) lm_head_bias_ = head->register_parameter("bias", at::zeros({c.vocab_size}));
  }
}

at::Tensor LanguageModel::embed(const at::Tensor& ids) const { return at::embedding(embed_, ids); }

at::Tensor LanguageModel::forward(const at::Tensor& embeds, const at::Tensor& positions,
                                  const at::Tensor& key_valid, KvCache* cache) const {
  const int64_t b = embeds.size(0), t = embeds.size(1);
  const int64_t past = cache ? cache->length() : 0;
  RotaryTables rotary = rotary_tables(positions, config_.rotary_dim(), config_.rope_theta);
  at::Tensor masked = causal_mask(b, past, t, key_valid);
  at::Tensor x = embeds;
  for (size_t i = 0; i < layers_.size(); ++i)
    x = layers_[i]->forward(x, rotary, masked, cache, static_cast<int>(i));
  if (cache) cache->commit(t);
  return final_norm_->forward(x);
}

at::Tensor LanguageModel::logits(const at::Tensor& hidden) const {
  const at::Tensor& w = config_.tie_word_embeddings ? embed_ : lm_head_weight_;
  if (hidden.numel() == w.size(1)) {  // one position: gemv (see Linear::forward)
    at::Tensor flat = hidden.reshape({-1});
    at::Tensor y = lm_head_bias_.defined() ? at::addmv(lm_head_bias_, w, flat) : at::mv(w, flat);
    std::vector<int64_t> shape = hidden.sizes().vec();
    shape.back() = w.size(0);
    return y.view(shape);
  }
  return at::linear(hidden, w, lm_head_bias_);
}

KvCache LanguageModel::make_cache(int64_t batch, int64_t capacity) const {
  return KvCache(config_.num_layers, batch, config_.num_kv_heads, config_.head_dim, capacity);
}

}  // namespace socnav::model
