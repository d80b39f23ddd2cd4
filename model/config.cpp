#include "model/config.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <tuple>

#include "common/input_error.h"

namespace socnav::model {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& where, const std::string& message) {
  throw InputError({where, 0, 0}, message);
}

// Integer lookup with a default and an inclusive range, read as 64 bits so that nothing outside
// [lo, hi] is narrowed into it.
int64_t get_int(const json& j, const char* key, int64_t fallback, const std::string& where,
                int64_t lo, int64_t hi) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return fallback;
  const std::string range = lo == 1 ? "> 0 and <= " + std::to_string(hi)
                                    : "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!it->is_number_integer())
    fail(where,
         std::string("key \"") + key + "\": expected an integer " + range + ", got " + it->dump());
  const bool in_range =
      it->is_number_unsigned()
          ? it->get<std::uint64_t>() <= static_cast<std::uint64_t>(std::max<int64_t>(hi, 0)) &&
                static_cast<int64_t>(it->get<std::uint64_t>()) >= lo
          : it->get<int64_t>() >= lo && it->get<int64_t>() <= hi;
  if (!in_range)
    fail(where, std::string("key \"") + key + "\": expected " + range + ", got " + it->dump());
  return it->is_number_unsigned() ? static_cast<int64_t>(it->get<std::uint64_t>())
                                  : it->get<int64_t>();
}

int get_size(const json& j, const char* key, int fallback, const std::string& where, int hi) {
  return static_cast<int>(get_int(j, key, fallback, where, 1, hi));
}

// Typed lookup with a default: a present key of the wrong type is an error, null means default
// (Hugging Face writes null for unset optional fields).
template <typename T>
T get(const json& j, const char* key, T fallback, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return fallback;
  try {
    if constexpr (std::is_same_v<T, bool>) {
      if (!it->is_boolean()) throw std::invalid_argument("");
    } else if constexpr (std::is_integral_v<T>) {
      // No silent narrowing: 2^32 + 128 must not become 128.
      return static_cast<T>(get_int(j, key, fallback, where, std::numeric_limits<T>::min(),
                                    std::numeric_limits<T>::max()));
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!it->is_number()) throw std::invalid_argument("");
      if (!std::isfinite(it->get<double>()))
        fail(where,
             std::string("key \"") + key + "\": expected a finite number, got " + it->dump());
    } else {
      if (!it->is_string()) throw std::invalid_argument("");
    }
    return it->get<T>();
  } catch (const std::exception&) {
    fail(where, std::string("key \"") + key + "\": expected " +
                    (std::is_same_v<T, bool>       ? "a boolean"
                     : std::is_integral_v<T>       ? "an integer"
                     : std::is_floating_point_v<T> ? "a number"
                                                   : "a string") +
                    ", got " + it->dump());
  }
}

// An id that HF may write as an int or a list of ints (eos_token_id: [2, 32000]): first one.
// -1 (or null) means unset; anything else must be a real id (checked against the vocabulary by
// check_token_id once vocab_size is known).
int get_token_id(const json& j, const char* key, int fallback, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return fallback;
  const int64_t kMaxId = std::numeric_limits<int>::max();
  if (it->is_number_integer())
    return static_cast<int>(get_int(j, key, fallback, where, -1, kMaxId));
  if (it->is_array() && !it->empty()) {
    json first = json::object();
    for (const auto& id : *it) {
      first[key] = id;
      get_int(first, key, -1, where, -1, kMaxId);  // every id of the list, in range
    }
    first[key] = (*it)[0];
    return static_cast<int>(get_int(first, key, -1, where, -1, kMaxId));
  }
  fail(where, std::string("key \"") + key + "\": expected a token id, got " + it->dump());
}

// A token id the config names must index the embedding table (an eos the model can never emit
// would let generation run to max_tokens without a word).
void check_token_id(const json& j, const char* key, int vocab_size, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return;
  std::vector<json> ids =
      it->is_array() ? std::vector<json>(it->begin(), it->end()) : std::vector<json>{*it};
  for (const auto& id : ids)
    if (id.is_number_integer() && id.get<int64_t>() >= vocab_size)
      fail(where, std::string("key \"") + key + "\": token id " + id.dump() +
                      " is outside the vocabulary (vocab_size " + std::to_string(vocab_size) + ")");
}

// Upper bounds on config sizes: far above any released model, far below what overflows an int
// in the shape arithmetic (a grid squared, vocab x hidden in 64 bits). The exact sizes are then
// checked against the weights' header before anything is allocated (model/checkpoint.h).
constexpr int kMaxWidth = 1 << 20;      // hidden, intermediate, head_dim, heads
constexpr int kMaxVocab = 1 << 24;      // vocab_size
constexpr int kMaxLayers = 1 << 12;     // num_hidden_layers
constexpr int kMaxImagePx = 1 << 14;    // image_size, patch_size, processor sizes
constexpr int kMaxChannels = 64;        // num_channels
constexpr int kMaxPositions = 1 << 24;  // max_position_embeddings, tokenizer_model_max_length

