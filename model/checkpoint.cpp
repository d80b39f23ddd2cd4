// Checkpoint layout discovery. See checkpoint.h.
#include "model/checkpoint.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "model/text_file.h"
#include "sim/core/input_error.h"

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
