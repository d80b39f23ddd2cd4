#include "model/lora.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "model/layers.h"
#include "model/safetensors.h"
#include "common/input_error.h"

namespace socnav::model {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kAdapterConfig = "adapter_config.json";
constexpr const char* kAdapterWeights = "adapter_model.safetensors";
constexpr const char* kPeftPrefix = "base_model.model.";

bool matches_target(const std::string& path, const std::vector<std::string>& targets) {
  for (const auto& t : targets) {
    if (t == "all-linear" || path == t) return true;
    if (path.size() > t.size() && path.compare(path.size() - t.size(), t.size(), t) == 0 &&
        path[path.size() - t.size() - 1] == '.')
      return true;
  }
  return false;
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

double LoraConfig::scaling() const {
  return use_rslora ? alpha / std::sqrt(static_cast<double>(r)) : alpha / r;
}

void LoraConfig::validate(const std::string& where) const {
  if (r <= 0) throw InputError({where, 0, 0}, "lora r must be > 0, got " + std::to_string(r));
  if (!(dropout >= 0 && dropout < 1))
    throw InputError({where, 0, 0},
                     "lora dropout must be in [0, 1), got " + std::to_string(dropout));
  if (target_modules.empty()) throw InputError({where, 0, 0}, "lora target_modules is empty");
}

// ---------------------------------------------------------------------------------------------
Linear::Linear(int64_t in_features, int64_t out_features, bool bias) {
  weight_ = register_parameter("weight", at::empty({out_features, in_features}));
  if (bias) bias_ = register_parameter("bias", at::zeros({out_features}));
  // nn.Linear's default (Kaiming-uniform with a = sqrt(5)) bound; init_module overrides it.
  at::NoGradGuard no_grad;
  weight_.uniform_(-1.0 / std::sqrt(static_cast<double>(in_features)),
                   1.0 / std::sqrt(static_cast<double>(in_features)),
                   at::detail::createCPUGenerator(static_cast<std::uint64_t>(in_features) * 131 +
                                                  static_cast<std::uint64_t>(out_features)));
}

at::Tensor Linear::forward(const at::Tensor& x) const {
  at::Tensor y;
  if (x.numel() == weight_.size(1) && x.dim() >= 1) {
    // One row (a decode step): BLAS gemv streams W at memory bandwidth; gemm with m = 1 ran 3x
    // slower here (Phi-2 MLP: 4.6 vs 15 ms per call).
    at::Tensor flat = x.reshape({-1});
    y = bias_.defined() ? at::addmv(bias_, weight_, flat) : at::mv(weight_, flat);
    std::vector<int64_t> shape = x.sizes().vec();
    shape.back() = weight_.size(0);
    y = y.view(shape);
  } else {
    y = at::linear(x, weight_, bias_);
  }
  if (lora_a_.defined() && !merged_) {
    at::Tensor h = dropout_ > 0 && is_training() ? at::dropout(x, dropout_, true) : x;
    y = y + at::linear(at::linear(h, lora_a_), lora_b_) * scaling_;
  }
  return y;
}

void Linear::add_lora(int r, double scaling, double dropout, std::uint64_t seed,
                      const std::string& name) {
  if (has_lora()) throw std::logic_error("add_lora: " + name + " already has an adapter");
  lora_a_holder_ = register_module(
      "lora_A", std::make_shared<ParamHolder>("weight", at::empty({r, in_features()})));
  lora_b_holder_ = register_module(
      "lora_B", std::make_shared<ParamHolder>("weight", at::zeros({out_features(), r})));
  lora_a_ = lora_a_holder_->named_parameters()["weight"];
  lora_b_ = lora_b_holder_->named_parameters()["weight"];
  // PEFT: kaiming_uniform_(a = sqrt(5)) -> bound 1 / sqrt(in); B = 0 so the adapter starts at 0.
  init_uniform(lora_a_, 1.0 / std::sqrt(static_cast<double>(in_features())), seed,
               name + ".lora_A");
  scaling_ = scaling;
  dropout_ = dropout;
  merged_ = false;
}

void Linear::remove_lora() {
  if (!has_lora()) return;
  if (merged_) unmerge();
  unregister_module("lora_A");
  unregister_module("lora_B");
  lora_a_holder_.reset();
  lora_b_holder_.reset();
  lora_a_ = at::Tensor();
  lora_b_ = at::Tensor();
}

void Linear::merge() {
  if (!has_lora() || merged_) return;
  at::NoGradGuard no_grad;
  weight_.add_(at::matmul(lora_b_, lora_a_).to(weight_.scalar_type()), scaling_);
  merged_ = true;
}

void Linear::unmerge() {
  if (!has_lora() || !merged_) return;
  at::NoGradGuard no_grad;
  weight_.sub_(at::matmul(lora_b_, lora_a_).to(weight_.scalar_type()), scaling_);
  merged_ = false;
}

// ---------------------------------------------------------------------------------------------
std::vector<std::pair<std::string, std::shared_ptr<Linear>>> named_linears(
    torch::nn::Module& root) {
  std::vector<std::pair<std::string, std::shared_ptr<Linear>>> out;
  for (const auto& item : root.named_modules("", /*include_self=*/false))
    if (auto lin = std::dynamic_pointer_cast<Linear>(item.value()))
      out.emplace_back(item.key(), lin);
  return out;
}

int add_lora(torch::nn::Module& root, const LoraConfig& config) {
  config.validate("lora");
  int count = 0;
  for (auto& [path, lin] : named_linears(root)) {
    if (!matches_target(path, config.target_modules)) continue;
    lin->add_lora(config.r, config.scaling(), config.dropout, config.seed, path);
    ++count;
  }
  if (count == 0) {
    std::string targets;
    for (const auto& t : config.target_modules) targets += (targets.empty() ? "" : ", ") + t;
    throw std::invalid_argument("lora: no linear layer matches target_modules [" + targets + "]");
  }
  return count;
}

void remove_lora(torch::nn::Module& root) {
  for (auto& [path, lin] : named_linears(root)) lin->remove_lora();
}

void merge_lora(torch::nn::Module& root) {
  for (auto& [path, lin] : named_linears(root)) lin->merge();
}

void unmerge_lora(torch::nn::Module& root) {
  for (auto& [path, lin] : named_linears(root)) lin->unmerge();
}

std::vector<at::Tensor> lora_parameters(torch::nn::Module& root) {
  std::vector<at::Tensor> out;
  for (auto& [path, lin] : named_linears(root))
    if (lin->has_lora()) {
      out.push_back(lin->lora_a());
      out.push_back(lin->lora_b());
    }
  return out;
}

// ---------------------------------------------------------------------------------------------
void save_lora_adapter(const std::string& dir, torch::nn::Module& root, const LoraConfig& config,
                       const std::string& key_prefix, at::ScalarType dtype) {
  std::vector<std::pair<std::string, at::Tensor>> tensors;
  std::set<std::string> targets;
  for (auto& [path, lin] : named_linears(root)) {
    if (!lin->has_lora()) continue;
    const std::string key = kPeftPrefix + key_prefix + path;
    tensors.emplace_back(key + ".lora_A.weight", lin->lora_a().detach().to(dtype).contiguous());
    tensors.emplace_back(key + ".lora_B.weight", lin->lora_b().detach().to(dtype).contiguous());
    targets.insert(path.substr(path.rfind('.') + 1));
  }
  if (tensors.empty()) throw std::invalid_argument("save_lora_adapter: the model has no adapter");
  fs::create_directories(dir);
  save_safetensors((fs::path(dir) / kAdapterWeights).string(), tensors, {{"format", "pt"}});
  json j = {{"peft_type", "LORA"},
            {"task_type", "CAUSAL_LM"},
            {"r", config.r},
            {"lora_alpha", config.alpha},
            {"lora_dropout", config.dropout},
            {"target_modules", std::vector<std::string>(targets.begin(), targets.end())},
            {"use_rslora", config.use_rslora},
            {"bias", "none"},
            {"fan_in_fan_out", false},
            {"inference_mode", true},
            {"modules_to_save", nullptr},
            {"base_model_name_or_path", nullptr}};
  const fs::path path = fs::path(dir) / kAdapterConfig;
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

LoraConfig read_lora_config(const std::string& dir) {
  const std::string where = (fs::path(dir) / kAdapterConfig).string();
  std::ifstream in(where);
  if (!in) throw InputError({where, 0, 0}, "cannot open the adapter config");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {  // parse errors and 406 (a number out of range)
    throw InputError({where, 0, 0}, std::string("invalid JSON: ") + e.what());
  }
  auto bad = [&](const std::string& msg) { throw InputError({where, 0, 0}, msg); };
  if (!j.is_object()) bad("expected a JSON object");
  if (j.value("peft_type", std::string("LORA")) != "LORA")
    bad("peft_type \"" + j["peft_type"].dump() + "\" is not supported (only LORA)");
  LoraConfig c;
  try {
    // Read in 64 bits: r 2^32 + 8 must not become 8 (and then match rank-8 tensors).
    const int64_t r = j.value("r", int64_t{8});
    if (r < 1 || r > (int64_t{1} << 20))
      bad("r: expected > 0 and <= 1048576, got " + j["r"].dump());
    c.r = static_cast<int>(r);
    c.alpha = j.value("lora_alpha", 8.0);
    c.dropout = j.contains("lora_dropout") && !j["lora_dropout"].is_null()
                    ? j["lora_dropout"].get<double>()
                    : 0.0;
    c.use_rslora = j.value("use_rslora", false);
    if (j.contains("target_modules") && !j["target_modules"].is_null()) {
      const json& t = j["target_modules"];
      if (t.is_string())
        c.target_modules = {t.get<std::string>()};
      else
        c.target_modules = t.get<std::vector<std::string>>();
    }
  } catch (const json::exception& e) {
    bad(std::string("wrong type: ") + e.what());
  }
  if (j.value("use_dora", false)) bad("use_dora: DoRA adapters are not supported");
  if (j.value("fan_in_fan_out", false)) bad("fan_in_fan_out: not supported");
  for (const char* key : {"rank_pattern", "alpha_pattern"})
    if (j.contains(key) && j[key].is_object() && !j[key].empty())
      bad(std::string(key) + ": per-layer ranks are not supported");
  if (j.contains("bias") && j["bias"] != "none") bad("bias: only \"none\" is supported");
  if (j.contains("layers_to_transform") && !j["layers_to_transform"].is_null())
    bad("layers_to_transform: not supported");
  c.validate(where);
  return c;
}

LoraConfig load_lora_adapter(const std::string& dir, torch::nn::Module& root,
                             const std::string& key_prefix) {
  LoraConfig config = read_lora_config(dir);
  const std::string file = (fs::path(dir) / kAdapterWeights).string();
  auto weights = SafetensorsFile::open(file);
  std::map<std::string, std::shared_ptr<Linear>> linears;
  for (auto& [path, lin] : named_linears(root)) linears[path] = lin;

  // Group the file's keys by layer: path -> (A, B).
  std::map<std::string, std::pair<std::string, std::string>> pairs;
  for (const auto& key : weights->names()) {
    auto fail = [&](const std::string& msg) {
      throw InputError({file, 0, 0}, "tensor " + key + ": " + msg);
    };
    if (!starts_with(key, kPeftPrefix)) fail("expected the PEFT prefix \"base_model.model.\"");
    const std::string rest = key.substr(std::string(kPeftPrefix).size());
    std::string path;
    bool is_a = false;
    for (std::string suffix :
         {".lora_A.weight", ".lora_B.weight", ".lora_A.default.weight", ".lora_B.default.weight"}) {
      if (rest.size() > suffix.size() &&
          rest.compare(rest.size() - suffix.size(), suffix.size(), suffix) == 0) {
        path = rest.substr(0, rest.size() - suffix.size());
        is_a = suffix.find("lora_A") != std::string::npos;
        break;
      }
    }
    if (path.empty()) fail("expected a name ending in .lora_A.weight or .lora_B.weight");
    if (!key_prefix.empty() && starts_with(path, key_prefix)) path = path.substr(key_prefix.size());
    if (!linears.count(path)) fail("no linear layer \"" + path + "\" in the model");
    (is_a ? pairs[path].first : pairs[path].second) = key;
  }
  if (pairs.empty()) throw InputError({file, 0, 0}, "no LoRA tensors in the adapter");

  at::NoGradGuard no_grad;
  for (auto& [path, keys] : pairs) {
    auto& lin = linears[path];
    if (keys.first.empty() || keys.second.empty())
      throw InputError({file, 0, 0}, "layer " + path + ": lora_A and lora_B must both be present");
    if (lin->has_lora()) lin->remove_lora();
    at::Tensor a = expect_tensor(*weights, keys.first, {config.r, lin->in_features()});
    at::Tensor b = expect_tensor(*weights, keys.second, {lin->out_features(), config.r});
    lin->add_lora(config.r, config.scaling(), config.dropout, config.seed, path);
    lin->lora_a().copy_(a);
    lin->lora_b().copy_(b);
  }
  return config;
}

}  // namespace socnav::model
