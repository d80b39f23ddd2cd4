// load_tokenizer() and the UTF-8 helpers. See tokenizer.h.
#include "model/tokenizer.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "model/text_file.h"
#include "model/tokenizer_bpe.h"
#include "model/tokenizer_sentencepiece.h"
#include "common/input_error.h"

namespace socnav::model {
namespace {

namespace fs = std::filesystem;

// Length of the valid UTF-8 sequence at s[i] (Unicode Table 3-7: no overlongs, no surrogates,
// nothing above U+10FFFF), or 0 when invalid. `*consumed` is the length of the maximal valid
// prefix (at least 1), which from_utf8_lossy replaces by one U+FFFD.
size_t valid_sequence(const std::string& s, size_t i, size_t* consumed) {
  auto at = [&](size_t k) -> int {
    return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : -1;
  };
  int c = at(0);
  *consumed = 1;
  if (c < 0x80) return 1;
  int n = 0, lo = 0x80, hi = 0xBF;
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c == 0xE0) n = 3, lo = 0xA0;
  else if (c >= 0xE1 && c <= 0xEC) n = 3;
  else if (c == 0xED) n = 3, hi = 0x9F;
  else if (c >= 0xEE && c <= 0xEF) n = 3;
  else if (c == 0xF0) n = 4, lo = 0x90;
  else if (c >= 0xF1 && c <= 0xF3) n = 4;
  else if (c == 0xF4) n = 4, hi = 0x8F;
  else return 0;
  for (int k = 1; k < n; ++k) {
    int b = at(k);
    int l = k == 1 ? lo : 0x80, h = k == 1 ? hi : 0xBF;
    if (b < l || b > h) return 0;
    *consumed = static_cast<size_t>(k) + 1;
  }
  return static_cast<size_t>(n);
}

// A token name from tokenizer_config.json: "NAME", {"content": "NAME", ...} or null. Anything
// else (an id, a list) is refused rather than read as "no such token".
std::string config_token(const nlohmann::json& config, const char* key, const fs::path& where) {
  if (!config.is_object() || !config.contains(key) || config[key].is_null()) return "";
  const auto& v = config[key];
  if (v.is_string()) return v.get<std::string>();
  if (v.is_object() && v.contains("content") && v["content"].is_string())
    return v["content"].get<std::string>();
  throw InputError(
      SourceLocation{where.string(), 0, 0},
      std::string(key) + ": expected a token string or {\"content\": TOKEN}, got " + v.dump());
}

int first_known(const Tokenizer& t, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    int id = t.token_id(n);
    if (id >= 0) return id;
  }
  return -1;
}

// eos/bos/pad: tokenizer_config.json beside the file wins; else well-known special tokens.
void resolve_special_ids(Tokenizer& t, const fs::path& file) {
  fs::path config_path = file.parent_path() / "tokenizer_config.json";
  std::error_code ec;
  if (fs::is_regular_file(config_path, ec)) {
    std::string text = read_text_file(config_path.string());
    nlohmann::json config;
    try {
      config = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(SourceLocation{config_path.string(), 0, 0},
                       std::string("not valid JSON: ") + e.what());
    } catch (const nlohmann::json::exception& e) {  // 406: a number out of range (1e400)
      throw InputError(SourceLocation{config_path.string(), 0, 0},
                       std::string("not valid JSON: ") + e.what());
    }
    for (auto [key, slot] : {std::pair<const char*, int*>{"eos_token", &t.eos_id},
                             {"bos_token", &t.bos_id}, {"pad_token", &t.pad_id}}) {
      std::string name = config_token(config, key, config_path);
      if (name.empty()) continue;
      int id = t.token_id(name);
      if (id < 0)
        throw InputError(SourceLocation{config_path.string(), 0, 0},
                         std::string(key) + " '" + name + "' is not in the tokenizer's vocabulary");
      *slot = id;
    }
  }
  if (t.eos_id < 0) t.eos_id = first_known(t, {"<|endoftext|>", "</s>", "<eos>", "<|im_end|>"});
  if (t.bos_id < 0) t.bos_id = first_known(t, {"<|endoftext|>", "<s>", "<bos>"});
  if (t.pad_id < 0) t.pad_id = first_known(t, {"<pad>", "<|pad|>", "[PAD]"});
  if (t.pad_id < 0) t.pad_id = t.eos_id;  // GPT-2 / Phi-2 practice: pad with eos
}

}  // namespace

size_t utf8_invalid_at(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    size_t consumed = 0;
    size_t n = valid_sequence(s, i, &consumed);
    if (n == 0) return i;
    i += n;
  }
  return std::string::npos;
}

std::string utf8_lossy(const std::string& s) {
  if (utf8_invalid_at(s) == std::string::npos) return s;
  std::string out;
  out.reserve(s.size() + 8);
  for (size_t i = 0; i < s.size();) {
    size_t consumed = 0;
    size_t n = valid_sequence(s, i, &consumed);
    if (n > 0) {
      out.append(s, i, n);
      i += n;
    } else {
      out += "\xEF\xBF\xBD";  // U+FFFD
      i += consumed;
    }
  }
  return out;
}

std::unique_ptr<Tokenizer> load_tokenizer(const std::string& path) {
  fs::path p(path);
  std::error_code ec;
  if (fs::is_directory(p, ec)) {
    fs::path found;
    for (const char* name : {"tokenizer.json", "tokenizer.model", "spiece.model"})
      if (fs::is_regular_file(p / name, ec)) {
        found = p / name;
        break;
      }
    if (found.empty())
      throw InputError(SourceLocation{path, 0, 0},
                       "no tokenizer.json, tokenizer.model or spiece.model in this folder");
    p = found;
  }
  if (!fs::exists(p, ec)) throw InputError(SourceLocation{p.string(), 0, 0}, "tokenizer file not found");

  std::unique_ptr<Tokenizer> t;
  std::string ext = p.extension().string();
  if (ext == ".model") {
    t = SentencePieceTokenizer::from_file(p.string());
  } else if (ext == ".json") {
    t = BpeTokenizer::from_file(p.string());
  } else {
    // Unknown extension: sniff. JSON starts with '{' (after whitespace); protobuf does not.
    std::string head = read_text_file(p.string()).substr(0, 64);
    size_t k = head.find_first_not_of(" \t\r\n");
    if (k != std::string::npos && head[k] == '{') t = BpeTokenizer::from_file(p.string());
    else t = SentencePieceTokenizer::from_file(p.string());
  }
  resolve_special_ids(*t, p);
  return t;
}

}  // namespace socnav::model
