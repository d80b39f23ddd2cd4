// The combined VLM: image splicing, training forward and losses, parameter groups, LoRA
// (merged == unmerged, PEFT folders), checkpoints in the Hugging Face / TinyLLaVA layout written
// by the test and loaded through the real loader, broken checkpoints, and the torch-free
// EsocialnavModel end to end.
#include "model/vlm.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "model/chat_template.h"
#include "model/config.h"
#include "model/esocialnav.h"
#include "model/language_model.h"
#include "model/layers.h"
#include "model/lora.h"
#include "model/projector.h"
#include "model/safetensors.h"
#include "model/tokenizer_trainer.h"
#include "model/vision.h"
#include "common/input_error.h"

namespace socnav::model {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

void expect_close(const at::Tensor& a, const at::Tensor& b, double tol) {
  ASSERT_EQ(a.sizes(), b.sizes());
  double diff = (a - b).abs().max().item<double>();
  EXPECT_LE(diff, tol) << "max abs difference " << diff;
}

fs::path temp_dir(const std::string& name) {
  fs::path p =
      fs::temp_directory_path() / ("socnav_model_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

at::Tensor random_pixels(int64_t b, int side, uint64_t seed) {
  return at::rand({b, 3, side, side}, at::detail::createCPUGenerator(seed)) * 2 - 1;
}

LoraConfig lora(int r, double alpha, double dropout = 0.0, uint64_t seed = 0) {
  LoraConfig c;
  c.r = r;
  c.alpha = alpha;
  c.dropout = dropout;
  c.seed = seed;
  return c;
}

VlmSaveOptions save_as(at::ScalarType dtype, bool merge_lora = false) {
  VlmSaveOptions o;
  o.dtype = dtype;
  o.merge_lora = merge_lora;
  return o;
}

VlmLoadOptions load_with(bool apply_adapter, bool merge_adapter) {
  VlmLoadOptions o;
  o.apply_adapter = apply_adapter;
  o.merge_adapter = merge_adapter;
  return o;
}

EsocialnavLoadOptions one_thread() {
  EsocialnavLoadOptions o;
  o.threads = 1;
  return o;
}

VlmBatch tiny_batch(const Vlm& vlm) {
  const int img = vlm.config().image_token_index;
  VlmBatch b;
  // Row 0: 2 tokens, image, 3 tokens. Row 1: 1 token, image, 4 tokens (last one padding).
  b.input_ids = at::tensor({5, 6, img, 7, 8, 9, 10, img, 11, 12, 13, 0}, at::kLong).view({2, 6});
  b.attention_mask = at::tensor({1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0}, at::kLong).view({2, 6});
  b.labels =
      at::tensor({-100, -100, -100, 7, 8, 9, -100, -100, 11, 12, 13, -100}, at::kLong).view({2, 6});
  b.pixel_values = random_pixels(2, vlm.config().processor.out_height(), 3);
  return b;
}

TEST(Vlm, ForwardSplicesImageTokensAtThePlaceholder) {
  Vlm vlm(vlm_preset("tiny"), 1);
  at::NoGradGuard g;
  VlmBatch batch = tiny_batch(vlm);
  VlmOutput out = vlm.forward(batch);
  const int64_t n = vlm.config().image_tokens();  // 16 (SigLIP keeps every patch)
  ASSERT_EQ(n, 16);
  EXPECT_EQ(out.logits.sizes(), (at::IntArrayRef{2, 6 - 1 + n, vlm.config().lm.vocab_size}));
  // Labels: -100 over the image tokens, the text labels after them.
  EXPECT_EQ(out.labels[0].narrow(0, 2, n).eq(-100).all().item<bool>(), true);
  EXPECT_EQ(out.labels[0][2 + n].item<int64_t>(), 7);
  EXPECT_FALSE(out.attention_mask[1][5 + n - 1].item<bool>());

  // Row 0 by hand: embed, splice, run the LM alone.
  const LanguageModel& lm = vlm.language_model();
  at::Tensor feats =
      vlm.projector().forward(vlm.vision_tower().forward(batch.pixel_values.narrow(0, 0, 1)));
  at::Tensor embeds = at::cat({lm.embed(at::tensor({5, 6}, at::kLong)), feats[0],
                               lm.embed(at::tensor({7, 8, 9}, at::kLong))},
                              0)
                          .unsqueeze(0);
  const int64_t t = embeds.size(1);
  at::Tensor logits =
      lm.logits(lm.forward(embeds, at::arange(t, at::kLong).view({1, t}), {}, nullptr));
  expect_close(out.logits[0].unsqueeze(0), logits, 1e-4);
  // The loss is the mean NLL of the labelled next tokens.
  at::Tensor logp = at::log_softmax(out.logits, -1);
  double nll = 0;
  int count = 0;
  for (int64_t r = 0; r < 2; ++r)
    for (int64_t i = 0; i + 1 < out.labels.size(1); ++i) {
      int64_t y = out.labels[r][i + 1].item<int64_t>();
      if (y == -100) continue;
      nll -= logp[r][i][y].item<double>();
      ++count;
    }
  EXPECT_EQ(count, 6);
  EXPECT_NEAR(out.loss.item<double>(), nll / count, 1e-5);
  at::Tensor seq = sequence_log_probs(out.logits, out.labels);
  EXPECT_NEAR(-(seq[0] + seq[1]).item<double>(), nll, 1e-4);
}

TEST(Vlm, LabelWeightsFollowTheirTokensThroughTheSplice) {
  Vlm vlm(vlm_preset("tiny"), 1);
  at::NoGradGuard g;
  VlmBatch batch = tiny_batch(vlm);
  VlmOutput plain = vlm.forward(batch);
  // Weight 1 everywhere: the plain mean.
  batch.label_weights = at::ones(batch.labels.sizes(), at::kFloat);
  EXPECT_NEAR(vlm.forward(batch).loss.item<double>(), plain.loss.item<double>(), 1e-6);
  // Weight 3 on one labelled text token (row 0, input position 3 = the token after the image):
  // that token's NLL counts three times; the weight travelled with it past the image tokens.
  batch.label_weights[0][3] = 3.0f;
  const int64_t n = vlm.config().image_tokens();
  at::Tensor logp = at::log_softmax(plain.logits, -1);
  double sum = 0, weights = 0;
  for (int64_t r = 0; r < 2; ++r)
    for (int64_t i = 0; i + 1 < plain.labels.size(1); ++i) {
      const int64_t y = plain.labels[r][i + 1].item<int64_t>();
      if (y == -100) continue;
      const double w = (r == 0 && i + 1 == 3 - 1 + n) ? 3.0 : 1.0;
      sum -= w * logp[r][i][y].item<double>();
      weights += w;
    }
  EXPECT_NEAR(vlm.forward(batch).loss.item<double>(), sum / weights, 1e-5);
}

TEST(Vlm, TrainingTouchesOnlyTheChosenGroup) {
  Vlm vlm(vlm_preset("tiny"), 2);
  vlm.add_lora(lora(4, 8));
  vlm.set_trainable(/*projector=*/true, /*vision=*/false, /*lm=*/false, /*lora=*/false);
  VlmBatch batch = tiny_batch(vlm);
  vlm.train();
  const double first = vlm.forward(batch).loss.item<double>();
  std::vector<at::Tensor> params = vlm.projector_parameters();
  ASSERT_EQ(params.size(), 4u);  // two Linear layers
  for (int step = 0; step < 30; ++step) {
    for (auto& p : params) p.mutable_grad() = at::Tensor();
    vlm.forward(batch).loss.backward();
    at::NoGradGuard g;
    for (auto& p : params) p.sub_(p.grad() * 0.5);
  }
  const double last = vlm.forward(batch).loss.item<double>();
  EXPECT_LT(last, first - 0.1) << "projector-only SGD should overfit one batch";
  for (const auto& p : vlm.lm_parameters()) EXPECT_FALSE(p.grad().defined());
  for (const auto& p : vlm.vision_parameters()) EXPECT_FALSE(p.grad().defined());
  for (const auto& p : vlm.lora_parameters()) EXPECT_FALSE(p.requires_grad());
  EXPECT_EQ(vlm.lora_parameters().size(), 2u * 6 * 2);  // 6 Phi linears per layer, 2 layers
}

// Writes a TinyLLaVA checkpoint the way the Hugging Face tools lay it out, with names spelled
// out here (not taken from the model), then loads it through Vlm::load.
struct HfCheckpoint {
  fs::path dir;
  std::vector<std::pair<std::string, at::Tensor>> tensors;
};

HfCheckpoint write_hf_checkpoint(const std::string& name, uint64_t seed,
                                 const std::string& drop = "", bool wrong_shape = false) {
  HfCheckpoint ck{temp_dir(name), {}};
  auto gen = at::detail::createCPUGenerator(seed);
  auto add = [&](const std::string& n, std::vector<int64_t> shape) {
    if (n == drop) return;
    if (wrong_shape && n == "language_model.model.layers.1.mlp.fc1.weight") shape[0] += 1;
    ck.tensors.emplace_back(n, at::randn(shape, gen) * 0.1);
  };
  // Phi LM: hidden 64, 2 layers, MLP 128, vocab 96.
  add("language_model.model.embed_tokens.weight", {96, 64});
  for (int l = 0; l < 2; ++l) {
    const std::string L = "language_model.model.layers." + std::to_string(l) + ".";
    for (const char* p : {"q_proj", "k_proj", "v_proj", "dense"}) {
      add(L + "self_attn." + p + ".weight", {64, 64});
      add(L + "self_attn." + p + ".bias", {64});
    }
    add(L + "mlp.fc1.weight", {128, 64});
    add(L + "mlp.fc1.bias", {128});
    add(L + "mlp.fc2.weight", {64, 128});
    add(L + "mlp.fc2.bias", {64});
    add(L + "input_layernorm.weight", {64});
    add(L + "input_layernorm.bias", {64});
  }
  add("language_model.model.final_layernorm.weight", {64});
  add("language_model.model.final_layernorm.bias", {64});
  add("language_model.lm_head.weight", {96, 64});
  add("language_model.lm_head.bias", {96});
  // SigLIP: hidden 32, 3 layers (the third and post_layernorm are unused with layer -2), 32 px.
  const std::string V = "vision_tower._vision_tower.vision_model.";
  add(V + "embeddings.patch_embedding.weight", {32, 3, 8, 8});
  add(V + "embeddings.patch_embedding.bias", {32});
  add(V + "embeddings.position_embedding.weight", {16, 32});
  for (int l = 0; l < 3; ++l) {
    const std::string L = V + "encoder.layers." + std::to_string(l) + ".";
    for (const char* p : {"q_proj", "k_proj", "v_proj", "out_proj"}) {
      add(L + "self_attn." + p + ".weight", {32, 32});
      add(L + "self_attn." + p + ".bias", {32});
    }
    for (const char* p : {"layer_norm1", "layer_norm2"}) {
      add(L + p + ".weight", {32});
      add(L + p + ".bias", {32});
    }
    add(L + "mlp.fc1.weight", {64, 32});
    add(L + "mlp.fc1.bias", {64});
    add(L + "mlp.fc2.weight", {32, 64});
    add(L + "mlp.fc2.bias", {32});
  }
  add(V + "post_layernorm.weight", {32});
  add(V + "post_layernorm.bias", {32});
  add("connector._connector.0.weight", {64, 32});
  add("connector._connector.0.bias", {64});
  add("connector._connector.2.weight", {64, 64});
  add("connector._connector.2.bias", {64});
  save_safetensors((ck.dir / "model.safetensors").string(), ck.tensors, {{"format", "pt"}});
  // config.json as TinyLLaVA Factory writes it (abridged to the keys that matter).
  json config = json::parse(R"({
    "architectures": ["TinyLlavaForConditionalGeneration"], "model_type": "tinyllava",
    "connector_type": "mlp2x_gelu", "vision_feature_layer": -2,
    "vision_feature_select_strategy": "patch", "image_aspect_ratio": "square",
    "conv_version": "phi", "image_token_index": -200, "pad_token_id": 0,
    "text_config": {"model_type": "phi", "vocab_size": 96, "hidden_size": 64,
      "intermediate_size": 128, "num_hidden_layers": 2, "num_attention_heads": 4,
      "num_key_value_heads": 4, "partial_rotary_factor": 0.5, "hidden_act": "gelu_new",
      "layer_norm_eps": 1e-05, "max_position_embeddings": 256, "rope_theta": 10000.0,
      "bos_token_id": 1, "eos_token_id": 2, "tie_word_embeddings": false, "qk_layernorm": false,
      "rope_scaling": null},
    "vision_config": {"model_type": "siglip_vision_model", "hidden_size": 32,
      "intermediate_size": 64, "num_hidden_layers": 3, "num_attention_heads": 2,
      "image_size": 32, "patch_size": 8, "hidden_act": "gelu_pytorch_tanh",
      "layer_norm_eps": 1e-06}
  })");
  std::ofstream(ck.dir / "config.json") << config.dump(2);
  return ck;
}

TEST(Vlm, LoadsAHuggingFaceLayoutCheckpointNameForName) {
  HfCheckpoint ck = write_hf_checkpoint("hf", 7);
  auto vlm = Vlm::load(ck.dir.string());
  EXPECT_EQ(vlm->config().lm.arch, LmArch::kPhi);
  EXPECT_EQ(vlm->config().layers_to_run(), 2);
  // Every parameter came from the file, unchanged (and F32 is not copied: same bytes).
  auto params = vlm->named_parameters();
  size_t matched = 0;
  for (const auto& [name, t] : ck.tensors) {
    if (!params.contains(name)) {
      EXPECT_TRUE(name.find("layers.2.") != std::string::npos ||
                  name.find("post_layernorm") != std::string::npos)
          << name << " was not loaded";
      continue;
    }
    EXPECT_TRUE(params[name].equal(t)) << name;
    ++matched;
  }
  EXPECT_EQ(matched, params.size());
  // Logits from the loaded model equal a model given the same tensors directly.
  Vlm direct(vlm->config(), 99);
  {
    at::NoGradGuard g;
    auto dp = direct.named_parameters();
    for (const auto& [name, t] : ck.tensors)
      if (dp.contains(name)) dp[name].copy_(t);
  }
  at::NoGradGuard g;
  VlmBatch batch = tiny_batch(*vlm);
  EXPECT_TRUE(vlm->forward(batch).logits.equal(direct.forward(batch).logits));
}

TEST(Vlm, SaveCheckpointRoundTripsF32ExactlyAndF16Closely) {
  Vlm vlm(vlm_preset("tiny"), 8);
  at::NoGradGuard g;
  VlmBatch batch = tiny_batch(vlm);
  at::Tensor expected = vlm.forward(batch).logits;
  fs::path dir = temp_dir("save32");
  vlm.save_checkpoint(dir.string());
  EXPECT_TRUE(fs::exists(dir / "config.json"));
  EXPECT_FALSE(fs::exists(dir / "adapter_config.json"));
  EXPECT_TRUE(Vlm::load(dir.string())->forward(batch).logits.equal(expected));
  fs::path dir16 = temp_dir("save16");
  vlm.save_checkpoint(dir16.string(), save_as(at::kHalf));
  EXPECT_LT(fs::file_size(dir16 / "model.safetensors"),
            fs::file_size(dir / "model.safetensors") * 0.6);
  expect_close(Vlm::load(dir16.string())->forward(batch).logits, expected, 5e-2);
}

TEST(Vlm, LoadsTheSubFolderLayout) {
  // TinyLLaVA Factory's training output: each part in its own folder with relative names.
  Vlm vlm(vlm_preset("tiny"), 19);
  at::NoGradGuard g;
  fs::path dir = temp_dir("subfolders");
  struct Part {
    const char* folder;
    const char* prefix;
    std::vector<std::pair<std::string, at::Tensor>> tensors;
  };
  Part parts[] = {{"language_model", "language_model.", {}},
                  {"vision_tower", "vision_tower._vision_tower.", {}},
                  {"connector", "connector.", {}}};
  for (const auto& item : vlm.named_parameters())
    for (auto& part : parts)
      if (item.key().rfind(part.prefix, 0) == 0)
        part.tensors.emplace_back(item.key().substr(std::string(part.prefix).size()), item.value());
  for (auto& part : parts) {
    fs::create_directories(dir / part.folder);
    save_safetensors((dir / part.folder / "model.safetensors").string(), part.tensors);
  }
  json top = to_json(vlm.config());
  std::ofstream(dir / "language_model" / "config.json") << top["text_config"].dump();
  std::ofstream(dir / "vision_tower" / "config.json") << top["vision_config"].dump();
  top.erase("text_config");
  top.erase("vision_config");  // the parts' own configs must be used
  std::ofstream(dir / "config.json") << top.dump();
  VlmBatch batch = tiny_batch(vlm);
  EXPECT_TRUE(Vlm::load(dir.string())->forward(batch).logits.equal(vlm.forward(batch).logits));
}

TEST(Vlm, BrokenCheckpointsNameTheTensor) {
  auto message = [](const fs::path& dir) {
    try {
      Vlm::load(dir.string());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string missing = message(
      write_hf_checkpoint("missing", 9, "language_model.model.layers.0.self_attn.dense.bias").dir);
  EXPECT_NE(missing.find("tensor language_model.model.layers.0.self_attn.dense.bias: missing"),
            std::string::npos)
      << missing;
  std::string shape = message(write_hf_checkpoint("shape", 10, "", true).dir);
  EXPECT_NE(shape.find("model.safetensors: tensor language_model.model.layers.1.mlp.fc1.weight: "
                       "expected shape [128, 64], got [129, 64]"),
            std::string::npos)
      << shape;
  HfCheckpoint bad_config = write_hf_checkpoint("badcfg", 11);
  std::ofstream(bad_config.dir / "config.json")
      << R"({"text_config": {"model_type": "gpt2"}, "vision_config": {"model_type": "siglip_vision_model"}})";
  std::string cfg = message(bad_config.dir);
  EXPECT_NE(cfg.find("config.json"), std::string::npos) << cfg;
  EXPECT_NE(cfg.find("\"gpt2\" is not supported"), std::string::npos) << cfg;
  // A projector that does not fit the widths.
  HfCheckpoint bad_proj = write_hf_checkpoint("badproj", 12);
  json j = json::parse(std::ifstream(bad_proj.dir / "config.json"));
  j["connector_type"] = "mlp2y_gelu";
  std::ofstream(bad_proj.dir / "config.json") << j.dump();
  EXPECT_NE(message(bad_proj.dir).find("projector type \"mlp2y_gelu\""), std::string::npos);
}

TEST(Vlm, LoraMergedEqualsUnmergedAndRoundTripsAsPeft) {
  Vlm vlm(vlm_preset("tiny"), 13);
  at::NoGradGuard g;
  VlmBatch batch = tiny_batch(vlm);
  at::Tensor base = vlm.forward(batch).logits;
  EXPECT_EQ(vlm.add_lora(lora(4, 8, 0.05, 3)), 12);
  // B starts at zero: adding an adapter changes nothing until it trains.
  EXPECT_TRUE(vlm.forward(batch).logits.equal(base));
  for (auto& p : vlm.lora_parameters())
    if (p.size(1) == 4)
      p.copy_(at::randn(p.sizes(), at::detail::createCPUGenerator(p.size(0))) * 0.2);
  vlm.eval();  // no dropout
  at::Tensor adapted = vlm.forward(batch).logits;
  EXPECT_GT((adapted - base).abs().max().item<double>(), 1e-3);
  vlm.merge_lora();
  expect_close(vlm.forward(batch).logits, adapted, 1e-4);
  vlm.unmerge_lora();
  expect_close(vlm.forward(batch).logits, adapted, 1e-4);

  fs::path dir = temp_dir("lora");
  vlm.save_checkpoint(dir.string());
  ASSERT_TRUE(fs::exists(dir / "adapter_config.json"));
  auto adapter = SafetensorsFile::open((dir / "adapter_model.safetensors").string());
  EXPECT_TRUE(adapter->has(
      "base_model.model.language_model.model.layers.0.self_attn.q_proj.lora_A.weight"));
  EXPECT_TRUE(adapter->has("base_model.model.language_model.model.layers.1.mlp.fc2.lora_B.weight"));
  json cfg = json::parse(std::ifstream(dir / "adapter_config.json"));
  EXPECT_EQ(cfg["peft_type"], "LORA");
  EXPECT_EQ(cfg["r"], 4);
  // The base file holds base weights only; the adapter is applied (and merged) on load.
  expect_close(Vlm::load(dir.string())->forward(batch).logits, adapted, 1e-4);
  expect_close(Vlm::load(dir.string(), load_with(true, false))->forward(batch).logits, adapted,
               1e-4);
  // (merge + unmerge above rounded the base weights by ~1 ulp: close, not bit-equal)
  expect_close(Vlm::load(dir.string(), load_with(false, true))->forward(batch).logits, base, 1e-4);
  // Saved merged: no adapter files, same outputs.
  fs::path merged = temp_dir("lora_merged");
  vlm.save_checkpoint(merged.string(), save_as(at::kFloat, true));
  EXPECT_FALSE(fs::exists(merged / "adapter_config.json"));
  expect_close(Vlm::load(merged.string())->forward(batch).logits, adapted, 1e-4);
}

TEST(Vlm, BrokenAdaptersAreClearErrors) {
  Vlm vlm(vlm_preset("tiny"), 14);
  vlm.add_lora(lora(4, 8));
  fs::path dir = temp_dir("badlora");
  vlm.save_checkpoint(dir.string());
  json cfg = json::parse(std::ifstream(dir / "adapter_config.json"));
  cfg["r"] = 8;  // shapes no longer fit
  std::ofstream(dir / "adapter_config.json") << cfg.dump();
  try {
    Vlm::load(dir.string());
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lora_A.weight: expected shape [8, 64], got [4, 64]"),
              std::string::npos)
        << e.what();
  }
  cfg["r"] = 4;
  cfg["use_dora"] = true;
  std::ofstream(dir / "adapter_config.json") << cfg.dump();
  EXPECT_THROW(Vlm::load(dir.string()), InputError);
  Vlm plain(vlm_preset("tiny"), 15);
  LoraConfig typo = lora(4, 8);
  typo.target_modules = {"no_such_layer"};
  EXPECT_THROW(plain.add_lora(typo), std::invalid_argument);
}

TEST(Vlm, BatchedGenerationMatchesSinglePrompts) {
  Vlm vlm(vlm_preset("tiny"), 16);
  const int img = vlm.config().image_token_index;
  at::Tensor px = random_pixels(2, 32, 17);
  std::vector<VlmPrompt> prompts = {
      {{5, 6, img, 7, 8}, px[0]}, {{9, img, 10}, px[1]}, {{11, 12, 13}, {}}};
  GenerationOptions opt;
  opt.max_new_tokens = 5;
  auto batched = vlm.generate(prompts, opt);
  for (size_t i = 0; i < prompts.size(); ++i)
    EXPECT_EQ(vlm.generate({prompts[i]}, opt)[0].tokens, batched[i].tokens) << "prompt " << i;
}

// --- the torch-free API -------------------------------------------------------------------------
TEST(Esocialnav, AnswersFromAFolderAndReusesTheCache) {
  std::vector<std::string> corpus = {
      "A chat between a curious user and an artificial intelligence assistant.",
      "The robot should continue moving forward at a moderate speed.",
      "What should the robot do? What do you perceive from the image?"};
  BpeTrainOptions bo;
  bo.vocab_size = 300;
  auto tok = train_bpe(corpus, bo);
  VlmConfig c = vlm_preset("tiny");
  c.lm.vocab_size = 320;
  c.lm.eos_token_id = tok->eos_id;
  Vlm vlm(c, 18);
  fs::path dir = temp_dir("esn");
  vlm.save_checkpoint(dir.string());
  tok->save((dir / "tokenizer.json").string());

  auto model = EsocialnavModel::load(dir.string(), one_thread());
  Image frame;
  frame.width = 48;
  frame.height = 40;
  frame.rgb.resize(48 * 40 * 3);
  for (size_t i = 0; i < frame.rgb.size(); ++i) frame.rgb[i] = static_cast<uint8_t>(i * 7);
  GenerationOptions opt;
  opt.max_new_tokens = 6;
  AskTimings t1, t2;
  std::string a1 = model->ask(frame, {"What should the robot do?"}, opt, &t1);
  std::string a2 = model->ask(frame, {"What should the robot do?"}, opt, &t2);
  EXPECT_EQ(a1, a2);                              // greedy and the cached prefix change nothing
  EXPECT_GT(t1.prompt_tokens, t2.prompt_tokens);  // the second call skipped the system prompt
  EXPECT_EQ(t1.generated_tokens, 6);  // random weights never say eos in 6 tokens (well, rarely)
  EXPECT_GT(t1.image_ms, 0);
  // Same answer as plain generation from the training tokenisation of the rendered prompt.
  TokenizedPrompt prompt =
      tokenize_prompt(*tok, render_question(chat_template("phi"), "What should the robot do?"),
                      vlm.config().image_token_index);
  auto plain = vlm.generate({{prompt.ids, vlm.pixel_values(frame)}}, opt)[0].tokens;
  std::string expected = tok->decode(plain, true);
  expected = expected.substr(expected.find_first_not_of(' '));
  EXPECT_EQ(a1, expected);
  // A dialog's last answer equals asking the whole dialog fresh (no cache state leaks).
  auto dialog = model->ask_dialog(
      frame, {"What do you perceive from the image?", "What should the robot do?"}, opt);
  ASSERT_EQ(dialog.size(), 2u);
  auto fresh = EsocialnavModel::load(dir.string(), one_thread());
  EXPECT_EQ(fresh->ask_dialog(
                frame, {"What do you perceive from the image?", "What should the robot do?"}, opt),
            dialog);
  EXPECT_NE(model->describe().find("siglip_vision_model"), std::string::npos);
  // A missing folder is an InputError naming it.
  EXPECT_THROW(EsocialnavModel::load((dir / "nope").string()), InputError);
}

}  // namespace
}  // namespace socnav::model
