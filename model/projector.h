#pragma once
// The projector ("connector" in TinyLLaVA) from vision width to LM width:
//   mlpNx_gelu: Linear(in, out), then N-1 times (GELU, Linear(out, out)); children "0", "2", ...
//               as nn.Sequential numbers them (TinyLLaVA "connector._connector.0.weight").
//   linear:     one Linear, parameters "weight" / "bias" directly (TinyLLaVA LinearConnector).
//   identity:   no parameters (widths must match).
#include <ATen/ATen.h>
#include <torch/nn/module.h>

#include <memory>
#include <vector>

#include "model/config.h"

namespace socnav::model {

class Linear;

class Projector : public torch::nn::Module {
 public:
  explicit Projector(const ProjectorConfig& config);
  const ProjectorConfig& config() const { return config_; }
  at::Tensor forward(const at::Tensor& features) const;  // (B, N, in) -> (B, N, out)

 private:
  ProjectorConfig config_;
  std::vector<std::shared_ptr<Linear>> mlp_;
  at::Tensor weight_, bias_;  // linear
};

}  // namespace socnav::model
