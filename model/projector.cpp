#include "model/projector.h"

#include "model/lora.h"

namespace socnav::model {

Projector::Projector(const ProjectorConfig& c) : config_(c) {
  const int depth = c.mlp_depth();
  if (c.type == "identity") return;
  if (c.type == "linear") {
    Linear init(c.in_features, c.out_features, true);  // nn.Linear's default initialisation
    weight_ = register_parameter("weight", init.weight().detach().clone());
    bias_ = register_parameter("bias", init.bias().detach().clone());
    return;
  }
  for (int i = 0; i < depth; ++i)
    mlp_.push_back(register_module(
        std::to_string(2 * i),
        std::make_shared<Linear>(i == 0 ? c.in_features : c.out_features, c.out_features, true)));
}

at::Tensor Projector::forward(const at::Tensor& x) const {
  if (config_.type == "identity") return x;
  if (config_.type == "linear") return at::linear(x, weight_, bias_);
  at::Tensor y = mlp_[0]->forward(x);
  for (size_t i = 1; i < mlp_.size(); ++i) y = mlp_[i]->forward(at::gelu(y));
  return y;
}

}  // namespace socnav::model
