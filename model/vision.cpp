#include "model/vision.h"

#include <cmath>

#include "model/layers.h"
#include "model/lora.h"
#include "common/input_error.h"

namespace socnav::model {
namespace {

using Module = torch::nn::Module;

// A plain container whose only job is to give its children a name prefix.
std::shared_ptr<Module> group(Module& parent, const std::string& name) {
  return parent.register_module(name, std::make_shared<Module>());
}

}  // namespace

// One pre-LN transformer block: x + attn(norm1(x)) [* ls1], then + mlp(norm2(x)) [* ls2].
class VitLayer : public Module {
 public:
  explicit VitLayer(const VisionConfig& c)
      : heads_(c.num_heads), act_(parse_activation(c.hidden_act, "vision config")) {
    const int64_t h = c.hidden_size;
    const bool dino = c.arch == VisionArch::kDinov2;
    auto make_norm = [&](Module& parent, const char* name) {
      return parent.register_module(name, std::make_shared<Norm>(h, false, true, c.layer_norm_eps));
    };
    auto make_linear = [&](Module& parent, const char* name, int64_t in, int64_t out, bool bias) {
      return parent.register_module(name, std::make_shared<Linear>(in, out, bias));
    };
    if (dino) {
      norm1_ = make_norm(*this, "norm1");
      auto attn = group(*this, "attention");
      auto self = group(*attn, "attention");
      q_ = make_linear(*self, "query", h, h, c.qkv_bias);
      k_ = make_linear(*self, "key", h, h, c.qkv_bias);
      v_ = make_linear(*self, "value", h, h, c.qkv_bias);
      o_ = make_linear(*group(*attn, "output"), "dense", h, h, true);
      ls1_ = group(*this, "layer_scale1")->register_parameter("lambda1", at::ones({h}));
      norm2_ = make_norm(*this, "norm2");
      auto mlp = group(*this, "mlp");
      fc1_ = make_linear(*mlp, "fc1", h, c.intermediate_size, true);
      fc2_ = make_linear(*mlp, "fc2", c.intermediate_size, h, true);
      ls2_ = group(*this, "layer_scale2")->register_parameter("lambda1", at::ones({h}));
    } else {
      norm1_ = make_norm(*this, "layer_norm1");
      auto attn = group(*this, "self_attn");
      q_ = make_linear(*attn, "q_proj", h, h, true);
      k_ = make_linear(*attn, "k_proj", h, h, true);
      v_ = make_linear(*attn, "v_proj", h, h, true);
      o_ = make_linear(*attn, "out_proj", h, h, true);
      norm2_ = make_norm(*this, "layer_norm2");
      auto mlp = group(*this, "mlp");
      fc1_ = make_linear(*mlp, "fc1", h, c.intermediate_size, true);
      fc2_ = make_linear(*mlp, "fc2", c.intermediate_size, h, true);
    }
  }

  at::Tensor forward(const at::Tensor& x) const {
    const int64_t b = x.size(0), t = x.size(1), c = x.size(2), d = c / heads_;
    at::Tensor h = norm1_->forward(x);
    auto split = [&](const at::Tensor& y) { return y.view({b, t, heads_, d}).transpose(1, 2); };
    at::Tensor a = attention(split(q_->forward(h)), split(k_->forward(h)), split(v_->forward(h)),
                             {}, 1.0 / std::sqrt(static_cast<double>(d)));
    a = o_->forward(a.transpose(1, 2).reshape({b, t, c}));
    if (ls1_.defined()) a = a * ls1_;
    at::Tensor y = a + x;
    at::Tensor m = fc2_->forward(activate(fc1_->forward(norm2_->forward(y)), act_));
    if (ls2_.defined()) m = m * ls2_;
    return m + y;
  }

