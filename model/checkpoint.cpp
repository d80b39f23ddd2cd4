// Checkpoint layout discovery. See checkpoint.h.
#include "model/checkpoint.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>

#include "model/text_file.h"
#include "common/input_error.h"

namespace socnav::model {
namespace {

namespace fs = std::filesystem;

constexpr const char* kIndexFile = "model.safetensors.index.json";

[[noreturn]] void fail(const fs::path& where, const std::string& message) {
  throw InputError(SourceLocation{where.string(), 0, 0}, message);
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

std::vector<fs::path> files_with(const fs::path& dir, std::initializer_list<const char*> exts) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    for (const char* x : exts)
      if (ext == x) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Weights of one folder: the index's shards, else every *.safetensors except adapters.
void find_weights(const fs::path& dir, CheckpointPart& part) {
  fs::path index = dir / kIndexFile;
  if (is_file(index)) {
    nlohmann::json j = read_json_file(index.string());
    if (!j.is_object() || !j.contains("weight_map") || !j["weight_map"].is_object() ||
        j["weight_map"].empty())
      fail(index, "expected {\"weight_map\": {\"TENSOR\": \"FILE.safetensors\", ...}}");
    std::vector<std::string> shards;
    std::set<std::string> seen;
    for (auto it = j["weight_map"].begin(); it != j["weight_map"].end(); ++it) {
      if (!it.value().is_string()) fail(index, "weight_map['" + it.key() + "'] must be a file name");
      std::string file = it.value().get<std::string>();
      if (file.find('/') != std::string::npos || file.find("..") != std::string::npos)
        fail(index, "weight_map['" + it.key() + "']: '" + file + "' must be a file in the same folder");
      if (seen.insert(file).second) shards.push_back(file);
    }
    std::sort(shards.begin(), shards.end());  // model-00001-of-0000N order
    for (const auto& s : shards) {
      if (!is_file(dir / s)) fail(index, "shard '" + s + "' is missing from " + dir.string());
      part.weights.push_back((dir / s).string());
    }
    part.index_path = index.string();
    return;
  }
  for (const auto& p : files_with(dir, {".safetensors"}))
    if (p.filename() != "adapter_model.safetensors") part.weights.push_back(p.string());
}

void check_no_pickles_only(const fs::path& dir, const CheckpointPart& part) {
  if (!part.weights.empty()) return;
  auto pickles = files_with(dir, {".bin", ".pt", ".pth", ".ckpt"});
  if (!pickles.empty())
    fail(pickles.front(), "pickled weights are never loaded (unsafe); convert the checkpoint to "
                          "safetensors");
}

void read_config(const fs::path& dir, CheckpointPart& part) {
  fs::path config = dir / "config.json";
  if (!is_file(config)) return;
  part.config_path = config.string();
  part.config = read_json_file(config.string());
  if (!part.config.is_object()) fail(config, "expected a JSON object");
}

std::optional<AdapterLayout> find_adapter(const fs::path& root) {
  std::vector<fs::path> candidates = {root};
  std::error_code ec;
  std::vector<fs::path> subs;
  for (const auto& e : fs::directory_iterator(root, ec))
    if (e.is_directory()) subs.push_back(e.path());
  std::sort(subs.begin(), subs.end());
  candidates.insert(candidates.end(), subs.begin(), subs.end());
  for (const auto& dir : candidates) {
    fs::path config = dir / "adapter_config.json";
    if (!is_file(config)) continue;
    AdapterLayout a;
    a.dir = dir.string();
    a.config_path = config.string();
    a.config = read_json_file(config.string());
    if (!a.config.is_object()) fail(config, "expected a JSON object (a PEFT adapter_config.json)");
    fs::path weights = dir / "adapter_model.safetensors";
    if (!is_file(weights)) {
      if (is_file(dir / "adapter_model.bin"))
        fail(dir / "adapter_model.bin", "pickled adapter weights are never loaded; convert to "
                                         "adapter_model.safetensors");
      fail(config, "adapter_model.safetensors is missing beside it");
    }
    a.weights = weights.string();
    return a;
  }
  return std::nullopt;
}

}  // namespace

nlohmann::json read_json_file(const std::string& path) {
  std::string text = read_text_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(json_error_location(path, text, e.byte), std::string("not valid JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {  // 406: a number out of range (1e400)
    throw InputError({path, 0, 0}, std::string("not valid JSON: ") + e.what());
  }
}

std::vector<std::pair<std::string, std::string>> CheckpointLayout::weight_files() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const CheckpointPart* p : {&top, &language_model, &vision_tower, &connector})
    for (const auto& w : p->weights) out.emplace_back(w, p->name_prefix);
  return out;
}

CheckpointLayout find_checkpoint(const std::string& dir) {
  fs::path root(dir);
  std::error_code ec;
  if (!fs::is_directory(root, ec)) fail(root, "not a checkpoint folder (does not exist or is a file)");
  CheckpointLayout c;
  c.root = root.string();
  c.top.dir = c.root;
  read_config(root, c.top);
  if (c.top.config_path.empty()) {
    if (is_file(root / "adapter_config.json"))
      fail(root, "holds only a PEFT adapter (adapter_config.json); pass the base model folder "
                 "with the adapter inside it or in a sub-folder");
    fail(root, "no config.json: not a Hugging Face / TinyLLaVA checkpoint folder");
  }
  find_weights(root, c.top);

  struct Sub {
    const char* name;
    const char* prefix;
    CheckpointPart* part;
  };
  const Sub subs[] = {{"language_model", "language_model.", &c.language_model},
                      {"vision_tower", "vision_tower._vision_tower.", &c.vision_tower},
                      {"connector", "connector.", &c.connector}};
  bool any_sub = false;
  for (const auto& s : subs) {
    fs::path d = root / s.name;
    if (!fs::is_directory(d, ec)) continue;
    s.part->dir = d.string();
    s.part->name_prefix = s.prefix;
    read_config(d, *s.part);
    find_weights(d, *s.part);
    check_no_pickles_only(d, *s.part);
    any_sub = any_sub || !s.part->weights.empty();
  }
  if (any_sub) {
    c.kind = CheckpointLayout::Kind::kSubfolders;
    for (const auto& s : subs)
      if (s.part->weights.empty())
        fail(root / s.name, std::string("sub-folder layout: the ") + s.name +
                                " part has no *.safetensors weights");
  } else {
    check_no_pickles_only(root, c.top);
    if (c.top.weights.empty())
      fail(root, "no *.safetensors weights (nor language_model/, vision_tower/, connector/ "
                 "sub-folders with them)");
    c.language_model = c.vision_tower = c.connector = CheckpointPart{};
  }

  for (const fs::path& d : {root, root / "language_model"}) {
    for (const char* name : {"tokenizer.json", "tokenizer.model"})
      if (c.tokenizer.empty() && is_file(d / name)) {
        c.tokenizer = (d / name).string();
        if (is_file(d / "tokenizer_config.json")) c.tokenizer_config = (d / "tokenizer_config.json").string();
      }
    if (c.generation_config.empty() && is_file(d / "generation_config.json"))
      c.generation_config = (d / "generation_config.json").string();
  }
  for (const fs::path& d : {root, root / "vision_tower"})
    if (c.preprocessor_config.empty() && is_file(d / "preprocessor_config.json"))
      c.preprocessor_config = (d / "preprocessor_config.json").string();
  c.adapter = find_adapter(root);
  return c;
}

}  // namespace socnav::model

