#include "model/text_encoder.h"

#include <torch/torch.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "model/checkpoint.h"
#include "model/safetensors.h"
#include "model/tokenizer.h"
#include "common/input_error.h"

namespace socnav::model {
namespace {

namespace fs = std::filesystem;
using torch::Tensor;

bool is_punct(unsigned char c) { return std::ispunct(c) != 0; }

struct EncoderConfig {
  std::string kind = "bert";
  int hidden = 768, layers = 12, heads = 12, intermediate = 3072, max_positions = 512;
  int type_vocab = 2, pad_id = 0;
  double eps = 1e-12;
  std::string act = "gelu";
};

int json_int(const nlohmann::json& j, const char* key, int fallback, const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number_integer()) throw InputError({where, 0, 0}, std::string("key '") + key + "': expected an integer");
  // Range-checked in 64 bits: 2^32 + 128 must not be narrowed to 128.
  const bool fits = j[key].is_number_unsigned() ? j[key].get<std::uint64_t>() <= (1u << 24)
                                                : j[key].get<std::int64_t>() >= -1 &&
                                                      j[key].get<std::int64_t>() <= (1 << 24);
  if (!fits)
    throw InputError({where, 0, 0}, std::string("key '") + key + "': expected an integer in [-1, " +
                                        std::to_string(1 << 24) + "], got " + j[key].dump());
  return j[key].get<int>();
}

EncoderConfig parse_config(const nlohmann::json& j, const std::string& where) {
  EncoderConfig c;
  c.kind = j.value("model_type", std::string("bert"));
  if (c.kind != "bert" && c.kind != "roberta" && c.kind != "xlm-roberta")
    throw InputError({where, 0, 0}, "key 'model_type': '" + c.kind + "' is not a BERT-family encoder (bert, roberta)");
  if (c.kind == "xlm-roberta") c.kind = "roberta";
  c.hidden = json_int(j, "hidden_size", c.hidden, where);
  c.layers = json_int(j, "num_hidden_layers", c.layers, where);
  c.heads = json_int(j, "num_attention_heads", c.heads, where);
  c.intermediate = json_int(j, "intermediate_size", c.intermediate, where);
  c.max_positions = json_int(j, "max_position_embeddings", c.max_positions, where);
  c.type_vocab = json_int(j, "type_vocab_size", c.type_vocab, where);
  c.pad_id = json_int(j, "pad_token_id", c.kind == "roberta" ? 1 : 0, where);
  if (j.contains("layer_norm_eps") && j["layer_norm_eps"].is_number()) c.eps = j["layer_norm_eps"].get<double>();
  c.act = j.value("hidden_act", std::string("gelu"));
  if (c.act != "gelu" && c.act != "gelu_new" && c.act != "relu")
    throw InputError({where, 0, 0}, "key 'hidden_act': '" + c.act + "' is not supported (gelu, gelu_new, relu)");
  if (c.hidden <= 0 || c.layers <= 0 || c.heads <= 0 || c.hidden % c.heads != 0)
    throw InputError({where, 0, 0}, "hidden_size must be a positive multiple of num_attention_heads");
  return c;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::vector<std::string> wordpiece_tokenize(const std::vector<std::string>& vocab, const std::string& text,
                                            bool lowercase) {
  std::unordered_map<std::string, int> index;
  for (size_t i = 0; i < vocab.size(); ++i) index.emplace(vocab[i], static_cast<int>(i));
  // Basic tokenisation: whitespace, then each punctuation mark on its own.
  std::vector<std::string> words;
  std::string cur;
  for (unsigned char c : text) {
    if (std::isspace(c) || c < 32) {
      if (!cur.empty()) words.push_back(cur), cur.clear();
    } else if (is_punct(c)) {
      if (!cur.empty()) words.push_back(cur), cur.clear();
      words.push_back(std::string(1, static_cast<char>(c)));
    } else {
      cur += lowercase ? static_cast<char>(std::tolower(c)) : static_cast<char>(c);
    }
  }
  if (!cur.empty()) words.push_back(cur);
  std::vector<std::string> out;
  for (const std::string& w : words) {
    if (w.size() > 100) {
      out.push_back("[UNK]");
      continue;
    }
    std::vector<std::string> pieces;
    size_t start = 0;
    bool bad = false;
    while (start < w.size()) {
      size_t end = w.size();
      std::string found;
      while (start < end) {
        std::string sub = (start > 0 ? "##" : "") + w.substr(start, end - start);
        if (index.count(sub)) {
          found = sub;
          break;
        }
        --end;
      }
      if (found.empty()) {
        bad = true;
        break;
      }
      pieces.push_back(found);
      start = end;
    }
    if (bad) out.push_back("[UNK]");
    else out.insert(out.end(), pieces.begin(), pieces.end());
  }
  return out;
}

struct TextEncoder::Impl {
  EncoderConfig cfg;
  std::string dir;
  // Tokenizer: WordPiece vocab, or a byte-level BPE tokenizer (RoBERTa).
  std::vector<std::string> vocab;
  std::unordered_map<std::string, int> vocab_index;
  bool lowercase = true;
  std::unique_ptr<Tokenizer> bpe;
  int cls = -1, sep = -1;
  // Weights (F32).
  Tensor word, position, token_type, emb_ln_w, emb_ln_b;
  struct Layer {
    Tensor q_w, q_b, k_w, k_b, v_w, v_b, o_w, o_b, ln1_w, ln1_b, i_w, i_b, out_w, out_b, ln2_w, ln2_b;
  };
  std::vector<Layer> layers;

  std::vector<int> ids_without_special(const std::string& text) const {
    if (bpe) return bpe->encode(text);
    std::vector<int> ids;
    const int unk = vocab_index.count("[UNK]") ? vocab_index.at("[UNK]") : 0;
    for (const auto& t : wordpiece_tokenize(vocab, text, lowercase)) {
      auto it = vocab_index.find(t);
      ids.push_back(it == vocab_index.end() ? unk : it->second);
    }
    return ids;
  }

  Tensor act(const Tensor& x) const {
    if (cfg.act == "relu") return torch::relu(x);
    if (cfg.act == "gelu_new") return torch::gelu(x, "tanh");
    return torch::gelu(x);
  }

  // All hidden states (layers + 1) of one sequence: each (n, hidden).
  std::vector<Tensor> hidden_states(const std::vector<int>& ids) const {
    torch::InferenceMode guard;
    const int64_t n = static_cast<int64_t>(ids.size());
    Tensor idt = torch::tensor(std::vector<int64_t>(ids.begin(), ids.end()), torch::kLong);
    // RoBERTa numbers positions from padding_idx + 1.
    const int64_t offset = cfg.kind == "roberta" ? cfg.pad_id + 1 : 0;
    Tensor pos = torch::arange(offset, offset + n, torch::kLong);
    Tensor x = word.index_select(0, idt) + position.index_select(0, pos);
    if (token_type.defined()) x = x + token_type[0];
    x = torch::layer_norm(x, {cfg.hidden}, emb_ln_w, emb_ln_b, cfg.eps);
    std::vector<Tensor> out{x};
    const int64_t h = cfg.heads, d = cfg.hidden / cfg.heads;
    for (const Layer& L : layers) {
      auto split = [&](const Tensor& t) { return t.view({n, h, d}).transpose(0, 1); };  // (h, n, d)
      Tensor q = split(torch::linear(x, L.q_w, L.q_b)), k = split(torch::linear(x, L.k_w, L.k_b)),
             v = split(torch::linear(x, L.v_w, L.v_b));
      Tensor att = torch::softmax(q.matmul(k.transpose(1, 2)) / std::sqrt(static_cast<double>(d)), -1);
      Tensor ctx = att.matmul(v).transpose(0, 1).reshape({n, cfg.hidden});
      x = torch::layer_norm(torch::linear(ctx, L.o_w, L.o_b) + x, {cfg.hidden}, L.ln1_w, L.ln1_b, cfg.eps);
      Tensor m = torch::linear(act(torch::linear(x, L.i_w, L.i_b)), L.out_w, L.out_b);
      x = torch::layer_norm(m + x, {cfg.hidden}, L.ln2_w, L.ln2_b, cfg.eps);
      out.push_back(x);
    }
    return out;
  }

  std::vector<int> with_special(const std::string& text) const {
    std::vector<int> body = ids_without_special(text);
    const size_t room = static_cast<size_t>(cfg.max_positions - (cfg.kind == "roberta" ? cfg.pad_id + 1 : 0) - 2);
    if (body.size() > room) body.resize(room);
    std::vector<int> ids{cls};
    ids.insert(ids.end(), body.begin(), body.end());
    ids.push_back(sep);
    return ids;
  }
};

TextEncoder::TextEncoder() : impl_(std::make_unique<Impl>()) {}
TextEncoder::~TextEncoder() = default;

std::unique_ptr<TextEncoder> TextEncoder::load(const std::string& path, int threads) {
  torch::set_num_threads(threads);
  fs::path dir = fs::is_directory(path) ? fs::path(path) : fs::path(path).parent_path();
  if (!fs::exists(path)) throw InputError({path, 0, 0}, "no such encoder file or folder");
  const fs::path config_path = dir / "config.json";
  if (!fs::exists(config_path)) throw InputError({config_path.string(), 0, 0}, "missing (the encoder's config.json)");
  std::unique_ptr<TextEncoder> enc(new TextEncoder());
  Impl& m = *enc->impl_;
  m.dir = dir.string();
  m.cfg = parse_config(read_json_file(config_path.string()), config_path.string());

  // Tokenizer.
  const fs::path vocab_txt = dir / "vocab.txt", tok_json = dir / "tokenizer.json";
  nlohmann::json tj;
  if (fs::exists(tok_json)) tj = read_json_file(tok_json.string());
  const bool wordpiece_json = tj.is_object() && tj.contains("model") && tj["model"].value("type", "") == "WordPiece";
  if (wordpiece_json || (!fs::exists(tok_json) && fs::exists(vocab_txt))) {
    if (wordpiece_json) {
      const auto& v = tj["model"]["vocab"];
      if (!v.is_object()) throw InputError({tok_json.string(), 0, 0}, "key 'model.vocab': expected a map token -> id");
      m.vocab.resize(v.size());
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (!it.value().is_number_integer() || it.value().get<long>() < 0 || it.value().get<size_t>() >= v.size())
          throw InputError({tok_json.string(), 0, 0}, "key 'model.vocab': id of '" + it.key() + "' out of range");
        m.vocab[it.value().get<size_t>()] = it.key();
      }
      if (tj.contains("normalizer") && tj["normalizer"].is_object())
        m.lowercase = tj["normalizer"].value("lowercase", true);
    } else {
      std::istringstream in(read_all(vocab_txt));
      std::string line;
      while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        m.vocab.push_back(line);
      }
    }
    for (size_t i = 0; i < m.vocab.size(); ++i) m.vocab_index.emplace(m.vocab[i], static_cast<int>(i));
    const std::string where = (wordpiece_json ? tok_json : vocab_txt).string();
    for (const char* t : {"[CLS]", "[SEP]"})
      if (!m.vocab_index.count(t)) throw InputError({where, 0, 0}, std::string("vocabulary has no ") + t);
    m.cls = m.vocab_index.at("[CLS]");
    m.sep = m.vocab_index.at("[SEP]");
  } else if (fs::exists(tok_json)) {
    m.bpe = load_tokenizer(tok_json.string());
    m.cls = m.bpe->token_id("<s>");
    m.sep = m.bpe->token_id("</s>");
    if (m.cls < 0 || m.sep < 0) throw InputError({tok_json.string(), 0, 0}, "BPE tokenizer has no <s> / </s> tokens");
  } else {
    throw InputError({dir.string(), 0, 0}, "no tokenizer (vocab.txt or tokenizer.json)");
  }