void require_positive(int value, const char* key, const std::string& where) {
  if (value <= 0)
    fail(where, std::string("key \"") + key + "\": expected > 0, got " + std::to_string(value));
}

const std::array<float, 3> kClipMean{0.48145466f, 0.4578275f, 0.40821073f};
const std::array<float, 3> kClipStd{0.26862954f, 0.26130258f, 0.27577711f};
const std::array<float, 3> kImagenetMean{0.485f, 0.456f, 0.406f};
const std::array<float, 3> kImagenetStd{0.229f, 0.224f, 0.225f};

std::array<float, 3> get_triplet(const json& j, const char* key, std::array<float, 3> fallback,
                                 const std::string& where) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return fallback;
  if (it->is_number()) {
    float v = it->get<float>();
    return {v, v, v};
  }
  if (!it->is_array() || it->size() != 3)
    fail(where, std::string("key \"") + key + "\": expected 3 numbers, got " + it->dump());
  std::array<float, 3> out{};
  for (int i = 0; i < 3; ++i) {
    if (!(*it)[i].is_number())
      fail(where, std::string("key \"") + key + "\": expected 3 numbers, got " + it->dump());
    out[i] = (*it)[i].get<float>();
  }
  return out;
}

}  // namespace

const char* to_string(VisionArch arch) {
  switch (arch) {
    case VisionArch::kSiglip:
      return "siglip_vision_model";
    case VisionArch::kClip:
      return "clip_vision_model";
    case VisionArch::kDinov2:
      return "dinov2";
  }
  return "?";
}

