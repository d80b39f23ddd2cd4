// Checkpoint layout discovery on tiny folders built here: merged, sharded, sub-folders, PEFT
// adapters, and each broken layout's error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "model/checkpoint.h"
#include "model/safetensors.h"
#include "common/input_error.h"
#include "tests/model_io/scratch_dir_test.h"

namespace socnav::model {
namespace {

namespace fs = std::filesystem;

class CheckpointTest : public ScratchDirTest {
 protected:
  std::string weights(const std::string& rel,
                      const std::vector<std::pair<std::string, torch::Tensor>>& tensors) {
    fs::path p = root_ / rel;
    fs::create_directories(p.parent_path());
    save_safetensors(p.string(), tensors);
    return p.string();
  }
  std::string dir() const { return root_.string(); }
};

TEST_F(CheckpointTest, MergedLayout) {
  write("config.json", R"({"model_type": "tinyllava", "conv_version": "phi"})");
  weights("model.safetensors", {{"language_model.lm_head.weight", torch::zeros({4, 2})},
                                {"connector._connector.0.weight", torch::ones({2, 3})}});
  write("tokenizer.json", "{}");
  write("tokenizer_config.json", "{}");
  write("preprocessor_config.json", "{}");
  write("generation_config.json", "{}");
  CheckpointLayout c = find_checkpoint(dir());
  EXPECT_EQ(c.kind, CheckpointLayout::Kind::kMerged);
  EXPECT_EQ(c.top.config["conv_version"], "phi");
  ASSERT_EQ(c.top.weights.size(), 1u);
  EXPECT_EQ(fs::path(c.top.weights[0]).filename(), "model.safetensors");
  EXPECT_EQ(fs::path(c.tokenizer).filename(), "tokenizer.json");
  EXPECT_EQ(fs::path(c.tokenizer_config).filename(), "tokenizer_config.json");
  EXPECT_FALSE(c.preprocessor_config.empty());
  EXPECT_FALSE(c.generation_config.empty());
  EXPECT_FALSE(c.adapter.has_value());
  EXPECT_FALSE(c.language_model.present());
  SafetensorsSet set = open_checkpoint_weights(c);
  EXPECT_EQ(set.names(), (std::vector<std::string>{"language_model.lm_head.weight",
                                                   "connector._connector.0.weight"}));
}

TEST_F(CheckpointTest, ShardedIndex) {
  write("config.json", "{}");
  weights("model-00002-of-00002.safetensors", {{"b", torch::ones({2})}});
  weights("model-00001-of-00002.safetensors", {{"a", torch::ones({1})}, {"c", torch::ones({3})}});
  weights("stray.safetensors", {{"z", torch::ones({1})}});  // not in the index: ignored
  write("model.safetensors.index.json",
       R"({"metadata": {"total_size": 24}, "weight_map": {"b": "model-00002-of-00002.safetensors",
          "a": "model-00001-of-00002.safetensors", "c": "model-00001-of-00002.safetensors"}})");
  CheckpointLayout c = find_checkpoint(dir());
  ASSERT_EQ(c.top.weights.size(), 2u);
  EXPECT_EQ(fs::path(c.top.weights[0]).filename(), "model-00001-of-00002.safetensors");
  EXPECT_EQ(fs::path(c.top.weights[1]).filename(), "model-00002-of-00002.safetensors");
  EXPECT_FALSE(c.top.index_path.empty());
  SafetensorsSet set = open_checkpoint_weights(c);
  EXPECT_EQ(set.names(), (std::vector<std::string>{"a", "c", "b"}));
  EXPECT_FALSE(set.has("z"));

  fs::remove(root_ / "model-00002-of-00002.safetensors");
  expect_input_error([&] { find_checkpoint(dir()); },
                     {"model.safetensors.index.json", "shard 'model-00002-of-00002.safetensors' is missing"});
  write("model.safetensors.index.json", "{\"weight_map\": [1, 2]}");
  expect_input_error([&] { find_checkpoint(dir()); }, {"index.json", "weight_map"});
  write("model.safetensors.index.json", "{\"weight_map\": {\"a\": \"../x.safetensors\"}}");
  expect_input_error([&] { find_checkpoint(dir()); }, {"same folder"});
  write("model.safetensors.index.json", "{\n\"weight_map\": {\n\"a\" 1}}");
  expect_input_error([&] { find_checkpoint(dir()); }, {"index.json:3:", "not valid JSON"});
}