  // Weights.
  fs::path weights = dir / "model.safetensors";
  if (!fs::is_directory(path) && fs::path(path).extension() == ".safetensors") weights = path;
  if (!fs::exists(weights)) throw InputError({weights.string(), 0, 0}, "missing (the encoder's weights)");
  auto file = SafetensorsFile::open(weights.string());
  std::string prefix;
  for (const char* p : {"", "bert.", "roberta."})
    if (file->has(std::string(p) + "embeddings.word_embeddings.weight")) prefix = p;
  const int64_t hd = m.cfg.hidden;
  auto get = [&](const std::string& name, std::vector<int64_t> shape) {
    return expect_tensor(*file, prefix + name, shape).to(torch::kFloat).contiguous();
  };
  if (!file->has(prefix + "embeddings.word_embeddings.weight"))
    throw InputError({weights.string(), 0, 0}, "tensor embeddings.word_embeddings.weight: missing");
  const int64_t vocab = file->shape(prefix + "embeddings.word_embeddings.weight").at(0);
  const size_t tok_vocab = m.bpe ? m.bpe->vocab_size() : m.vocab.size();
  if (static_cast<int64_t>(tok_vocab) > vocab)
    throw InputError({weights.string(), 0, 0}, "tensor embeddings.word_embeddings.weight: " + std::to_string(vocab) +
                                                   " rows, fewer than the tokenizer's " + std::to_string(tok_vocab) + " ids");
  m.word = get("embeddings.word_embeddings.weight", {vocab, hd});
  m.position = get("embeddings.position_embeddings.weight", {m.cfg.max_positions, hd});
  if (file->has(prefix + "embeddings.token_type_embeddings.weight"))
    m.token_type = get("embeddings.token_type_embeddings.weight", {m.cfg.type_vocab, hd});
  m.emb_ln_w = get("embeddings.LayerNorm.weight", {hd});
  m.emb_ln_b = get("embeddings.LayerNorm.bias", {hd});
  const int64_t in = m.cfg.intermediate;
  for (int l = 0; l < m.cfg.layers; ++l) {
    const std::string p = "encoder.layer." + std::to_string(l) + ".";
    Impl::Layer L;
    L.q_w = get(p + "attention.self.query.weight", {hd, hd});
    L.q_b = get(p + "attention.self.query.bias", {hd});
    L.k_w = get(p + "attention.self.key.weight", {hd, hd});
    L.k_b = get(p + "attention.self.key.bias", {hd});
    L.v_w = get(p + "attention.self.value.weight", {hd, hd});
    L.v_b = get(p + "attention.self.value.bias", {hd});
    L.o_w = get(p + "attention.output.dense.weight", {hd, hd});
    L.o_b = get(p + "attention.output.dense.bias", {hd});
    L.ln1_w = get(p + "attention.output.LayerNorm.weight", {hd});
    L.ln1_b = get(p + "attention.output.LayerNorm.bias", {hd});
    L.i_w = get(p + "intermediate.dense.weight", {in, hd});
    L.i_b = get(p + "intermediate.dense.bias", {in});
    L.out_w = get(p + "output.dense.weight", {hd, in});
    L.out_b = get(p + "output.dense.bias", {hd});
    L.ln2_w = get(p + "output.LayerNorm.weight", {hd});
    L.ln2_b = get(p + "output.LayerNorm.bias", {hd});
    m.layers.push_back(std::move(L));
  }
  return enc;
}

