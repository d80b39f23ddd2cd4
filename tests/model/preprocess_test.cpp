// Image preprocessing (PIL bicubic against an independent reference, the processors' sizing and
// normalisation) and config parsing (the real models' config.json keys, broken configs).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "model/config.h"
#include "model/image_preprocess.h"
#include "common/input_error.h"

namespace socnav::model {
namespace {
using nlohmann::json;

Image pattern(int w, int h, int seed) {
  Image im;
  im.width = w;
  im.height = h;
  im.rgb.resize(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        im.rgb[(static_cast<size_t>(y) * w + x) * 3 + c] =
            static_cast<uint8_t>((x * 37 + y * 91 + c * 53 + seed * 17 + (x * y) % 29) % 256);
  return im;
}

// Independent reference: the same convolution in plain double arithmetic (the PIL definition
// without its fixed-point), rounding to 8 bits between the passes as PIL does.
std::vector<double> reference_axis(const std::vector<double>& in, int out_size) {
  const int n = static_cast<int>(in.size());
  const double scale = static_cast<double>(n) / out_size, support = 2.0 * std::max(scale, 1.0);
  auto cubic = [](double x) {
    x = std::abs(x);
    if (x < 1) return 1.5 * x * x * x - 2.5 * x * x + 1;
    if (x < 2) return -0.5 * x * x * x + 2.5 * x * x - 4 * x + 2;
    return 0.0;
  };
  std::vector<double> out(out_size);
  for (int i = 0; i < out_size; ++i) {
    const double center = (i + 0.5) * scale;
    double acc = 0, norm = 0;
    for (int j = std::max(0, static_cast<int>(center - support + 0.5));
         j < std::min(n, static_cast<int>(center + support + 0.5)); ++j) {
      const double w = cubic((j - center + 0.5) / std::max(scale, 1.0));
      acc += w * in[j];
      norm += w;
    }
    out[i] = std::clamp(std::round(acc / norm), 0.0, 255.0);
  }
  return out;
}

Image reference_resize(const Image& im, int w, int h) {
  Image mid{w, im.height, std::vector<uint8_t>(static_cast<size_t>(w) * im.height * 3)};
  for (int y = 0; y < im.height; ++y)
    for (int c = 0; c < 3; ++c) {
      std::vector<double> row(im.width);
      for (int x = 0; x < im.width; ++x) row[x] = im.pixel(x, y)[c];
      auto r = w == im.width ? row : reference_axis(row, w);
      for (int x = 0; x < w; ++x)
        mid.rgb[(static_cast<size_t>(y) * w + x) * 3 + c] = static_cast<uint8_t>(r[x]);
    }
  Image out{w, h, std::vector<uint8_t>(static_cast<size_t>(w) * h * 3)};
  for (int x = 0; x < w; ++x)
    for (int c = 0; c < 3; ++c) {
      std::vector<double> col(im.height);
      for (int y = 0; y < im.height; ++y) col[y] = mid.pixel(x, y)[c];
      auto r = h == im.height ? col : reference_axis(col, h);
      for (int y = 0; y < h; ++y)
        out.rgb[(static_cast<size_t>(y) * w + x) * 3 + c] = static_cast<uint8_t>(r[y]);
    }
  return out;
}

TEST(Preprocess, BicubicMatchesTheReferenceWithinFixedPointRounding) {
  const Image src = pattern(61, 47, 1);
  for (auto [w, h] : {std::pair{24, 24}, {96, 96}, {61, 20}, {130, 47}, {7, 5}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    Image ours = resize_bicubic(src, w, h), ref = reference_resize(src, w, h);
    ASSERT_EQ(ours.width, w);
    ASSERT_EQ(ours.height, h);
    int worst = 0;
    long off = 0;
    for (size_t i = 0; i < ours.rgb.size(); ++i) {
      int d = std::abs(int(ours.rgb[i]) - int(ref.rgb[i]));
      worst = std::max(worst, d);
      off += d > 0;
    }
    // PIL's 22-bit weights differ from exact arithmetic only at rounding ties (and their
    // propagation through the second pass).
    EXPECT_LE(worst, 2);
    EXPECT_LT(off, static_cast<long>(ours.rgb.size() / 50));
  }
  // Same size is a copy; a flat image stays flat (weights sum to one, overshoot clipped).
  EXPECT_EQ(resize_bicubic(src, 61, 47).rgb, src.rgb);
  Image flat{10, 10, std::vector<uint8_t>(300, 200)};
  for (uint8_t v : resize_bicubic(flat, 33, 7).rgb) EXPECT_EQ(v, 200);
}

TEST(Preprocess, SiglipProcessorResizesExactlyAndNormalises) {
  ImageProcessorConfig p =
      default_processor(vision_preset("tiny-siglip"));  // 32 x 32, mean/std 0.5
  Image im = pattern(50, 20, 2);                   // aspect not kept
  std::vector<float> px = preprocess_image(im, p);
  ASSERT_EQ(px.size(), 3u * 32 * 32);
  Image resized = resize_bicubic(im, 32, 32);
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 32 * 32; i += 97) {
      float x = static_cast<float>(resized.rgb[i * 3 + c] * (1.0 / 255.0));
      EXPECT_EQ(px[c * 1024 + i], (x - 0.5f) / 0.5f);
    }
  Image empty;
  EXPECT_THROW(preprocess_image(empty, p), InputError);
  Image short_buffer{4, 4, std::vector<uint8_t>(10)};
  EXPECT_THROW(preprocess_image(short_buffer, p), InputError);
}

TEST(Preprocess, ClipResizesTheShortestEdgeThenCropsTheCentre) {
  VisionConfig v = vision_preset("tiny-clip");
  ImageProcessorConfig p = default_processor(v);
  EXPECT_EQ(p.resize, ImageProcessorConfig::Resize::kShortestEdge);
  EXPECT_FLOAT_EQ(p.mean[0], 0.48145466f);
  Image im = pattern(64, 40, 3);  // -> 51 x 32 (int(32 * 64 / 40) = 51), crop 32 x 32 at x 9
  std::vector<float> px = preprocess_image(im, p);
  ASSERT_EQ(px.size(), 3u * 32 * 32);
  Image expected = center_crop(resize_bicubic(im, 51, 32), 32, 32);
  Image by_hand = resize_bicubic(im, 51, 32);
  EXPECT_EQ(expected.pixel(0, 0)[1], by_hand.pixel(9, 0)[1]);
  const float x = static_cast<float>(expected.pixel(5, 7)[1] * (1.0 / 255.0));
  EXPECT_EQ(px[1 * 1024 + 7 * 32 + 5], (x - 0.4578275f) / 0.26130258f);
  // Pad to square (TinyLLaVA "pad"): the mean colour around the frame.
  Image sq = pad_to_square(pattern(6, 2, 4), {127, 127, 127});
  EXPECT_EQ(sq.width, 6);
  EXPECT_EQ(sq.height, 6);
  EXPECT_EQ(sq.pixel(0, 0)[0], 127);
  EXPECT_EQ(sq.pixel(3, 2)[0], pattern(6, 2, 4).pixel(3, 0)[0]);
}

TEST(Config, ParsesTheRealModelsConfigs) {
  // Abridged from the Hugging Face hub config.json files of the paper's models.
  LmConfig phi = parse_lm_config(json::parse(R"({"model_type": "phi", "vocab_size": 51200,
      "hidden_size": 2560, "intermediate_size": 10240, "num_hidden_layers": 32,
      "num_attention_heads": 32, "num_key_value_heads": 32, "partial_rotary_factor": 0.4,
      "hidden_act": "gelu_new", "layer_norm_eps": 1e-05, "max_position_embeddings": 2048,
      "rope_theta": 10000.0, "bos_token_id": 50256, "eos_token_id": 50256, "resid_pdrop": 0.1,
      "tie_word_embeddings": false, "qk_layernorm": false})"),
                                 "phi-2/config.json");
  EXPECT_EQ(phi.head_dim, 80);
  EXPECT_EQ(phi.rotary_dim(), 32);
  EXPECT_TRUE(phi.parallel_residual && phi.lm_head_bias && !phi.gated_mlp());
  EXPECT_EQ(phi.eos_token_id, 50256);
  LmConfig llama = parse_lm_config(json::parse(R"({"model_type": "llama", "vocab_size": 32000,
      "hidden_size": 2048, "intermediate_size": 5632, "num_hidden_layers": 22,
      "num_attention_heads": 32, "num_key_value_heads": 4, "hidden_act": "silu",
      "rms_norm_eps": 1e-05, "max_position_embeddings": 2048, "rope_scaling": null,
      "bos_token_id": 1, "eos_token_id": 2, "tie_word_embeddings": false})"),
                                   "tinyllama.json");
  EXPECT_EQ(llama.kv_groups(), 8);
  EXPECT_EQ(llama.rotary_dim(), 64);
  EXPECT_TRUE(llama.rms_norm() && !llama.qkv_bias && !llama.lm_head_bias);
  LmConfig stablelm =
      parse_lm_config(json::parse(R"({"model_type": "stablelm", "vocab_size": 100352,
      "hidden_size": 2048, "intermediate_size": 5632, "num_hidden_layers": 24,
      "num_attention_heads": 32, "num_key_value_heads": 32, "partial_rotary_factor": 0.25,
      "use_qkv_bias": true, "use_parallel_residual": false, "layer_norm_eps": 1e-05,
      "hidden_act": "silu", "max_position_embeddings": 4096, "eos_token_id": 100257})"),
                      "stablelm.json");
  EXPECT_EQ(stablelm.rotary_dim(), 16);
  EXPECT_TRUE(stablelm.qkv_bias && !stablelm.o_bias && !stablelm.rms_norm() &&
              !stablelm.parallel_residual);
  LmConfig epoch = parse_lm_config(json::parse(R"({"model_type": "stablelm_epoch", "rope_pct": 0.25,
      "norm_eps": 1e-05, "hidden_size": 64, "num_attention_heads": 4})"),
                                   "old.json");
  EXPECT_EQ(epoch.rotary_dim(), 4);

  VisionConfig siglip = parse_vision_config(json::parse(R"({"model_type": "siglip",
      "vision_config": {"hidden_size": 1152, "image_size": 384, "intermediate_size": 4304,
      "num_attention_heads": 16, "num_hidden_layers": 27, "patch_size": 14}})"),
                                            "siglip.json");
  EXPECT_EQ(siglip.arch, VisionArch::kSiglip);
  EXPECT_EQ(siglip.num_patches(), 729);
  EXPECT_EQ(siglip.hidden_act, "gelu_pytorch_tanh");
  VisionConfig clip = parse_vision_config(json::parse(R"({"model_type": "clip_vision_model",
      "hidden_size": 1024, "image_size": 336, "intermediate_size": 4096,
      "num_attention_heads": 16, "num_hidden_layers": 24, "patch_size": 14})"),
                                          "clip.json");
  EXPECT_EQ(clip.num_positions(), 577);
  EXPECT_EQ(clip.hidden_act, "quick_gelu");
  VisionConfig dino =
      parse_vision_config(json::parse(R"({"model_type": "dinov2", "hidden_size": 1024,
      "image_size": 518, "mlp_ratio": 4, "num_attention_heads": 16, "num_hidden_layers": 24,
      "patch_size": 14, "layerscale_value": 1.0})"),
                          "dinov2.json");
  EXPECT_EQ(dino.intermediate_size, 4096);
  EXPECT_EQ(dino.num_positions(), 37 * 37 + 1);
  EXPECT_EQ(default_processor(dino).crop_height, 224);  // 16 x 16 patches after interpolation

  // The whole TinyLLaVA config: paper's best configuration.
  json top = {{"connector_type", "mlp2x_gelu"},
              {"vision_feature_layer", -2},
              {"vision_feature_select_strategy", "patch"},
              {"text_config", to_json(phi)},
              {"vision_config", to_json(siglip)}};
  VlmConfig vlm = parse_vlm_config(top, "config.json");
  EXPECT_EQ(vlm.image_tokens(), 729);  // all patches, not TinyLLaVA's 728
  EXPECT_EQ(vlm.layers_to_run(), 26);
  top["socnav_drop_first_patch"] = true;
  EXPECT_EQ(parse_vlm_config(top, "config.json").image_tokens(), 728);
  // Round trip through to_json.
  VlmConfig again = parse_vlm_config(to_json(vlm), "again.json");
  EXPECT_EQ(again.lm.rotary_dim(), 32);
  EXPECT_EQ(again.vision.num_layers, 27);
  EXPECT_EQ(again.projector.mlp_depth(), 2);
}