// ---------------------------------------------------------------------------------------------
// The config against the weights' headers.
namespace socnav::model {
namespace {

constexpr const char* kLm = "language_model.";
constexpr const char* kVision = "vision_tower._vision_tower.";
constexpr const char* kConnector = "connector._connector.";

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// N of "PREFIXN.rest" (a layer index), or -1 when `name` is not under PREFIX with a number.
long layer_index(const std::string& name, const std::string& prefix) {
  if (!starts_with(name, prefix)) return -1;
  size_t i = prefix.size(), j = i;
  while (j < name.size() && j - i < 9 && std::isdigit(static_cast<unsigned char>(name[j]))) ++j;
  if (j == i || j >= name.size() || name[j] != '.') return -1;
  return std::stol(name.substr(i, j - i));
}

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

// Where the layers of `name` live and how many the config builds, for hints.
struct LayerList {
  std::string prefix;
  int built = 0;       // layers the model builds
  int configured = 0;  // num_hidden_layers
};
std::vector<LayerList> layer_lists(const VlmConfig& c) {
  const bool dino = c.vision.arch == VisionArch::kDinov2;
  return {{std::string(kLm) + "model.layers.", c.lm.num_layers, c.lm.num_layers},
          {std::string(kVision) + (dino ? "encoder.layer." : "vision_model.encoder.layers."),
           c.layers_to_run(), c.vision.num_layers}};
}

std::string layer_hint(const VlmConfig& c, const std::string& name) {
  for (const auto& list : layer_lists(c)) {
    long n = layer_index(name, list.prefix);
    if (n >= 0)
      return " (layer " + std::to_string(n) + "; num_hidden_layers is " +
             std::to_string(list.configured) + ")";
  }
  return "";
}

const std::string& config_path_for(const CheckpointLayout& layout, const std::string& name) {
  if (layout.kind == CheckpointLayout::Kind::kSubfolders) {
    if (starts_with(name, kLm) && !layout.language_model.config_path.empty())
      return layout.language_model.config_path;
    if (starts_with(name, kVision) && !layout.vision_tower.config_path.empty())
      return layout.vision_tower.config_path;
  }
  return layout.top.config_path;
}

}  // namespace

std::vector<ExpectedTensor> expected_tensors(const VlmConfig& c) {
  std::vector<ExpectedTensor> out;
  auto add = [&](const std::string& name, std::vector<int64_t> shape) {
    out.push_back({name, std::move(shape)});
  };
  auto linear = [&](const std::string& name, int64_t in, int64_t out_features, bool bias) {
    add(name + ".weight", {out_features, in});
    if (bias) add(name + ".bias", {out_features});
  };
  auto norm = [&](const std::string& name, int64_t dim, bool rms) {
    add(name + ".weight", {dim});
    if (!rms) add(name + ".bias", {dim});
  };

  // Language model (model/language_model.cpp).
  const LmConfig& l = c.lm;
  const std::string L = kLm;
  const int64_t h = l.hidden_size, inter = l.intermediate_size, vocab = l.vocab_size;
  const int64_t q = int64_t{l.num_heads} * l.head_dim, kv = int64_t{l.num_kv_heads} * l.head_dim;
  add(L + "model.embed_tokens.weight", {vocab, h});
  for (int i = 0; i < l.num_layers; ++i) {
    const std::string P = L + "model.layers." + std::to_string(i) + ".";
    norm(P + "input_layernorm", h, l.rms_norm());
    linear(P + "self_attn.q_proj", h, q, l.qkv_bias);
    linear(P + "self_attn.k_proj", h, kv, l.qkv_bias);
    linear(P + "self_attn.v_proj", h, kv, l.qkv_bias);
    linear(P + (l.arch == LmArch::kPhi ? "self_attn.dense" : "self_attn.o_proj"), q, h, l.o_bias);
    if (l.gated_mlp()) {
      linear(P + "mlp.gate_proj", h, inter, l.mlp_bias);
      linear(P + "mlp.up_proj", h, inter, l.mlp_bias);
      linear(P + "mlp.down_proj", inter, h, l.mlp_bias);
    } else {
      linear(P + "mlp.fc1", h, inter, l.mlp_bias);
      linear(P + "mlp.fc2", inter, h, l.mlp_bias);
    }
    if (!l.parallel_residual) norm(P + "post_attention_layernorm", h, l.rms_norm());
  }
  norm(L + (l.arch == LmArch::kPhi ? "model.final_layernorm" : "model.norm"), h, l.rms_norm());
  if (!l.tie_word_embeddings) {
    add(L + "lm_head.weight", {vocab, h});
    if (l.lm_head_bias) add(L + "lm_head.bias", {vocab});
  }

  // Vision tower (model/vision.cpp): only the layers the features need.
  const VisionConfig& v = c.vision;
  const std::string V = kVision;
  const int64_t vh = v.hidden_size, vi = v.intermediate_size, p = v.patch_size;
  const int64_t channels = v.num_channels, positions = v.num_positions();
  if (v.arch == VisionArch::kDinov2) {
    add(V + "embeddings.cls_token", {1, 1, vh});
    add(V + "embeddings.position_embeddings", {1, positions, vh});
    add(V + "embeddings.patch_embeddings.projection.weight", {vh, channels, p, p});
    add(V + "embeddings.patch_embeddings.projection.bias", {vh});
    for (int i = 0; i < c.layers_to_run(); ++i) {
      const std::string P = V + "encoder.layer." + std::to_string(i) + ".";
      norm(P + "norm1", vh, false);
      for (const char* name : {"query", "key", "value"})
        linear(P + "attention.attention." + name, vh, vh, v.qkv_bias);
      linear(P + "attention.output.dense", vh, vh, true);
      add(P + "layer_scale1.lambda1", {vh});
      norm(P + "norm2", vh, false);
      linear(P + "mlp.fc1", vh, vi, true);
      linear(P + "mlp.fc2", vi, vh, true);
      add(P + "layer_scale2.lambda1", {vh});
    }
  } else {
    const std::string R = V + "vision_model.";
    const bool clip = v.arch == VisionArch::kClip;
    if (clip) add(R + "embeddings.class_embedding", {vh});
    add(R + "embeddings.patch_embedding.weight", {vh, channels, p, p});
    if (!clip) add(R + "embeddings.patch_embedding.bias", {vh});
    add(R + "embeddings.position_embedding.weight", {positions, vh});
    if (clip) norm(R + "pre_layrnorm", vh, false);
    for (int i = 0; i < c.layers_to_run(); ++i) {
      const std::string P = R + "encoder.layers." + std::to_string(i) + ".";
      norm(P + "layer_norm1", vh, false);
      for (const char* name : {"q_proj", "k_proj", "v_proj", "out_proj"})
        linear(P + "self_attn." + name, vh, vh, true);
      norm(P + "layer_norm2", vh, false);
      linear(P + "mlp.fc1", vh, vi, true);
      linear(P + "mlp.fc2", vi, vh, true);
    }
  }

  // Projector (model/projector.cpp).
  const ProjectorConfig& pc = c.projector;
  const std::string C = kConnector;
  if (pc.type == "linear") {
    add(C + "weight", {pc.out_features, pc.in_features});
    add(C + "bias", {pc.out_features});
  } else if (pc.type != "identity") {
    for (int i = 0; i < pc.mlp_depth(); ++i)
      linear(C + std::to_string(2 * i), i == 0 ? pc.in_features : pc.out_features, pc.out_features,
             true);
  }
  return out;
}

bool ignorable_extra_tensor(const VlmConfig& c, const std::string& name) {
  if (starts_with(name, kLm)) return ends_with(name, ".rotary_emb.inv_freq");
  if (!starts_with(name, kVision)) return false;
  const std::string rest = name.substr(std::string(kVision).size());
  const LayerList vision_layers = layer_lists(c)[1];
  const long n = layer_index(name, vision_layers.prefix);
  if (n >= 0) return n >= vision_layers.built && n < vision_layers.configured;
  if (c.vision.arch == VisionArch::kDinov2)
    return starts_with(rest, "layernorm.") || rest == "embeddings.mask_token";
  return starts_with(rest, "vision_model.post_layernorm.") ||
         starts_with(rest, "vision_model.head.") || rest == "vision_model.embeddings.position_ids";
}

void check_checkpoint_tensors(const VlmConfig& config, const CheckpointLayout& layout,
                              const std::vector<HeaderTensor>& header) {
  std::map<std::string, const HeaderTensor*> by_name;
  for (const auto& t : header) {
    auto [it, fresh] = by_name.emplace(t.name, &t);
    if (!fresh)
      fail(t.file, "tensor " + t.stored_name + ": also in " + it->second->file +
                       (it->second->file == t.file ? " (twice in one header)" : ""));
  }
  std::set<std::string> expected_names;
  for (const auto& e : expected_tensors(config)) {
    expected_names.insert(e.name);
    const std::string& config_path = config_path_for(layout, e.name);
    auto it = by_name.find(e.name);
    if (it == by_name.end()) {
      std::set<std::string> files;
      for (const auto& t : header) files.insert(t.file);
      const std::string where = files.size() == 1 ? *files.begin() : layout.root;
      fail(where, "tensor " + e.name + ": missing (expected shape " + shape_text(e.shape) +
                      ", implied by " + config_path + layer_hint(config, e.name) + ")");
    }
    const HeaderTensor& t = *it->second;
    if (t.shape != e.shape)
      fail(t.file, "tensor " + t.stored_name + ": expected shape " + shape_text(e.shape) +
                       ", got " + shape_text(t.shape) + " (the shape " + config_path + " implies)");
    if (t.dtype != "F32" && t.dtype != "F16" && t.dtype != "BF16" && t.dtype != "F64")
      fail(t.file, "tensor " + t.stored_name +
                       ": expected a floating-point dtype (F32, F16, BF16, F64), got " + t.dtype);
  }
  for (const auto& t : header) {
    if (expected_names.count(t.name) || ignorable_extra_tensor(config, t.name)) continue;
    fail(t.file, "tensor " + t.stored_name + ": unexpected: the model " +
                     config_path_for(layout, t.name) + " describes has no such tensor" +
                     layer_hint(config, t.name));
  }
}

}  // namespace socnav::model