TEST_F(CheckpointTest, SubfolderLayoutWithMergedNames) {
  write("config.json", R"({"model_type": "tinyllava"})");
  write("language_model/config.json", R"({"model_type": "phi"})");
  weights("language_model/model.safetensors", {{"model.embed_tokens.weight", torch::zeros({8, 4})}});
  write("language_model/tokenizer.json", "{}");
  write("vision_tower/config.json", R"({"model_type": "siglip_vision_model"})");
  write("vision_tower/preprocessor_config.json", "{}");
  weights("vision_tower/model.safetensors", {{"vision_model.post_layernorm.weight", torch::ones({4})}});
  weights("connector/model.safetensors", {{"_connector.0.weight", torch::ones({4, 4})}});
  CheckpointLayout c = find_checkpoint(dir());
  EXPECT_EQ(c.kind, CheckpointLayout::Kind::kSubfolders);
  EXPECT_EQ(c.language_model.config["model_type"], "phi");
  EXPECT_EQ(c.vision_tower.config["model_type"], "siglip_vision_model");
  EXPECT_TRUE(c.connector.config.is_null());
  EXPECT_EQ(fs::path(c.tokenizer).parent_path().filename(), "language_model");
  EXPECT_EQ(fs::path(c.preprocessor_config).parent_path().filename(), "vision_tower");
  SafetensorsSet set = open_checkpoint_weights(c);
  EXPECT_EQ(set.names(), (std::vector<std::string>{"language_model.model.embed_tokens.weight",
                                                   "vision_tower._vision_tower.vision_model.post_layernorm.weight",
                                                   "connector._connector.0.weight"}));
  EXPECT_EQ(set.tensor("connector._connector.0.weight").sizes(), (std::vector<int64_t>{4, 4}));
  EXPECT_EQ(set.shape("language_model.model.embed_tokens.weight"), (std::vector<int64_t>{8, 4}));
  expect_input_error([&] { set.tensor("_connector.0.weight"); }, {"missing"});  // only merged names

  // A part with only pickled weights is refused, never unpickled.
  fs::remove(root_ / "connector/model.safetensors");
  write("connector/pytorch_model.bin", "PK...");
  expect_input_error([&] { find_checkpoint(dir()); }, {"pytorch_model.bin", "pickled weights"});
  fs::remove(root_ / "connector/pytorch_model.bin");
  expect_input_error([&] { find_checkpoint(dir()); }, {"connector", "no *.safetensors"});
}

TEST_F(CheckpointTest, PeftAdapterInRootOrSubfolder) {
  write("config.json", "{}");
  weights("model.safetensors", {{"w", torch::ones({1})}});
  write("adapter/adapter_config.json", R"({"peft_type": "LORA", "r": 8, "lora_alpha": 16})");
  weights("adapter/adapter_model.safetensors", {{"base_model.model.x.lora_A.weight", torch::ones({8, 2})}});
  CheckpointLayout c = find_checkpoint(dir());
  ASSERT_TRUE(c.adapter.has_value());
  EXPECT_EQ(fs::path(c.adapter->dir).filename(), "adapter");
  EXPECT_EQ(c.adapter->config["r"], 8);
  EXPECT_EQ(fs::path(c.adapter->weights).filename(), "adapter_model.safetensors");
  // The adapter's weights are not model weights.
  EXPECT_EQ(c.weight_files().size(), 1u);

  write("adapter_config.json", R"({"peft_type": "LORA", "r": 4})");
  weights("adapter_model.safetensors", {{"base_model.model.y.lora_A.weight", torch::ones({4, 2})}});
  c = find_checkpoint(dir());
  EXPECT_EQ(c.adapter->config["r"], 4);  // the root's adapter wins
  EXPECT_EQ(c.top.weights.size(), 1u);   // adapter_model.safetensors is not a model weight file

  fs::remove(root_ / "adapter_model.safetensors");
  write("adapter_model.bin", "pickle");
  expect_input_error([&] { find_checkpoint(dir()); }, {"adapter_model.bin", "pickled adapter"});
  fs::remove(root_ / "adapter_model.bin");
  expect_input_error([&] { find_checkpoint(dir()); }, {"adapter_config.json", "adapter_model.safetensors is missing"});
}

TEST_F(CheckpointTest, BrokenFolders) {
  expect_input_error([&] { find_checkpoint((root_ / "nope").string()); }, {"nope", "not a checkpoint folder"});
  expect_input_error([&] { find_checkpoint(dir()); }, {"no config.json"});
  write("adapter_config.json", "{}");
  expect_input_error([&] { find_checkpoint(dir()); }, {"only a PEFT adapter"});
  fs::remove(root_ / "adapter_config.json");
  write("config.json", "{\n  \"model_type\": \"phi\",\n  oops\n}");
  expect_input_error([&] { find_checkpoint(dir()); }, {"config.json:3:", "not valid JSON"});
  write("config.json", "[1]");
  expect_input_error([&] { find_checkpoint(dir()); }, {"config.json", "JSON object"});
  write("config.json", "{}");
  expect_input_error([&] { find_checkpoint(dir()); }, {"no *.safetensors weights"});
  write("pytorch_model.bin", "pickle");
  expect_input_error([&] { find_checkpoint(dir()); }, {"pytorch_model.bin", "pickled weights are never loaded"});
}

}  // namespace
}  // namespace socnav::model
