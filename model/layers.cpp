#include "model/layers.h"

#include <cmath>
#include <limits>

#include "common/input_error.h"
#include "common/rng.h"

namespace socnav::model {

Activation parse_activation(const std::string& name, const std::string& where) {
  if (name == "gelu") return Activation::kGelu;
  if (name == "gelu_new" || name == "gelu_fast") return Activation::kGeluNew;
  if (name == "gelu_pytorch_tanh") return Activation::kGeluTanh;
  if (name == "quick_gelu") return Activation::kQuickGelu;
  if (name == "silu" || name == "swish") return Activation::kSilu;
  if (name == "relu") return Activation::kRelu;
  throw InputError({where, 0, 0}, "hidden_act \"" + name +
                                      "\" is not supported (known: gelu, gelu_new, "
                                      "gelu_pytorch_tanh, quick_gelu, silu, relu)");
}

at::Tensor activate(const at::Tensor& x, Activation act) {
  switch (act) {
    case Activation::kGelu:
      return at::gelu(x);
    case Activation::kGeluTanh:  // torch gelu(approximate="tanh"): the same function as gelu_new
    case Activation::kGeluNew: {
      // HF NewGELUActivation 0.5 x (1 + tanh(k (x + 0.044715 x^3))), written as the identical
      // x * sigmoid(2k x (1 + 0.044715 x^2)): this libtorch's tanh (and tanh-GELU) kernels are
      // ~4x slower than its sigmoid.
      const double k2 = 2.0 * std::sqrt(2.0 / M_PI);
      return x * at::sigmoid(x * (x * x * (k2 * 0.044715) + k2));
    }
    case Activation::kQuickGelu:
      return x * at::sigmoid(1.702 * x);
    case Activation::kSilu:
      return at::silu(x);
    case Activation::kRelu:
      return at::relu(x);
  }
  return x;
}

at::Tensor layer_norm(const at::Tensor& x, const at::Tensor& weight, const at::Tensor& bias,
                      double eps) {
  return at::layer_norm(x, {x.size(-1)}, weight, bias, eps);
}

at::Tensor rms_norm(const at::Tensor& x, const at::Tensor& weight, double eps) {
  at::Tensor h = x.to(at::kFloat);
  at::Tensor variance = h.pow(2).mean(-1, /*keepdim=*/true);
  h = h * at::rsqrt(variance + eps);
  return weight * h.to(x.scalar_type());
}

RotaryTables rotary_tables(const at::Tensor& positions, int rotary_dim, double theta) {
  // HF: inv_freq = 1 / theta ^ (arange(0, dim, 2) / dim), all in float32.
  at::Tensor exponent =
      at::arange(0, rotary_dim, 2, at::TensorOptions().dtype(at::kLong)).to(at::kFloat) /
      static_cast<double>(rotary_dim);
  at::Tensor inv_freq = 1.0 / at::pow(theta, exponent);  // (rot/2)
  at::Tensor freqs =
      positions.to(at::kFloat).unsqueeze(-1) * inv_freq.view({1, 1, -1});  // (B,T,rot/2)
  at::Tensor emb = at::cat({freqs, freqs}, -1).unsqueeze(1);               // (B,1,T,rot)
  return {emb.cos(), emb.sin()};
}

at::Tensor apply_rotary(const at::Tensor& x, const RotaryTables& t) {
  const int64_t rot = t.cos.size(-1), d = x.size(-1);
  at::Tensor xr = rot == d ? x : x.narrow(-1, 0, rot);
  at::Tensor x1 = xr.narrow(-1, 0, rot / 2), x2 = xr.narrow(-1, rot / 2, rot / 2);
  at::Tensor rotated = at::cat({-x2, x1}, -1);
  at::Tensor out = xr * t.cos + rotated * t.sin;
  if (rot == d) return out;
  return at::cat({out, x.narrow(-1, rot, d - rot)}, -1);
}

at::Tensor attention(const at::Tensor& q, const at::Tensor& k, const at::Tensor& v,
                     const at::Tensor& masked, double scale) {
  const int64_t b = q.size(0), h = q.size(1), tq = q.size(2), d = q.size(3);
  const int64_t hkv = k.size(1), tk = k.size(2), groups = h / hkv;
  // Group the query heads that share a kv head, so k and v are never repeated in memory.
  at::Tensor qg = q.reshape({b, hkv, groups * tq, d});
  at::Tensor scores = at::matmul(qg, k.transpose(-2, -1));  // (B, Hkv, G*Tq, Tk)
  scores.mul_(scale);
  if (masked.defined())
    scores.view({b, hkv, groups, tq, tk})
        .masked_fill_(masked.view({b, 1, 1, tq, tk}), std::numeric_limits<float>::lowest());
  at::Tensor probs = at::softmax(scores, -1);
  return at::matmul(probs, v).view({b, h, tq, d});
}

at::Tensor causal_mask(int64_t batch, int64_t past, int64_t t, const at::Tensor& key_valid) {
  if (!key_valid.defined() && t == 1) return {};
  const int64_t total = past + t;
  auto opts = at::TensorOptions().dtype(at::kLong);
  at::Tensor qi = at::arange(past, total, opts).view({t, 1});
  at::Tensor kj = at::arange(0, total, opts).view({1, total});
  at::Tensor masked = (kj > qi).view({1, 1, t, total});  // future keys
  if (key_valid.defined())
    masked = masked.logical_or(key_valid.logical_not().view({batch, 1, 1, total}));
  return masked.expand({batch, 1, t, total}).contiguous();
}

// ---------------------------------------------------------------------------------------------
Norm::Norm(int64_t dim, bool rms, bool bias, double eps) : rms_(rms), eps_(eps) {
  weight_ = register_parameter("weight", at::ones({dim}));
  if (bias && !rms) bias_ = register_parameter("bias", at::zeros({dim}));
}

at::Tensor Norm::forward(const at::Tensor& x) const {
  if (rms_) return rms_norm(x, weight_, eps_);
  return layer_norm(x, weight_, bias_, eps_);
}

ParamHolder::ParamHolder(const std::string& name, at::Tensor value) {
  value_ = register_parameter(name, std::move(value));
}

// ---------------------------------------------------------------------------------------------
namespace {

at::Generator generator_for(std::uint64_t seed, const std::string& name) {
  return at::detail::createCPUGenerator(derive_seed(seed, name));
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

void init_normal(at::Tensor& t, double stddev, std::uint64_t seed, const std::string& name) {
  at::NoGradGuard no_grad;
  t.normal_(0.0, stddev, generator_for(seed, name));
}

void init_uniform(at::Tensor& t, double bound, std::uint64_t seed, const std::string& name) {
  at::NoGradGuard no_grad;
  t.uniform_(-bound, bound, generator_for(seed, name));
}

void init_module(torch::nn::Module& module, double stddev, std::uint64_t seed, double layer_scale) {
  at::NoGradGuard no_grad;
  for (auto& item : module.named_parameters()) {
    const std::string& name = item.key();
    at::Tensor& p = item.value();
    if (name.find("lora_B") != std::string::npos || ends_with(name, "bias")) {
      p.zero_();
    } else if (name.find("lora_A") != std::string::npos) {
      init_uniform(p, 1.0 / std::sqrt(static_cast<double>(p.size(1))), seed, name);
    } else if (ends_with(name, "lambda1")) {
      p.fill_(layer_scale);
    } else if (p.dim() == 1 && ends_with(name, "weight")) {
      p.fill_(1.0);  // norm scale
    } else {
      init_normal(p, stddev, seed, name);
    }
  }
}

}  // namespace socnav::model
