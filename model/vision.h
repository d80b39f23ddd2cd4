#pragma once
// Vision towers (pre-LN ViTs) with Hugging Face parameter names, so a real checkpoint loads:
//   SigLIP  (SiglipVisionModel): "vision_model.embeddings.patch_embedding.*", learned position
//           table, no CLS token, encoder "vision_model.encoder.layers.N.{layer_norm1,
//           self_attn.{q,k,v,out}_proj, layer_norm2, mlp.fc1, mlp.fc2}", gelu_pytorch_tanh.
//   CLIP    (CLIPVisionModel): same encoder names, "embeddings.class_embedding", patch conv
//           without bias, "vision_model.pre_layrnorm" (sic), quick_gelu.
//   DINOv2  (Dinov2Model): "embeddings.{cls_token, position_embeddings,
//           patch_embeddings.projection}", "encoder.layer.N.{norm1, attention.attention.{query,
//           key,value}, attention.output.dense, layer_scale1.lambda1, norm2, mlp.fc1, mlp.fc2,
//           layer_scale2.lambda1}", exact GELU; the position table is bicubically interpolated
//           to the input grid as HF does.
// Only the encoder layers that the selected feature layer needs are built (features of layer -2
// never run the last layer); the post-layernorm and pooling head are not used, and their tensors
// in a checkpoint are ignored.
#include <ATen/ATen.h>
#include <torch/nn/module.h>

#include <memory>

#include "model/config.h"

namespace socnav::model {

class VitLayer;
class Norm;

class VisionTower : public torch::nn::Module {
 public:
  // `layers` encoder layers are built (0..config.num_layers).
  VisionTower(const VisionConfig& config, int layers);
  const VisionConfig& config() const { return config_; }
  int layers() const { return layers_; }

  // pixel_values (B, C, H, W) float -> HF hidden_states[layers()] (B, [1 +] N, hidden): the
  // output of the last built layer, CLS first for CLIP / DINOv2.
  at::Tensor forward(const at::Tensor& pixel_values) const;
  at::Tensor embeddings(const at::Tensor& pixel_values) const;  // hidden_states[0]

 private:
  VisionConfig config_;
  int layers_;
  std::vector<std::shared_ptr<VitLayer>> blocks_;
  at::Tensor patch_weight_, patch_bias_;  // (hidden, C, p, p), (hidden) or undefined
  at::Tensor position_;  // SigLIP/CLIP (positions, hidden); DINOv2 (1, positions, hidden)
  at::Tensor cls_;       // CLIP (hidden); DINOv2 (1, 1, hidden)
  std::shared_ptr<Norm> pre_norm_;  // CLIP pre_layrnorm
};

// Applies the feature selection to hidden states (B, T, hidden): drops the CLS token of CLIP /
// DINOv2 for strategy "patch"; for SigLIP keeps every patch unless drop_first_patch (TinyLLaVA).
at::Tensor select_image_features(const at::Tensor& hidden, const VlmConfig& config);

}  // namespace socnav::model