const char* to_string(LmArch arch) {
  switch (arch) {
    case LmArch::kPhi:
      return "phi";
    case LmArch::kLlama:
      return "llama";
    case LmArch::kStableLm:
      return "stablelm";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------
VisionConfig parse_vision_config(const json& j_in, const std::string& where) {
  if (!j_in.is_object()) fail(where, "vision config: expected a JSON object");
  const std::string model_type = get<std::string>(j_in, "model_type", "", where);
  // A full SigLIP / CLIP config nests the vision part.
  if ((model_type == "siglip" || model_type == "clip") && j_in.contains("vision_config")) {
    json nested = j_in["vision_config"];
    if (!nested.contains("model_type")) nested["model_type"] = model_type + "_vision_model";
    return parse_vision_config(nested, where);
  }
  VisionConfig c;
  const json& j = j_in;
  if (model_type == "siglip_vision_model" || model_type == "siglip") {
    c.arch = VisionArch::kSiglip;
    c.hidden_act = "gelu_pytorch_tanh";
    c.layer_norm_eps = 1e-6;
  } else if (model_type == "clip_vision_model" || model_type == "clip") {
    c.arch = VisionArch::kClip;
    c.hidden_act = "quick_gelu";
    c.layer_norm_eps = 1e-5;
    c.patch_size = 32;
  } else if (model_type == "dinov2") {
    c.arch = VisionArch::kDinov2;
    c.hidden_act = "gelu";
    c.layer_norm_eps = 1e-6;
    c.patch_size = 14;
  } else {
    fail(where, "vision config: model_type \"" + model_type +
                    "\" is not supported (known: siglip_vision_model, clip_vision_model, dinov2)");
  }
  c.hidden_size = get_size(j, "hidden_size", c.hidden_size, where, kMaxWidth);
  c.num_layers = get_size(j, "num_hidden_layers", c.num_layers, where, kMaxLayers);
  c.num_heads = get_size(j, "num_attention_heads", c.num_heads, where, kMaxWidth);
  c.num_channels = get_size(j, "num_channels", c.num_channels, where, kMaxChannels);
  c.image_size = get_size(j, "image_size", c.image_size, where, kMaxImagePx);
  c.patch_size = get_size(j, "patch_size", c.patch_size, where, kMaxImagePx);
  c.layer_norm_eps = get<double>(j, "layer_norm_eps", c.layer_norm_eps, where);
  c.hidden_act = get<std::string>(j, "hidden_act", c.hidden_act, where);
  if (c.arch == VisionArch::kDinov2) {
    double mlp_ratio = get<double>(j, "mlp_ratio", 4.0, where);
    const double intermediate = c.hidden_size * mlp_ratio;
    if (!(intermediate >= 1 && intermediate <= kMaxWidth))
      fail(where, "key \"mlp_ratio\": " + std::to_string(mlp_ratio) + " x hidden_size " +
                      std::to_string(c.hidden_size) + " is out of range [1, " +
                      std::to_string(kMaxWidth) + "]");
    c.intermediate_size = static_cast<int>(intermediate);
    c.qkv_bias = get<bool>(j, "qkv_bias", true, where);
    c.layerscale_value = get<double>(j, "layerscale_value", 1.0, where);
    if (get<bool>(j, "use_swiglu_ffn", false, where))
      fail(where, "dinov2: use_swiglu_ffn (the giant model) is not supported");
  } else {
    c.intermediate_size = get_size(j, "intermediate_size", c.intermediate_size, where, kMaxWidth);
  }
  require_positive(c.hidden_size, "hidden_size", where);
  require_positive(c.num_layers, "num_hidden_layers", where);
  require_positive(c.num_heads, "num_attention_heads", where);
  require_positive(c.intermediate_size, "intermediate_size", where);
  require_positive(c.image_size, "image_size", where);
  require_positive(c.patch_size, "patch_size", where);
  if (c.hidden_size % c.num_heads != 0)
    fail(where, "hidden_size " + std::to_string(c.hidden_size) +
                    " is not a multiple of num_attention_heads " + std::to_string(c.num_heads));
  // No multiple required: the patch conv floors (SigLIP so400m: 384 px / 14 = 27 patches).
  if (c.image_size < c.patch_size)
    fail(where, "image_size " + std::to_string(c.image_size) + " is smaller than patch_size " +
                    std::to_string(c.patch_size));
  return c;
}

json to_json(const VisionConfig& c) {
  json j = {{"model_type", to_string(c.arch)},   {"hidden_size", c.hidden_size},
            {"num_hidden_layers", c.num_layers}, {"num_attention_heads", c.num_heads},
            {"num_channels", c.num_channels},    {"image_size", c.image_size},
            {"patch_size", c.patch_size},        {"layer_norm_eps", c.layer_norm_eps},
            {"hidden_act", c.hidden_act}};
  if (c.arch == VisionArch::kDinov2) {
    j["mlp_ratio"] = static_cast<double>(c.intermediate_size) / c.hidden_size;
    j["qkv_bias"] = c.qkv_bias;
    j["layerscale_value"] = c.layerscale_value;
  } else {
    j["intermediate_size"] = c.intermediate_size;
  }
  return j;
}

ImageProcessorConfig default_processor(const VisionConfig& v) {
  ImageProcessorConfig p;
  switch (v.arch) {
    case VisionArch::kSiglip:  // SiglipImageProcessor: resize to size x size, mean/std 0.5
      p.resize = ImageProcessorConfig::Resize::kExact;
      p.height = p.width = v.image_size;
      break;
    case VisionArch::kClip:  // CLIPImageProcessor: shortest edge, centre crop, CLIP mean/std
      p.resize = ImageProcessorConfig::Resize::kShortestEdge;
      p.shortest_edge = v.image_size;
      p.center_crop = true;
      p.crop_height = p.crop_width = v.image_size;
      p.mean = kClipMean;
      p.std = kClipStd;
      break;
    case VisionArch::kDinov2:  // BitImageProcessor: shortest edge 256, crop 224, ImageNet
      p.resize = ImageProcessorConfig::Resize::kShortestEdge;
      p.shortest_edge = 256;
      p.center_crop = true;
      p.crop_height = p.crop_width = 224;
      p.mean = kImagenetMean;
      p.std = kImagenetStd;
      break;
  }
  return p;
}

ImageProcessorConfig parse_processor_config(const json& j, ImageProcessorConfig p,
                                            const std::string& where) {
  if (!j.is_object()) fail(where, "preprocessor config: expected a JSON object");
  if (get<bool>(j, "do_resize", true, where) == false)
    fail(where, "preprocessor config: do_resize false is not supported");
  if (auto it = j.find("size"); it != j.end() && !it->is_null()) {
    if (it->is_number_integer()) {
      // Older configs: an int means shortest edge for CLIP-style processors, square otherwise.
      if (p.resize == ImageProcessorConfig::Resize::kShortestEdge)
        p.shortest_edge = get_size(j, "size", 0, where, kMaxImagePx);
      else
        p.height = p.width = get_size(j, "size", 0, where, kMaxImagePx);
    } else if (it->is_object()) {
      if (it->contains("shortest_edge")) {
        p.resize = ImageProcessorConfig::Resize::kShortestEdge;
        p.shortest_edge = get_size(*it, "shortest_edge", p.shortest_edge, where, kMaxImagePx);
      } else {
        p.resize = ImageProcessorConfig::Resize::kExact;
        p.height = get_size(*it, "height", p.height, where, kMaxImagePx);
        p.width = get_size(*it, "width", p.width, where, kMaxImagePx);
      }
    } else {
      fail(where, "key \"size\": expected an integer or an object, got " + it->dump());
    }
  }
  p.center_crop = get<bool>(j, "do_center_crop", p.center_crop, where);
  if (auto it = j.find("crop_size"); it != j.end() && !it->is_null()) {
    if (it->is_number_integer()) {
      p.crop_height = p.crop_width = get_size(j, "crop_size", 0, where, kMaxImagePx);
    } else if (it->is_object()) {
      p.crop_height = get_size(*it, "height", p.crop_height, where, kMaxImagePx);
      p.crop_width = get_size(*it, "width", p.crop_width, where, kMaxImagePx);
    } else {
      fail(where, "key \"crop_size\": expected an integer or an object, got " + it->dump());
    }
  }
  if (get<bool>(j, "do_rescale", true, where))
    p.rescale_factor = get<double>(j, "rescale_factor", p.rescale_factor, where);
  else
    p.rescale_factor = 1.0;
  if (get<bool>(j, "do_normalize", true, where)) {
    p.mean = get_triplet(j, "image_mean", p.mean, where);
    p.std = get_triplet(j, "image_std", p.std, where);
  } else {
    p.mean = {0, 0, 0};
    p.std = {1, 1, 1};
  }
  for (float s : p.std)
    if (!(s > 0)) fail(where, "key \"image_std\": expected positive numbers");
  require_positive(p.out_height(), "size/crop_size height", where);
  require_positive(p.out_width(), "size/crop_size width", where);
  return p;
}

json to_json(const ImageProcessorConfig& p) {
  json j;
  if (p.resize == ImageProcessorConfig::Resize::kExact)
    j["size"] = {{"height", p.height}, {"width", p.width}};
  else
    j["size"] = {{"shortest_edge", p.shortest_edge}};
  j["do_resize"] = true;
  j["resample"] = 3;  // PIL bicubic
  j["do_center_crop"] = p.center_crop;
  if (p.center_crop) j["crop_size"] = {{"height", p.crop_height}, {"width", p.crop_width}};
  j["do_rescale"] = true;
  j["rescale_factor"] = p.rescale_factor;
  j["do_normalize"] = true;
  j["image_mean"] = p.mean;
  j["image_std"] = p.std;
  return j;
}

// ---------------------------------------------------------------------------------------------
int LmConfig::rotary_dim() const {
  if (arch == LmArch::kLlama) return head_dim;
  return static_cast<int>(head_dim * partial_rotary_factor);
}

LmConfig parse_lm_config(const json& j, const std::string& where) {
  if (!j.is_object()) fail(where, "language model config: expected a JSON object");
  const std::string model_type = get<std::string>(j, "model_type", "", where);
  LmConfig c;
  if (model_type == "phi") {
    c.arch = LmArch::kPhi;
    c.vocab_size = 51200;
    c.hidden_size = 2048;
    c.intermediate_size = 8192;
    c.num_layers = 24;
    c.num_heads = 32;
    c.hidden_act = "gelu_new";
    c.partial_rotary_factor = get<double>(j, "partial_rotary_factor", 0.5, where);
    c.norm_eps = get<double>(j, "layer_norm_eps", 1e-5, where);
    c.qkv_bias = c.o_bias = c.mlp_bias = c.lm_head_bias = true;
    c.parallel_residual = true;
    c.resid_dropout = get<double>(j, "resid_pdrop", 0.0, where);
    c.bos_token_id = 1;
    c.eos_token_id = 2;
    if (get<bool>(j, "qk_layernorm", false, where))
      fail(where, "phi: qk_layernorm is not supported");
  } else if (model_type == "llama") {
    c.arch = LmArch::kLlama;
    c.vocab_size = 32000;
    c.hidden_size = 4096;
    c.intermediate_size = 11008;
    c.num_layers = 32;
    c.num_heads = 32;
    c.hidden_act = "silu";
    c.norm_eps = get<double>(j, "rms_norm_eps", 1e-6, where);
    c.qkv_bias = c.o_bias = get<bool>(j, "attention_bias", false, where);
    c.mlp_bias = get<bool>(j, "mlp_bias", false, where);
    c.lm_head_bias = false;
    c.parallel_residual = false;
    c.bos_token_id = 1;
    c.eos_token_id = 2;
  } else if (model_type == "stablelm" || model_type == "stablelm_epoch") {
    // stablelm_epoch is the older remote-code name of the same network (rope_pct, norm_eps).
    c.arch = LmArch::kStableLm;
    c.vocab_size = 50304;
    c.hidden_size = 2560;
    c.intermediate_size = 6912;
    c.num_layers = 32;
    c.num_heads = 32;
    c.hidden_act = "silu";
    c.max_position_embeddings = 4096;
    c.partial_rotary_factor =
        get<double>(j, "partial_rotary_factor", get<double>(j, "rope_pct", 0.25, where), where);
    c.norm_eps = get<double>(j, "layer_norm_eps", get<double>(j, "norm_eps", 1e-5, where), where);
    c.qkv_bias = get<bool>(j, "use_qkv_bias", false, where);
    c.o_bias = c.mlp_bias = c.lm_head_bias = false;
    c.parallel_residual = get<bool>(j, "use_parallel_residual", false, where);
    c.bos_token_id = 0;
    c.eos_token_id = 0;
    if (get<bool>(j, "qk_layernorm", false, where))
      fail(where, "stablelm: qk_layernorm is not supported");
  } else {
    fail(where, "language model config: model_type \"" + model_type +
                    "\" is not supported (known: phi, llama, stablelm)");
  }
  // Rope scaling (linear, dynamic, yarn, longrope, su) changes every position's rotation: a
  // model that needs it answers garbage without it, so any architecture refuses it.
  if (auto it = j.find("rope_scaling"); it != j.end() && !it->is_null())
    fail(where, "key \"rope_scaling\": not supported (" + model_type + "), got " + it->dump());
  c.vocab_size = get_size(j, "vocab_size", c.vocab_size, where, kMaxVocab);
  c.hidden_size = get_size(j, "hidden_size", c.hidden_size, where, kMaxWidth);
  c.intermediate_size = get_size(j, "intermediate_size", c.intermediate_size, where, kMaxWidth);
  c.num_layers = get_size(j, "num_hidden_layers", c.num_layers, where, kMaxLayers);
  c.num_heads = get_size(j, "num_attention_heads", c.num_heads, where, kMaxWidth);
  c.num_kv_heads = get_size(j, "num_key_value_heads", c.num_heads, where, kMaxWidth);
  c.max_position_embeddings =
      get_size(j, "max_position_embeddings", c.max_position_embeddings, where, kMaxPositions);
  c.rope_theta = get<double>(j, "rope_theta", c.rope_theta, where);
  c.hidden_act = get<std::string>(j, "hidden_act", c.hidden_act, where);
  c.tie_word_embeddings = get<bool>(j, "tie_word_embeddings", c.tie_word_embeddings, where);
  c.bos_token_id = get_token_id(j, "bos_token_id", c.bos_token_id, where);
  c.eos_token_id = get_token_id(j, "eos_token_id", c.eos_token_id, where);
  c.pad_token_id = get_token_id(j, "pad_token_id", c.pad_token_id, where);
  for (const char* key : {"bos_token_id", "eos_token_id", "pad_token_id"})
    check_token_id(j, key, c.vocab_size, where);
  require_positive(c.vocab_size, "vocab_size", where);
  require_positive(c.hidden_size, "hidden_size", where);
  require_positive(c.intermediate_size, "intermediate_size", where);
  require_positive(c.num_layers, "num_hidden_layers", where);
  require_positive(c.num_heads, "num_attention_heads", where);
  require_positive(c.num_kv_heads, "num_key_value_heads", where);
  require_positive(c.max_position_embeddings, "max_position_embeddings", where);
  if (c.hidden_size % c.num_heads != 0)
    fail(where, "hidden_size " + std::to_string(c.hidden_size) +
                    " is not a multiple of num_attention_heads " + std::to_string(c.num_heads));
  c.head_dim = get_size(j, "head_dim", c.hidden_size / c.num_heads, where, kMaxWidth);
  require_positive(c.head_dim, "head_dim", where);
  if (c.num_heads % c.num_kv_heads != 0)
    fail(where, "num_attention_heads " + std::to_string(c.num_heads) +
                    " is not a multiple of num_key_value_heads " + std::to_string(c.num_kv_heads));
  if (!(c.partial_rotary_factor > 0 && c.partial_rotary_factor <= 1))
    fail(where, "partial_rotary_factor must be in (0, 1]");
  if (c.rotary_dim() % 2 != 0 || c.rotary_dim() == 0)
    fail(where, "rotary dimension " + std::to_string(c.rotary_dim()) +
                    " (head_dim x partial_rotary_factor) must be even and positive");
  return c;
}

json to_json(const LmConfig& c) {
  json j = {{"model_type", to_string(c.arch)},
            {"vocab_size", c.vocab_size},
            {"hidden_size", c.hidden_size},
            {"intermediate_size", c.intermediate_size},
            {"num_hidden_layers", c.num_layers},
            {"num_attention_heads", c.num_heads},
            {"num_key_value_heads", c.num_kv_heads},
            {"max_position_embeddings", c.max_position_embeddings},
            {"rope_theta", c.rope_theta},
            {"hidden_act", c.hidden_act},
            {"tie_word_embeddings", c.tie_word_embeddings}};
  if (c.head_dim != c.hidden_size / c.num_heads) j["head_dim"] = c.head_dim;
  switch (c.arch) {
    case LmArch::kPhi:
      j["architectures"] = {"PhiForCausalLM"};
      j["partial_rotary_factor"] = c.partial_rotary_factor;
      j["layer_norm_eps"] = c.norm_eps;
      j["resid_pdrop"] = c.resid_dropout;
      j["qk_layernorm"] = false;
      break;
    case LmArch::kLlama:
      j["architectures"] = {"LlamaForCausalLM"};
      j["rms_norm_eps"] = c.norm_eps;
      j["attention_bias"] = c.qkv_bias;
      j["mlp_bias"] = c.mlp_bias;
      break;
    case LmArch::kStableLm:
      j["architectures"] = {"StableLmForCausalLM"};
      j["partial_rotary_factor"] = c.partial_rotary_factor;
      j["layer_norm_eps"] = c.norm_eps;
      j["use_qkv_bias"] = c.qkv_bias;
      j["use_parallel_residual"] = c.parallel_residual;
      j["qk_layernorm"] = false;
      break;
  }
  if (c.bos_token_id >= 0) j["bos_token_id"] = c.bos_token_id;
  if (c.eos_token_id >= 0) j["eos_token_id"] = c.eos_token_id;
  if (c.pad_token_id >= 0) j["pad_token_id"] = c.pad_token_id;
  return j;
}

// ---------------------------------------------------------------------------------------------
int ProjectorConfig::mlp_depth() const {
  if (type == "identity") return 0;
  if (type == "linear") return 1;
  return std::atoi(type.c_str() + 3);  // "mlp2x_gelu" -> 2 (validated by the parser)
}

ProjectorConfig parse_projector_type(const std::string& type, int in, int out,
                                     const std::string& where) {
  ProjectorConfig p{type, in, out};
  bool ok = type == "identity" || type == "linear";
  if (!ok && type.rfind("mlp", 0) == 0) {
    size_t x = type.find("x_gelu");
    ok = x != std::string::npos && x > 3 && x + 6 == type.size() &&
         type.find_first_not_of("0123456789", 3) == x && p.mlp_depth() >= 1;
  }
  if (!ok)
    fail(where, "projector type \"" + type +
                    "\" is not supported (known: mlp2x_gelu (any mlpNx_gelu), linear, identity)");
  if (type == "identity" && in != out)
    fail(where, "identity projector needs equal widths, got vision " + std::to_string(in) +
                    " and language model " + std::to_string(out));
  return p;
}

// ---------------------------------------------------------------------------------------------
int VlmConfig::layers_to_run() const {
  return vision_feature_layer >= 0 ? vision_feature_layer
                                   : vision.num_layers + 1 + vision_feature_layer;
}

int VlmConfig::image_tokens() const {
  int grid_h = processor.out_height() / vision.patch_size;
  int grid_w = processor.out_width() / vision.patch_size;
  int n = grid_h * grid_w;
  if (vision.has_cls() && vision_feature_select_strategy != "patch") n += 1;
  if (!vision.has_cls() && drop_first_patch) n -= 1;
  return n;
}

void VlmConfig::validate(const std::string& where) const {
  int layers = layers_to_run();
  if (layers < 0 || layers > vision.num_layers)
    fail(where, "vision_feature_layer " + std::to_string(vision_feature_layer) + " is outside [-" +
                    std::to_string(vision.num_layers + 1) + ", " +
                    std::to_string(vision.num_layers) + "]");
  if (vision_feature_select_strategy != "patch" && vision_feature_select_strategy != "full" &&
      vision_feature_select_strategy != "cls_patch")
    fail(where, "vision_feature_select_strategy \"" + vision_feature_select_strategy +
                    "\" is not supported (known: patch, full, cls_patch)");
  if (processor.out_height() < vision.patch_size || processor.out_width() < vision.patch_size)
    fail(where, "image size " + std::to_string(processor.out_height()) + "x" +
                    std::to_string(processor.out_width()) + " is smaller than the patch size " +
                    std::to_string(vision.patch_size));
  if (vision.arch != VisionArch::kDinov2 &&
      (processor.out_height() != vision.image_size || processor.out_width() != vision.image_size))
    fail(where, "processor image size " + std::to_string(processor.out_height()) + "x" +
                    std::to_string(processor.out_width()) + " differs from the tower's " +
                    std::to_string(vision.image_size) +
                    " (only DINOv2 interpolates its position table)");
  if (projector.in_features != vision.hidden_size || projector.out_features != lm.hidden_size)
    fail(where, "projector widths " + std::to_string(projector.in_features) + " -> " +
                    std::to_string(projector.out_features) + " do not match vision " +
                    std::to_string(vision.hidden_size) + " -> language model " +
                    std::to_string(lm.hidden_size));
  if (image_tokens() <= 0) fail(where, "the vision tower yields no image tokens");
  // image_token_index may be negative (TinyLLaVA's -200) or a real vocabulary entry (our own
  // tokenizer's "<image>"); either way it never reaches the embedding table.
}

VlmConfig parse_vlm_config(const json& j, const std::string& where, const json* vision_json,
                           const json* lm_json) {
  if (!j.is_object()) fail(where, "expected a JSON object");
  VlmConfig c;
  const json* vj = vision_json;
  const json* lj = lm_json;
  if (!vj) {
    auto it = j.find("vision_config");
    if (it == j.end() || !it->is_object()) fail(where, "key \"vision_config\": missing");
    vj = &*it;
  }
  if (!lj) {
    auto it = j.find("text_config");
    if (it == j.end() || !it->is_object()) fail(where, "key \"text_config\": missing");
    lj = &*it;
  }
  c.vision = parse_vision_config(*vj, where + " (vision_config)");
  c.lm = parse_lm_config(*lj, where + " (text_config)");
  c.processor = default_processor(c.vision);
  if (auto it = j.find("image_processor"); it != j.end() && it->is_object())
    c.processor = parse_processor_config(*it, c.processor, where + " (image_processor)");
  // TinyLLaVA names first, LLaVA (mm_*) names as fallback.
  std::string projector = get<std::string>(
      j, "connector_type", get<std::string>(j, "mm_projector_type", "mlp2x_gelu", where), where);
  c.projector = parse_projector_type(projector, c.vision.hidden_size, c.lm.hidden_size, where);
  c.vision_feature_layer =
      get<int>(j, "vision_feature_layer", get<int>(j, "mm_vision_select_layer", -2, where), where);
  c.vision_feature_select_strategy =
      get<std::string>(j, "vision_feature_select_strategy",
                       get<std::string>(j, "mm_vision_select_feature", "patch", where), where);
  c.drop_first_patch = get<bool>(j, "socnav_drop_first_patch", false, where);
  c.image_token_index = get<int>(j, "image_token_index", -200, where);
  std::string aspect = get<std::string>(j, "image_aspect_ratio", "square", where);
  if (aspect != "square" && aspect != "pad")
    fail(where, "image_aspect_ratio \"" + aspect + "\" is not supported (known: square, pad)");
  c.processor.pad_to_square = aspect == "pad";
  c.chat_template = get<std::string>(j, "conv_version", c.chat_template, where);
  c.model_max_length =
      get_size(j, "tokenizer_model_max_length", c.lm.max_position_embeddings, where, kMaxPositions);
  // TinyLLaVA repeats the language model's sizes at the top: they must agree, not be ignored.
  const std::tuple<const char*, int, int> repeated[] = {
      {"hidden_size", c.lm.hidden_size, kMaxWidth}, {"vocab_size", c.lm.vocab_size, kMaxVocab}};
  for (const auto& [key, lm_value, hi] : repeated) {
    const int64_t top = get_int(j, key, lm_value, where, 1, hi);
    if (top != lm_value)
      fail(where, std::string("key \"") + key + "\": " + std::to_string(top) +
                      " differs from text_config's " + std::to_string(lm_value));
  }
  const int top_pad = get_token_id(j, "pad_token_id", -1, where);
  check_token_id(j, "pad_token_id", c.lm.vocab_size, where);
  if (top_pad >= 0 && c.lm.pad_token_id < 0) c.lm.pad_token_id = top_pad;
  if (auto it = j.find("socnav_prompt_observation"); it != j.end()) {
    if (!it->is_array()) fail(where, "socnav_prompt_observation: expected a list of strings");
    for (const auto& kind : *it) {
      if (!kind.is_string()) fail(where, "socnav_prompt_observation: expected a list of strings");
      c.prompt_observation.push_back(kind.get<std::string>());
    }
  }
  c.validate(where);
  return c;
}

json to_json(const VlmConfig& c) {
  json j = {{"architectures", {"TinyLlavaForConditionalGeneration"}},
          {"model_type", "tinyllava"},
          {"connector_type", c.projector.type},
          {"vision_feature_layer", c.vision_feature_layer},
          {"vision_feature_select_strategy", c.vision_feature_select_strategy},
          {"socnav_drop_first_patch", c.drop_first_patch},
          {"image_token_index", c.image_token_index},
          {"image_aspect_ratio", c.processor.pad_to_square ? "pad" : "square"},
          {"conv_version", c.chat_template},
          {"tokenizer_model_max_length", c.model_max_length},
          {"hidden_size", c.lm.hidden_size},
          {"vocab_size", c.lm.vocab_size},
          {"pad_token_id", c.lm.pad_token_id >= 0 ? json(c.lm.pad_token_id) : json(nullptr)},
          {"image_processor", to_json(c.processor)},
          {"text_config", to_json(c.lm)},
          {"vision_config", to_json(c.vision)}};
  if (!c.prompt_observation.empty()) j["socnav_prompt_observation"] = c.prompt_observation;
  return j;
}

// ---------------------------------------------------------------------------------------------
LmConfig lm_preset(const std::string& name) {
  LmConfig c;
  if (name == "phi2") {  // microsoft/phi-2
    c.arch = LmArch::kPhi;
    c.vocab_size = 51200;
    c.hidden_size = 2560;
    c.intermediate_size = 10240;
    c.num_layers = 32;
    c.num_heads = c.num_kv_heads = 32;
    c.head_dim = 80;
    c.partial_rotary_factor = 0.4;
    c.bos_token_id = c.eos_token_id = c.pad_token_id = 50256;
    return c;
  }
  c.vocab_size = 96;
  c.hidden_size = 64;
  c.intermediate_size = 128;
  c.num_layers = 2;
  c.num_heads = 4;
  c.num_kv_heads = 4;
  c.head_dim = 16;
  c.max_position_embeddings = 256;
  c.bos_token_id = 1;
  c.eos_token_id = 2;
  c.pad_token_id = 0;
  if (name == "tiny-phi") {
    c.arch = LmArch::kPhi;
    c.partial_rotary_factor = 0.5;
    return c;
  }
  if (name == "tiny-llama") {
    c.arch = LmArch::kLlama;
    c.num_kv_heads = 2;  // grouped-query attention
    c.hidden_act = "silu";
    c.norm_eps = 1e-6;
    c.qkv_bias = c.o_bias = c.mlp_bias = c.lm_head_bias = false;
    c.parallel_residual = false;
    return c;
  }
  if (name == "tiny-stablelm") {
    c.arch = LmArch::kStableLm;
    c.num_kv_heads = 2;
    c.partial_rotary_factor = 0.25;
    c.hidden_act = "silu";
    c.qkv_bias = true;
    c.o_bias = c.mlp_bias = c.lm_head_bias = false;
    c.parallel_residual = false;
    return c;
  }
  throw std::invalid_argument("unknown language model preset '" + name +
                              "' (known: phi2, tiny-phi, tiny-llama, tiny-stablelm)");
}

VisionConfig vision_preset(const std::string& name) {
  VisionConfig c;
  if (name == "siglip-so400m") {  // google/siglip-so400m-patch14-384
    c.hidden_size = 1152;
    c.intermediate_size = 4304;
    c.num_layers = 27;
    c.num_heads = 16;
    c.image_size = 384;
    c.patch_size = 14;
    return c;
  }
  c.hidden_size = 32;
  c.intermediate_size = 64;
  c.num_layers = 3;
  c.num_heads = 2;
  c.image_size = 32;
  c.patch_size = 8;
  if (name == "tiny-siglip") return c;
  if (name == "tiny-clip") {
    c.arch = VisionArch::kClip;
    c.hidden_act = "quick_gelu";
    c.layer_norm_eps = 1e-5;
    return c;
  }
  if (name == "tiny-dinov2") {
    c.arch = VisionArch::kDinov2;
    c.hidden_act = "gelu";
    c.image_size = 48;  // position table 6x6, interpolated to the processor's grid
    return c;
  }
  throw std::invalid_argument("unknown vision preset '" + name +
                              "' (known: siglip-so400m, tiny-siglip, tiny-clip, tiny-dinov2)");
}

VlmConfig vlm_preset(const std::string& name) {
  VlmConfig c;
  if (name == "phi2-siglip") {
    c.vision = vision_preset("siglip-so400m");
    c.lm = lm_preset("phi2");
  } else if (name == "tiny") {
    c.vision = vision_preset("tiny-siglip");
    c.lm = lm_preset("tiny-phi");
  } else if (name == "esocialnav-tiny") {
    // The embedded model's sizes (mirrors model/train/configs/esocialnav-tiny.yaml).
    c.vision = vision_preset("tiny-siglip");
    c.vision.hidden_size = 96;
    c.vision.num_layers = 4;
    c.vision.num_heads = 4;
    c.vision.intermediate_size = 384;
    c.vision.image_size = 96;
    c.vision.patch_size = 16;
    c.lm = lm_preset("tiny-phi");
    c.lm.vocab_size = 768;
    c.lm.hidden_size = 128;
    c.lm.num_layers = 2;
    c.lm.num_heads = c.lm.num_kv_heads = 4;
    c.lm.head_dim = 32;
    c.lm.intermediate_size = 512;
    c.lm.max_position_embeddings = 512;
    c.vision_feature_layer = -1;  // the facts foundation trains the last layer, which the VLM reads
  } else {
    throw std::invalid_argument("unknown model preset '" + name +
                                "' (known: phi2-siglip, tiny, esocialnav-tiny)");
  }
  c.processor = default_processor(c.vision);
  c.projector = parse_projector_type("mlp2x_gelu", c.vision.hidden_size, c.lm.hidden_size, name);
  c.model_max_length = c.lm.max_position_embeddings;
  c.validate(name);
  return c;
}

}  // namespace socnav::model
