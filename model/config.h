#pragma once
// Model configurations parsed from Hugging Face config.json files: the vision tower (SigLIP,
// CLIP, DINOv2), the language model (Phi, Llama, StableLM), the projector and the TinyLLaVA
// top level that ties them together. Missing keys take the Hugging Face class defaults, so a real
// config.json and a minimal hand-written one both parse; a key of the wrong type, an unknown
// model_type or an unsupported feature throws InputError naming the file and key. Integers are
// read in 64 bits and range-checked (never narrowed: 2^32 + 128 is refused, not read as 128);
// token ids must index the vocabulary. The sizes are then checked against the weights' header
// before anything is allocated (check_checkpoint_tensors, model/checkpoint.h). Torch-free.
#include <array>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace socnav::model {

// ---------------------------------------------------------------------------------------------
// Vision towers.
enum class VisionArch { kSiglip, kClip, kDinov2 };
const char* to_string(VisionArch arch);

struct VisionConfig {
  VisionArch arch = VisionArch::kSiglip;
  int hidden_size = 768;
  int intermediate_size = 3072;
  int num_layers = 12;
  int num_heads = 12;
  int num_channels = 3;
  int image_size = 224;  // px; the position table is (image_size / patch_size)^2 (+1 with CLS)
  int patch_size = 16;   // px
  double layer_norm_eps = 1e-6;
  std::string hidden_act = "gelu_pytorch_tanh";
  bool qkv_bias = true;         // DINOv2 only may turn it off
  double layerscale_value = 1;  // DINOv2 initial layer scale (random init only)

  bool has_cls() const { return arch != VisionArch::kSiglip; }
  int grid() const { return image_size / patch_size; }  // patches per side (floored)
  int num_patches() const { return grid() * grid(); }
  int num_positions() const { return num_patches() + (has_cls() ? 1 : 0); }
  int head_dim() const { return hidden_size / num_heads; }
};

// Accepts a vision config (model_type siglip_vision_model, clip_vision_model, dinov2) or a full
// SigLIP/CLIP config with a nested "vision_config". `where` names the file for errors.
VisionConfig parse_vision_config(const nlohmann::json& j, const std::string& where);
nlohmann::json to_json(const VisionConfig& c);  // HF keys, round-trips through parse

// How each processor turns an image into pixel values (3 x H x W floats).
struct ImageProcessorConfig {
  enum class Resize { kExact, kShortestEdge };  // kExact: to (height, width), no aspect ratio
  Resize resize = Resize::kExact;
  int height = 224, width = 224;  // kExact target
  int shortest_edge = 224;        // kShortestEdge target, then centre crop
  bool center_crop = false;
  int crop_height = 224, crop_width = 224;
  bool pad_to_square = false;  // TinyLLaVA image_aspect_ratio "pad": fill with the mean colour
  double rescale_factor = 1.0 / 255.0;
  std::array<float, 3> mean{0.5f, 0.5f, 0.5f};
  std::array<float, 3> std{0.5f, 0.5f, 0.5f};
  int out_height() const { return center_crop ? crop_height : height; }
  int out_width() const { return center_crop ? crop_width : width; }
};
// The Hugging Face processor defaults for a tower (SiglipImageProcessor, CLIPImageProcessor,
// BitImageProcessor for DINOv2) at the tower's image size.
ImageProcessorConfig default_processor(const VisionConfig& vision);
// Overrides from a preprocessor_config.json (size, crop_size, image_mean, image_std, ...).
ImageProcessorConfig parse_processor_config(const nlohmann::json& j, ImageProcessorConfig base,
                                            const std::string& where);
nlohmann::json to_json(const ImageProcessorConfig& c);

// ---------------------------------------------------------------------------------------------
// Language models.
enum class LmArch { kPhi, kLlama, kStableLm };
const char* to_string(LmArch arch);