TokenEmbeddings TextEncoder::encode(const std::string& text, int layer) const {
  const int n_layers = impl_->cfg.layers;
  const int index = layer < 0 ? n_layers + 1 + layer : layer;
  if (index < 0 || index > n_layers)
    throw std::invalid_argument("encoder layer " + std::to_string(layer) + " out of range (0.." +
                                std::to_string(n_layers) + " or negative from the end)");
  TokenEmbeddings out;
  out.ids = impl_->with_special(text);
  auto states = impl_->hidden_states(out.ids);
  const Tensor h = states[static_cast<size_t>(index)].contiguous();
  const int64_t n = h.size(0), d = h.size(1);
  const float* p = h.data_ptr<float>();
  for (int64_t i = 0; i < n; ++i) out.embeddings.emplace_back(p + i * d, p + (i + 1) * d);
  for (size_t i = 0; i < out.ids.size(); ++i) out.special.push_back(i == 0 || i + 1 == out.ids.size());
  return out;
}

std::vector<float> TextEncoder::sentence_embedding(const std::string& text, bool normalise) const {
  auto states = impl_->hidden_states(impl_->with_special(text));
  torch::InferenceMode guard;
  Tensor mean = states.back().mean(0);
  if (normalise) mean = mean / mean.norm().clamp_min(1e-12);
  mean = mean.contiguous();
  return std::vector<float>(mean.data_ptr<float>(), mean.data_ptr<float>() + mean.numel());
}

std::vector<int> TextEncoder::tokenize(const std::string& text) const { return impl_->ids_without_special(text); }
int TextEncoder::num_layers() const { return impl_->cfg.layers; }
int TextEncoder::hidden_size() const { return impl_->cfg.hidden; }
std::string TextEncoder::kind() const { return impl_->cfg.kind; }

}  // namespace socnav::model
