#pragma once
// Finds the parts of a checkpoint folder without loading any weights. Layouts understood:
//
//   merged (TinyLLaVA release, our own save_checkpoint):
//     DIR/config.json  DIR/model.safetensors            (tensor names "language_model.model...",
//                                                        "vision_tower._vision_tower...",
//                                                        "connector._connector...")
//   sharded: DIR/model.safetensors.index.json {"weight_map": {tensor: file}} + the shard files
//   sub-folders (TinyLLaVA Factory training output):
//     DIR/config.json, DIR/language_model/{config.json, *.safetensors},
//     DIR/vision_tower/{config.json, *.safetensors}, DIR/connector/{*.safetensors}
//     (each part's names are relative: CheckpointPart::name_prefix says what to prepend to get
//     the merged name; any part may itself be sharded)
//   PEFT LoRA adapter: adapter_config.json + adapter_model.safetensors in DIR or in a direct
//     sub-folder of DIR (e.g. DIR/adapter/).
//   tokenizer: tokenizer.json, else tokenizer.model, in DIR or DIR/language_model/.
//
// Pickled weights (*.bin, *.pt, *.pth) are never loaded: a folder that has only those is an
// InputError saying so. Every error names the file and what was expected. Torch-free.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace socnav::model {

struct CheckpointPart {
  std::string dir;                    // folder of this part
  std::string config_path;            // config.json of the part; empty when it has none
  nlohmann::json config;              // parsed config (null when none)
  std::vector<std::string> weights;   // safetensors files, shards in index order
  std::string index_path;             // model.safetensors.index.json when sharded
  std::string name_prefix;            // prepend to this part's tensor names for merged names
  bool present() const { return !weights.empty() || !config_path.empty(); }
};

struct AdapterLayout {
  std::string dir;
  std::string config_path;            // adapter_config.json
  nlohmann::json config;
  std::string weights;                // adapter_model.safetensors
};

struct CheckpointLayout {
  enum class Kind { kMerged, kSubfolders };
  std::string root;
  Kind kind = Kind::kMerged;
  // Merged: the whole model. Sub-folders: DIR/config.json (the TinyLLaVA top config) and any
  // weights directly in DIR (normally none).
  CheckpointPart top;
  CheckpointPart language_model, vision_tower, connector;  // sub-folder layout only
  std::string tokenizer;              // tokenizer.json or tokenizer.model; empty when none
  std::string tokenizer_config;       // tokenizer_config.json beside it; empty when none
  std::string preprocessor_config;    // preprocessor_config.json in DIR or DIR/vision_tower/
  std::string generation_config;      // generation_config.json; empty when none
  std::optional<AdapterLayout> adapter;

  // Every weights file with the prefix that turns its tensor names into merged names.
  std::vector<std::pair<std::string, std::string>> weight_files() const;  // (path, prefix)
};

// Throws InputError when DIR is not a folder, has no config.json, has no safetensors weights
// (or only pickles), has a broken index or config JSON, or an index naming a missing shard.
CheckpointLayout find_checkpoint(const std::string& dir);

// Parses a JSON file; InputError "FILE:LINE:COL: ..." on bad JSON, "FILE: ..." when missing.
nlohmann::json read_json_file(const std::string& path);

}  // namespace socnav::model