struct LmConfig {
  LmArch arch = LmArch::kPhi;
  int vocab_size = 51200;
  int hidden_size = 2048;
  int intermediate_size = 8192;
  int num_layers = 24;
  int num_heads = 32;
  int num_kv_heads = 32;  // < num_heads: grouped-query attention
  int head_dim = 64;      // hidden_size / num_heads unless the config says otherwise
  int max_position_embeddings = 2048;
  double rope_theta = 10000;
  double partial_rotary_factor = 1;  // share of each head's dims that rotate (Phi-2 0.4)
  double norm_eps = 1e-5;
  std::string hidden_act = "gelu_new";
  bool qkv_bias = true;      // q/k/v projections have a bias
  bool o_bias = true;        // output projection (Phi "dense") has a bias
  bool mlp_bias = true;      // MLP projections have a bias
  bool lm_head_bias = true;  // Phi only
  bool tie_word_embeddings = false;
  bool parallel_residual = true;  // Phi: x + attn(ln(x)) + mlp(ln(x)) with one shared norm
  double resid_dropout = 0;       // Phi resid_pdrop, training mode only
  int bos_token_id = -1, eos_token_id = -1, pad_token_id = -1;  // -1 = not set

  bool rms_norm() const { return arch == LmArch::kLlama; }
  bool gated_mlp() const { return arch != LmArch::kPhi; }  // SwiGLU: down(act(gate) * up)
  int rotary_dim() const;                                  // even number of rotated dims per head
  int kv_groups() const { return num_heads / num_kv_heads; }
};

// model_type phi, llama, stablelm (or the older stablelm_epoch). Unsupported features (rope
// scaling on any of them, qk layernorm) are refused with a clear error rather than silently
// ignored.
LmConfig parse_lm_config(const nlohmann::json& j, const std::string& where);
nlohmann::json to_json(const LmConfig& c);

// ---------------------------------------------------------------------------------------------
// Projector between vision width and LM width.
struct ProjectorConfig {
  std::string type = "mlp2x_gelu";  // "mlpNx_gelu", "linear" or "identity"
  int in_features = 0, out_features = 0;
  int mlp_depth() const;  // N of mlpNx_gelu; 1 for linear, 0 for identity
};
ProjectorConfig parse_projector_type(const std::string& type, int in, int out,
                                     const std::string& where);

// ---------------------------------------------------------------------------------------------
// The whole VLM (TinyLLaVA config.json: text_config, vision_config, connector_type, ...).
struct VlmConfig {
  VisionConfig vision;
  LmConfig lm;
  ProjectorConfig projector;
  ImageProcessorConfig processor;
  int vision_feature_layer = -2;  // hidden_states index: 0 = embeddings, -1 = last layer
  // "patch" drops the CLS token of CLIP/DINOv2; "full" keeps every token. SigLIP has no CLS and
  // keeps all patches either way unless drop_first_patch is set (TinyLLaVA's behaviour, which
  // slices off a real patch; a compatibility flag only).
  std::string vision_feature_select_strategy = "patch";
  bool drop_first_patch = false;
  int image_token_index = -200;       // placeholder id in input_ids (TinyLLaVA IMAGE_TOKEN_INDEX)
  std::string chat_template = "phi";  // conv_version
  int model_max_length = 2048;
  // What the first question of a dialog carries in words besides the image (socnav's route
  // and speed sentences, docs/dataset.md "Observation"); empty for models trained on the image
  // alone, which keep their old prompt. Stored as "socnav_prompt_observation".
  std::vector<std::string> prompt_observation;

  // Number of image tokens that reach the LM for one image.
  int image_tokens() const;
  // The encoder layer whose output is used (1-based count of layers to run).
  int layers_to_run() const;
  void validate(const std::string& where) const;
};

// Parses a TinyLLaVA-style config.json. `vision_json`/`lm_json`, when not null, replace the
// nested configs (sub-folder layout: vision_tower/config.json, language_model/config.json).
VlmConfig parse_vlm_config(const nlohmann::json& j, const std::string& where,
                           const nlohmann::json* vision_json = nullptr,
                           const nlohmann::json* lm_json = nullptr);
nlohmann::json to_json(const VlmConfig& c);

// Named configurations for tests and benchmarks: "phi2" (Phi-2 2.7B LM sizes), "tiny-phi",
// "tiny-llama", "tiny-stablelm" (a few layers of width 64), "siglip-so400m", "tiny-siglip",
// "tiny-clip", "tiny-dinov2"; vlm_preset("phi2-siglip"), "tiny" and "esocialnav-tiny" (the
// embedded model's sizes, model/train/configs/esocialnav-tiny.yaml) combine them.
LmConfig lm_preset(const std::string& name);
VisionConfig vision_preset(const std::string& name);
VlmConfig vlm_preset(const std::string& name);

}  // namespace socnav::model