TEST(Config, BrokenConfigsNameFileAndKey) {
  auto message = [](const std::string& text) {
    try {
      parse_lm_config(json::parse(text), "cfg.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"model_type": "phi", "hidden_size": "big"})")
                .find("cfg.json: key \"hidden_size\": expected an integer"),
            std::string::npos);
  EXPECT_NE(message(R"({"model_type": "mamba"})").find("\"mamba\" is not supported"),
            std::string::npos);
  EXPECT_NE(message(R"({"model_type": "llama", "rope_scaling": {"type": "linear", "factor": 2}})")
                .find("rope_scaling"),
            std::string::npos);
  EXPECT_NE(message(R"({"model_type": "phi", "hidden_size": 60, "num_attention_heads": 7})")
                .find("not a multiple"),
            std::string::npos);
  EXPECT_NE(message(R"({"model_type": "phi", "num_hidden_layers": 0})").find("expected > 0"),
            std::string::npos);
  EXPECT_THROW(parse_vision_config(json::parse(R"({"model_type": "vit"})"), "v.json"), InputError);
  json top = {{"text_config", to_json(lm_preset("tiny-phi"))},
              {"vision_config", to_json(vision_preset("tiny-siglip"))},
              {"vision_feature_layer", -9}};
  EXPECT_THROW(parse_vlm_config(top, "top.json"), InputError);
  top.erase("vision_feature_layer");
  top.erase("vision_config");
  EXPECT_THROW(parse_vlm_config(top, "top.json"), InputError);
}

}  // namespace
}  // namespace socnav::model