 private:
  int64_t heads_;
  Activation act_;
  std::shared_ptr<Norm> norm1_, norm2_;
  std::shared_ptr<Linear> q_, k_, v_, o_, fc1_, fc2_;
  at::Tensor ls1_, ls2_;
};

VisionTower::VisionTower(const VisionConfig& c, int layers) : config_(c), layers_(layers) {
  if (layers < 0 || layers > c.num_layers)
    throw std::invalid_argument("VisionTower: layers outside [0, num_layers]");
  const int64_t h = c.hidden_size, p = c.patch_size;
  std::shared_ptr<Module> root, embed, encoder, layer_list;
  if (c.arch == VisionArch::kDinov2) {
    embed = group(*this, "embeddings");
    cls_ = embed->register_parameter("cls_token", at::zeros({1, 1, h}));
    position_ =
        embed->register_parameter("position_embeddings", at::zeros({1, c.num_positions(), h}));
    auto proj = group(*group(*embed, "patch_embeddings"), "projection");
    patch_weight_ = proj->register_parameter("weight", at::zeros({h, c.num_channels, p, p}));
    patch_bias_ = proj->register_parameter("bias", at::zeros({h}));
    layer_list = group(*group(*this, "encoder"), "layer");
  } else {
    root = group(*this, "vision_model");
    embed = group(*root, "embeddings");
    const bool clip = c.arch == VisionArch::kClip;
    if (clip) cls_ = embed->register_parameter("class_embedding", at::zeros({h}));
    auto patch = group(*embed, "patch_embedding");
    patch_weight_ = patch->register_parameter("weight", at::zeros({h, c.num_channels, p, p}));
    if (!clip) patch_bias_ = patch->register_parameter("bias", at::zeros({h}));
    position_ = group(*embed, "position_embedding")
                    ->register_parameter("weight", at::zeros({c.num_positions(), h}));
    if (clip)
      pre_norm_ = root->register_module("pre_layrnorm",
                                        std::make_shared<Norm>(h, false, true, c.layer_norm_eps));
    layer_list = group(*group(*root, "encoder"), "layers");
  }
  for (int i = 0; i < layers; ++i)
    blocks_.push_back(
        layer_list->register_module(std::to_string(i), std::make_shared<VitLayer>(c)));
}

at::Tensor VisionTower::embeddings(const at::Tensor& pixels) const {
  if (pixels.dim() != 4 || pixels.size(1) != config_.num_channels)
    throw std::invalid_argument("VisionTower: pixel values must be (B, " +
                                std::to_string(config_.num_channels) + ", H, W)");
  const int64_t b = pixels.size(0), p = config_.patch_size;
  const int64_t gh = pixels.size(2) / p, gw = pixels.size(3) / p;         // the conv floors
  at::Tensor x = at::conv2d(pixels, patch_weight_, patch_bias_, {p, p});  // (B, hidden, gh, gw)
  x = x.flatten(2).transpose(1, 2);                                       // (B, N, hidden)
  const int64_t hidden = x.size(2);
  switch (config_.arch) {
    case VisionArch::kSiglip:
      if (gh * gw != position_.size(0))
        throw std::invalid_argument("SigLIP: the input grid differs from the position table");
      return x + position_.unsqueeze(0);
    case VisionArch::kClip: {
      if (gh * gw + 1 != position_.size(0))
        throw std::invalid_argument("CLIP: the input grid differs from the position table");
      x = at::cat({cls_.view({1, 1, hidden}).expand({b, 1, hidden}), x}, 1) +
          position_.unsqueeze(0);
      return pre_norm_->forward(x);
    }
    case VisionArch::kDinov2: {
      x = at::cat({cls_.expand({b, 1, hidden}), x}, 1);
      at::Tensor pos = position_;
      const int64_t table = position_.size(1) - 1;
      if (table != gh * gw || gh != gw) {
        // HF Dinov2Embeddings.interpolate_pos_encoding: bicubic, align_corners=False, float32.
        const int64_t side = static_cast<int64_t>(std::sqrt(static_cast<double>(table)));
        at::Tensor grid =
            position_.narrow(1, 1, table).reshape({1, side, side, hidden}).permute({0, 3, 1, 2});
        grid = at::upsample_bicubic2d(grid.to(at::kFloat), {gh, gw}, /*align_corners=*/false);
        grid = grid.permute({0, 2, 3, 1}).reshape({1, gh * gw, hidden});
        pos = at::cat({position_.narrow(1, 0, 1), grid.to(position_.scalar_type())}, 1);
      }
      return x + pos;
    }
  }
  return x;
}

at::Tensor VisionTower::forward(const at::Tensor& pixels) const {
  at::Tensor x = embeddings(pixels);
  for (const auto& block : blocks_) x = block->forward(x);
  return x;
}

at::Tensor select_image_features(const at::Tensor& hidden, const VlmConfig& config) {
  const bool has_cls = config.vision.has_cls();
  if (has_cls && config.vision_feature_select_strategy == "patch")
    return hidden.narrow(1, 1, hidden.size(1) - 1);
  if (!has_cls && config.drop_first_patch) return hidden.narrow(1, 1, hidden.size(1) - 1);
  return hidden;
}

}  // namespace socnav::model
