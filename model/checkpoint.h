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

#include "model/config.h"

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

// ---------------------------------------------------------------------------------------------
// The config against the weights, before anything is allocated: a config.json whose sizes do
// not describe the tensors (hidden_size wrong, num_hidden_layers 1 on a 2-layer checkpoint, a
// vocabulary of 10^8) is refused from the safetensors headers alone, so a lying config costs no
// memory.

// One tensor of the model a config builds: merged name and shape (vlm.h's parameter names).
struct ExpectedTensor {
  std::string name;
  std::vector<int64_t> shape;
};
// Exactly the parameters Vlm(config) registers (LoRA aside), in no particular order.
std::vector<ExpectedTensor> expected_tensors(const VlmConfig& config);
// Tensors a real checkpoint carries that the model does not build and may ignore: vision
// encoder layers past the one the features come from, post_layernorm, SigLIP's pooling head,
// DINOv2's final layernorm and mask token, position_ids / rotary inv_freq buffers, and
// lm_head.weight beside tied embeddings.
bool ignorable_extra_tensor(const VlmConfig& config, const std::string& merged_name);

// One tensor as a weights file's header describes it (no data read).
struct HeaderTensor {
  std::string file;         // the safetensors file
  std::string stored_name;  // as written in that file
  std::string name;         // merged name (the part's prefix + stored_name)
  std::vector<int64_t> shape;
  std::string dtype;        // "F32", "BF16", ...
};
// Every expected tensor present once with the shape the config implies and a float dtype (F32,
// F16, BF16, F64), and no tensor that is neither expected nor ignorable. Throws InputError
// naming the file and tensor, and the config.json (of `layout`) whose sizes imply the shape.
void check_checkpoint_tensors(const VlmConfig& config, const CheckpointLayout& layout,
                              const std::vector<HeaderTensor>& header);

}  // namespace socnav::model
