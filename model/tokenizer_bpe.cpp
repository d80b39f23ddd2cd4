// Byte-level BPE from a Hugging Face tokenizer.json. See tokenizer_bpe.h for what is matched.
#define PCRE2_CODE_UNIT_WIDTH 8
#include "model/tokenizer_bpe.h"

#include <pcre2.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <queue>
#include <sstream>
#include <stdexcept>

#include "model/text_file.h"
#include "common/input_error.h"

namespace socnav::model {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kMaxTokenId = 16 * 1024 * 1024;  // sanity bound on ids in a tokenizer file
constexpr size_t kShortWord = 48;  // symbols; above it bpe_word merges from a heap

// GPT-2 pattern, exactly as in the reference (openai/gpt-2 encoder.py, HF ByteLevel).
constexpr const char* kGpt2Pattern =
    R"('s|'t|'re|'ve|'m|'ll|'d| ?\p{L}+| ?\p{N}+| ?[^\s\p{L}\p{N}]+|\s+(?!\S)|\s+)";

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// Length of the UTF-8 sequence starting with byte `c` (1 for invalid lead bytes, so loops over
// already validated text never stall).
size_t utf8_len(unsigned char c) {
  if (c < 0x80) return 1;
  if ((c >> 5) == 0x6) return 2;
  if ((c >> 4) == 0xE) return 3;
  if ((c >> 3) == 0x1E) return 4;
  return 1;
}

std::uint32_t decode_utf8_at(const std::string& s, size_t i, size_t n) {
  auto b = [&](size_t k) { return static_cast<std::uint32_t>(static_cast<unsigned char>(s[i + k])); };
  switch (n) {
    case 1: return b(0);
    case 2: return ((b(0) & 0x1F) << 6) | (b(1) & 0x3F);
    case 3: return ((b(0) & 0x0F) << 12) | ((b(1) & 0x3F) << 6) | (b(2) & 0x3F);
    default: return ((b(0) & 0x07) << 18) | ((b(1) & 0x3F) << 12) | ((b(2) & 0x3F) << 6) | (b(3) & 0x3F);
  }
}

const std::unordered_map<std::uint32_t, std::uint8_t>& unicode_to_byte() {
  static const auto* kMap = [] {
    auto* m = new std::unordered_map<std::uint32_t, std::uint8_t>();
    const auto& fwd = byte_to_unicode();
    for (int b = 0; b < 256; ++b) (*m)[decode_utf8_at(fwd[b], 0, fwd[b].size())] = static_cast<std::uint8_t>(b);
    return m;
  }();
  return *kMap;
}

// The compiled GPT-2 pattern, shared by all threads (pcre2_match is thread-safe with per-call
// match data).
struct Gpt2Regex {
  pcre2_code* code = nullptr;
  Gpt2Regex() {
    int error = 0;
    PCRE2_SIZE offset = 0;
    code = pcre2_compile(reinterpret_cast<PCRE2_SPTR>(kGpt2Pattern), PCRE2_ZERO_TERMINATED,
                         PCRE2_UTF | PCRE2_UCP, &error, &offset, nullptr);
    if (!code) {
      PCRE2_UCHAR msg[256];
      pcre2_get_error_message(error, msg, sizeof msg);
      throw std::logic_error(std::string("GPT-2 pattern does not compile: ") +
                             reinterpret_cast<const char*>(msg));
    }
    pcre2_jit_compile(code, PCRE2_JIT_COMPLETE);  // optional speed-up; interpreter otherwise
  }
  ~Gpt2Regex() { pcre2_code_free(code); }
};

const Gpt2Regex& gpt2_regex() {
  static const Gpt2Regex kRegex;
  return kRegex;
}

bool is_ascii_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// Word characters for single_word added tokens: ASCII alphanumerics, '_' and any non-ASCII byte
// (an approximation of Unicode \w, documented in docs/model-io.md).
bool is_word_byte(char c) {
  unsigned char u = static_cast<unsigned char>(c);
  return u >= 0x80 || std::isalnum(u) || c == '_';
}

std::uint64_t pair_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

}  // namespace

const std::array<std::string, 256>& byte_to_unicode() {
  static const std::array<std::string, 256> kMap = [] {
    std::array<std::string, 256> m;
    int n = 0;
    for (int b = 0; b < 256; ++b) {
      bool printable = (b >= '!' && b <= '~') || (b >= 0xA1 && b <= 0xAC) || (b >= 0xAE && b <= 0xFF);
      std::uint32_t cp = printable ? static_cast<std::uint32_t>(b) : 256u + n++;
      append_utf8(m[b], cp);
    }
    return m;
  }();
  return kMap;
}

std::string bytes_to_unicode_string(const std::string& text) {
  const auto& map = byte_to_unicode();
  std::string out;
  out.reserve(text.size() * 2);
  for (unsigned char c : text) out += map[c];
  return out;
}

std::vector<std::string> gpt2_pre_tokenize(const std::string& text) {
  std::vector<std::string> pieces;
  if (text.empty()) return pieces;
  const Gpt2Regex& re = gpt2_regex();
  std::unique_ptr<pcre2_match_data, decltype(&pcre2_match_data_free)> md(
      pcre2_match_data_create_from_pattern(re.code, nullptr), &pcre2_match_data_free);
  auto subject = reinterpret_cast<PCRE2_SPTR>(text.data());
  size_t offset = 0;
  while (offset < text.size()) {
    int rc = pcre2_match(re.code, subject, text.size(), offset, PCRE2_NO_UTF_CHECK, md.get(), nullptr);
    if (rc < 0) {
      // Every character matches one alternative, so this means the text was not valid UTF-8.
      if (rc == PCRE2_ERROR_NOMATCH) {
        pieces.push_back(text.substr(offset));
        break;
      }
      throw std::runtime_error("GPT-2 pre-tokeniser: PCRE2 error " + std::to_string(rc));
    }
    PCRE2_SIZE* ov = pcre2_get_ovector_pointer(md.get());
    size_t begin = ov[0], end = ov[1];
    if (begin > offset) pieces.push_back(text.substr(offset, begin - offset));  // not expected
    if (end == begin) end = begin + utf8_len(static_cast<unsigned char>(text[begin]));
    pieces.push_back(text.substr(begin, end - begin));
    offset = end;
  }
  return pieces;
}

BpeTokenizer::BpeTokenizer(std::vector<std::string> vocab,
                           std::vector<std::pair<std::string, std::string>> merges,
                           std::vector<AddedToken> added, BpeOptions options, std::string source)
    : source_(std::move(source)), vocab_(std::move(vocab)), merges_(std::move(merges)),
      added_(std::move(added)), options_(std::move(options)) {
  auto fail = [&](const std::string& m) { throw InputError(SourceLocation{source_, 0, 0}, m); };
  in_model_.assign(vocab_.size(), false);
  for (size_t id = 0; id < vocab_.size(); ++id) {
    if (vocab_[id].empty()) continue;
    in_model_[id] = true;
    auto [it, inserted] = ids_.emplace(vocab_[id], static_cast<int>(id));
    if (!inserted)
      fail("model.vocab: token '" + vocab_[id] + "' has two ids, " + std::to_string(it->second) +
           " and " + std::to_string(id));
  }
  for (const auto& a : added_) {
    if (a.content.empty()) fail("added_tokens: token id " + std::to_string(a.id) + " has empty content");
    if (a.id < 0 || a.id > kMaxTokenId)
      fail("added_tokens: '" + a.content + "' has invalid id " + std::to_string(a.id));
    size_t id = static_cast<size_t>(a.id);
    if (id >= vocab_.size()) {
      vocab_.resize(id + 1);
      in_model_.resize(id + 1, false);
    }
    if (!vocab_[id].empty() && vocab_[id] != a.content)
      fail("added_tokens: id " + std::to_string(id) + " is '" + a.content + "' but '" + vocab_[id] +
           "' in model.vocab");
    auto it = ids_.find(a.content);
    if (it != ids_.end() && it->second != a.id)
      fail("added_tokens: '" + a.content + "' has id " + std::to_string(a.id) + " but " +
           std::to_string(it->second) + " in model.vocab");
    vocab_[id] = a.content;
    ids_[a.content] = a.id;
  }
  special_.assign(vocab_.size(), false);
  for (const auto& a : added_)
    if (a.special) special_[a.id] = true;

  // Byte-level BPE needs every byte's symbol, or some text could not be encoded at all.
  const auto& bytes = byte_to_unicode();
  for (int b = 0; b < 256; ++b)
    if (!ids_.count(bytes[b])) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", b);
      fail("model.vocab lacks the byte-level symbol '" + bytes[b] + "' (byte " + hex +
           "): not a byte-level BPE vocabulary");
    }

  for (size_t rank = 0; rank < merges_.size(); ++rank) {
    const auto& [l, r] = merges_[rank];
    std::string where = "model.merges[" + std::to_string(rank) + "] '" + l + " " + r + "': ";
    auto li = ids_.find(l), ri = ids_.find(r), mi = ids_.find(l + r);
    if (li == ids_.end()) fail(where + "token '" + l + "' is not in model.vocab");
    if (ri == ids_.end()) fail(where + "token '" + r + "' is not in model.vocab");
    if (mi == ids_.end()) fail(where + "merged token '" + l + r + "' is not in model.vocab");
    // The first (lowest-rank) occurrence of a pair wins, as in the reference.
    merge_of_.emplace(pair_key(li->second, ri->second), Merge{static_cast<int>(rank), mi->second});
  }
  if (!options_.unk_token.empty()) {
    auto it = ids_.find(options_.unk_token);
    if (it == ids_.end()) fail("model.unk_token '" + options_.unk_token + "' is not in model.vocab");
    unk_id_ = it->second;
  }
  // Longest first, so the leftmost-longest scan can stop at the first hit.
  added_order_.resize(added_.size());
  for (size_t i = 0; i < added_.size(); ++i) added_order_[i] = i;
  std::stable_sort(added_order_.begin(), added_order_.end(), [&](size_t a, size_t b) {
    return added_[a].content.size() > added_[b].content.size();
  });
}

std::unique_ptr<BpeTokenizer> BpeTokenizer::from_file(const std::string& path) {
  return from_json_text(read_text_file(path), path);
}

std::unique_ptr<BpeTokenizer> BpeTokenizer::from_json_text(const std::string& text,
                                                           const std::string& source) {
  auto fail = [&](const std::string& m) -> void { throw InputError(SourceLocation{source, 0, 0}, m); };
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(json_error_location(source, text, e.byte),
                     std::string("tokenizer file is not valid JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {  // 406: a number out of range (1e400)
    throw InputError(SourceLocation{source, 0, 0},
                     std::string("tokenizer file is not valid JSON: ") + e.what());
  }
  if (!j.is_object()) fail("expected a JSON object (a Hugging Face tokenizer.json)");

  auto type_of = [](const Json& v) { return v.is_object() && v.contains("type") && v["type"].is_string()
                                                ? v["type"].get<std::string>() : std::string("?"); };
  if (j.contains("normalizer") && !j["normalizer"].is_null())
    fail("normalizer '" + type_of(j["normalizer"]) + "' is not supported (byte-level BPE uses none)");
  BpeOptions options;
  if (!j.contains("pre_tokenizer") || type_of(j["pre_tokenizer"]) != "ByteLevel")
    fail("pre_tokenizer '" + (j.contains("pre_tokenizer") ? type_of(j["pre_tokenizer"]) : "missing") +
         "' is not supported (expected ByteLevel: GPT-2 / CodeGen / Phi-2 byte-level BPE)");
  const Json& pre = j["pre_tokenizer"];
  // A key of the wrong type is the file's fault, not a json::type_error (fuzz target tokenizer).
  auto pre_flag = [&](const char* key, bool& out) {
    if (!pre.contains(key)) return;
    if (!pre[key].is_boolean())
      fail(std::string("pre_tokenizer.") + key + ": expected true or false, got " + pre[key].dump());
    out = pre[key].get<bool>();
  };
  pre_flag("add_prefix_space", options.add_prefix_space);
  pre_flag("use_regex", options.use_regex);
  if (j.contains("decoder") && !j["decoder"].is_null() && type_of(j["decoder"]) != "ByteLevel")
    fail("decoder '" + type_of(j["decoder"]) + "' is not supported (expected ByteLevel)");

  if (!j.contains("model") || !j["model"].is_object()) fail("missing object 'model'");
  const Json& m = j["model"];
  if (m.contains("type") && m["type"] != "BPE")
    fail("model.type '" + type_of(m) + "' is not supported (expected BPE)");
  auto empty_or_null = [&](const char* key) {
    return !m.contains(key) || m[key].is_null() || (m[key].is_string() && m[key].get<std::string>().empty());
  };
  if (!empty_or_null("continuing_subword_prefix") || !empty_or_null("end_of_word_suffix"))
    fail("model: continuing_subword_prefix / end_of_word_suffix are not supported");
  if (m.contains("byte_fallback") && m["byte_fallback"].is_boolean() && m["byte_fallback"].get<bool>())
    fail("model.byte_fallback is not supported (a SentencePiece-style vocabulary: load the .model)");
  if (m.contains("dropout") && m["dropout"].is_number() && m["dropout"].get<double>() > 0)
    fail("model.dropout > 0 is not supported (tokenisation must be deterministic)");
  if (m.contains("ignore_merges") && m["ignore_merges"].is_boolean())
    options.ignore_merges = m["ignore_merges"].get<bool>();
  if (m.contains("unk_token") && m["unk_token"].is_string())
    options.unk_token = m["unk_token"].get<std::string>();

  if (!m.contains("vocab") || !m["vocab"].is_object()) fail("missing object 'model.vocab'");
  std::vector<std::string> vocab;
  for (auto it = m["vocab"].begin(); it != m["vocab"].end(); ++it) {
    if (!it.value().is_number_integer() || it.value().get<long long>() < 0 ||
        it.value().get<long long>() > kMaxTokenId)
      fail("model.vocab['" + it.key() + "']: expected a token id in [0, " +
           std::to_string(kMaxTokenId) + "], got " + it.value().dump());
    size_t id = it.value().get<size_t>();
    if (it.key().empty()) fail("model.vocab: empty token string (id " + std::to_string(id) + ")");
    if (id >= vocab.size()) vocab.resize(id + 1);
    if (!vocab[id].empty())
      fail("model.vocab: id " + std::to_string(id) + " is used by '" + vocab[id] + "' and '" +
           it.key() + "'");
    vocab[id] = it.key();
  }

  if (!m.contains("merges") || !m["merges"].is_array()) fail("missing array 'model.merges'");
  std::vector<std::pair<std::string, std::string>> merges;
  for (size_t i = 0; i < m["merges"].size(); ++i) {
    const Json& e = m["merges"][i];
    std::string where = "model.merges[" + std::to_string(i) + "]: ";
    if (e.is_string()) {  // "a b" (tokenizers < 0.20)
      std::string s = e.get<std::string>();
      size_t sp = s.find(' ');
      if (sp == std::string::npos || sp == 0 || sp + 1 >= s.size() ||
          s.find(' ', sp + 1) != std::string::npos)
        fail(where + "expected \"LEFT RIGHT\", got \"" + s + "\"");
      merges.emplace_back(s.substr(0, sp), s.substr(sp + 1));
    } else if (e.is_array() && e.size() == 2 && e[0].is_string() && e[1].is_string()) {
      merges.emplace_back(e[0].get<std::string>(), e[1].get<std::string>());  // ["a", "b"]
    } else {
      fail(where + "expected \"LEFT RIGHT\" or [\"LEFT\", \"RIGHT\"], got " + e.dump());
    }
  }

  std::vector<AddedToken> added;
  if (j.contains("added_tokens") && !j["added_tokens"].is_null()) {
    if (!j["added_tokens"].is_array()) fail("'added_tokens' must be an array");
    for (size_t i = 0; i < j["added_tokens"].size(); ++i) {
      const Json& e = j["added_tokens"][i];
      std::string where = "added_tokens[" + std::to_string(i) + "]: ";
      if (!e.is_object() || !e.contains("id") || !e["id"].is_number_integer() ||
          !e.contains("content") || !e["content"].is_string())
        fail(where + "expected {\"id\": N, \"content\": \"...\", ...}");
      if (e["id"].get<long long>() < 0 || e["id"].get<long long>() > kMaxTokenId)
        fail(where + "expected an id in [0, " + std::to_string(kMaxTokenId) + "], got " +
             e["id"].dump());
      AddedToken a;
      a.id = e["id"].get<int>();
      a.content = e["content"].get<std::string>();
      auto flag = [&](const char* k, bool def) {
        return e.contains(k) && e[k].is_boolean() ? e[k].get<bool>() : def;
      };
      a.special = flag("special", false);
      a.lstrip = flag("lstrip", false);
      a.rstrip = flag("rstrip", false);
      a.single_word = flag("single_word", false);
      a.normalized = flag("normalized", !a.special);
      added.push_back(std::move(a));
    }
  }
  return std::make_unique<BpeTokenizer>(std::move(vocab), std::move(merges), std::move(added),
                                        options, source);
}

std::string BpeTokenizer::to_json_text() const {
  Json j;
  j["version"] = "1.0";
  j["truncation"] = nullptr;
  j["padding"] = nullptr;
  j["added_tokens"] = Json::array();
  for (const auto& a : added_)
    j["added_tokens"].push_back({{"id", a.id}, {"content", a.content}, {"single_word", a.single_word},
                                 {"lstrip", a.lstrip}, {"rstrip", a.rstrip},
                                 {"normalized", a.normalized}, {"special", a.special}});
  j["normalizer"] = nullptr;
  Json byte_level = {{"type", "ByteLevel"}, {"add_prefix_space", options_.add_prefix_space},
                     {"trim_offsets", true}, {"use_regex", options_.use_regex}};
  j["pre_tokenizer"] = byte_level;
  j["post_processor"] = {{"type", "ByteLevel"}, {"add_prefix_space", true},
                         {"trim_offsets", false}, {"use_regex", true}};
  j["decoder"] = {{"type", "ByteLevel"}, {"add_prefix_space", true}, {"trim_offsets", true},
                  {"use_regex", true}};
  Json m;
  m["type"] = "BPE";
  m["dropout"] = nullptr;
  m["unk_token"] = options_.unk_token.empty() ? Json(nullptr) : Json(options_.unk_token);
  m["continuing_subword_prefix"] = nullptr;
  m["end_of_word_suffix"] = nullptr;
  m["fuse_unk"] = false;
  m["byte_fallback"] = false;
  m["ignore_merges"] = options_.ignore_merges;
  m["vocab"] = Json::object();
  for (size_t id = 0; id < vocab_.size(); ++id)
    if (in_model_[id]) m["vocab"][vocab_[id]] = id;
  m["merges"] = Json::array();
  for (const auto& [l, r] : merges_) m["merges"].push_back(l + " " + r);
  j["model"] = m;
  return j.dump(2) + "\n";
}

void BpeTokenizer::save(const std::string& path) const { write_text_file_atomic(path, to_json_text()); }

std::vector<std::pair<int, std::string>> BpeTokenizer::split_added(const std::string& text) const {
  std::vector<std::pair<int, std::string>> pieces = {{-1, text}};
  // Pass 1: tokens matched on the raw text (normalized = false); pass 2: on normalised text,
  // which is the same text here (no normaliser).
  for (bool normalized_pass : {false, true}) {
    std::vector<std::pair<int, std::string>> next;
    for (auto& [index, piece] : pieces) {
      if (index >= 0) {
        next.emplace_back(index, std::move(piece));
        continue;
      }
      size_t start = 0, i = 0;
      while (i < piece.size()) {
        int hit = -1;
        for (size_t k : added_order_) {
          const AddedToken& a = added_[k];
          if (a.normalized != normalized_pass || piece.compare(i, a.content.size(), a.content) != 0)
            continue;
          size_t e = i + a.content.size();
          if (a.single_word && ((i > 0 && is_word_byte(piece[i - 1])) ||
                                (e < piece.size() && is_word_byte(piece[e]))))
            continue;
          hit = static_cast<int>(k);
          break;  // longest first
        }
        if (hit < 0) {
          i += utf8_len(static_cast<unsigned char>(piece[i]));
          continue;
        }
        const AddedToken& a = added_[hit];
        size_t b = i, e = i + a.content.size();
        if (a.lstrip)
          while (b > start && is_ascii_space(piece[b - 1])) --b;
        if (a.rstrip)
          while (e < piece.size() && is_ascii_space(piece[e])) ++e;
        if (b > start) next.emplace_back(-1, piece.substr(start, b - start));
        next.emplace_back(hit, a.content);
        start = i = e;
      }
      if (start < piece.size()) next.emplace_back(-1, piece.substr(start));
    }
    pieces = std::move(next);
  }
  return pieces;
}

void BpeTokenizer::bpe_word(const std::string& word, std::vector<int>& out) const {
  if (options_.ignore_merges) {
    auto it = ids_.find(word);
    if (it != ids_.end()) {
      out.push_back(it->second);
      return;
    }
  }
  std::vector<int> symbols;
  for (size_t i = 0; i < word.size();) {
    size_t n = utf8_len(static_cast<unsigned char>(word[i]));
    auto it = ids_.find(word.substr(i, n));
    if (it != ids_.end()) symbols.push_back(it->second);
    else if (unk_id_ >= 0) symbols.push_back(unk_id_);
    // else unreachable: the constructor checked that every byte symbol is in the vocabulary.
    i += n;
  }
  // Lowest rank first, leftmost on ties. Short words (nearly all): scan for the best pair.
  if (symbols.size() <= kShortWord) {
    while (symbols.size() > 1) {
      int best_rank = INT_MAX, best_result = -1;
      size_t best_i = 0;
      for (size_t i = 0; i + 1 < symbols.size(); ++i) {
        auto it = merge_of_.find(pair_key(symbols[i], symbols[i + 1]));
        if (it != merge_of_.end() && it->second.rank < best_rank) {
          best_rank = it->second.rank;
          best_result = it->second.result;
          best_i = i;
        }
      }
      if (best_result < 0) break;
      symbols[best_i] = best_result;
      symbols.erase(symbols.begin() + static_cast<std::ptrdiff_t>(best_i) + 1);
    }
    out.insert(out.end(), symbols.begin(), symbols.end());
    return;
  }
  // Long words (a base64 blob in the text): the same order from a heap of candidate pairs over
  // a linked list of symbols, O(n log n) instead of quadratic. An entry is stale once either
  // side has been merged away; it is checked when popped.
  const int n = static_cast<int>(symbols.size());
  std::vector<int> prev(n), next(n);
  for (int i = 0; i < n; ++i) prev[i] = i - 1, next[i] = i + 1 < n ? i + 1 : -1;
  struct Candidate {
    int rank, left, left_id, right_id;
    bool operator>(const Candidate& o) const { return rank != o.rank ? rank > o.rank : left > o.left; }
  };
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>> heap;
  auto push = [&](int left) {
    if (left < 0 || next[left] < 0) return;
    auto it = merge_of_.find(pair_key(symbols[left], symbols[next[left]]));
    if (it != merge_of_.end()) heap.push({it->second.rank, left, symbols[left], symbols[next[left]]});
  };
  for (int i = 0; i + 1 < n; ++i) push(i);
  while (!heap.empty()) {
    Candidate c = heap.top();
    heap.pop();
    int right = next[c.left];
    if (symbols[c.left] != c.left_id || right < 0 || symbols[right] != c.right_id) continue;  // stale
    symbols[c.left] = merge_of_.at(pair_key(c.left_id, c.right_id)).result;
    symbols[right] = -1;  // merged away
    next[c.left] = next[right];
    if (next[right] >= 0) prev[next[right]] = c.left;
    push(prev[c.left]);
    push(c.left);
  }
  for (int i = 0; i >= 0; i = next[i]) out.push_back(symbols[i]);
}

std::vector<int> BpeTokenizer::encode(const std::string& text) const {
  size_t bad = utf8_invalid_at(text);
  if (bad != std::string::npos)
    throw InputError(SourceLocation{"<text>", 0, 0},
                     "text is not valid UTF-8 at byte " + std::to_string(bad));
  std::vector<int> ids;
  for (const auto& [index, piece] : split_added(text)) {
    if (index >= 0) {
      ids.push_back(added_[index].id);
      continue;
    }
    std::string chunk = piece;
    if (options_.add_prefix_space && chunk.front() != ' ') chunk.insert(chunk.begin(), ' ');
    if (options_.use_regex) {
      for (const auto& word : gpt2_pre_tokenize(chunk)) bpe_word(bytes_to_unicode_string(word), ids);
    } else {
      bpe_word(bytes_to_unicode_string(chunk), ids);
    }
  }
  return ids;
}

std::vector<std::string> BpeTokenizer::encode_tokens(const std::string& text) const {
  std::vector<std::string> out;
  for (int id : encode(text)) out.push_back(vocab_[id]);
  return out;
}

std::string BpeTokenizer::decode(const std::vector<int>& ids, bool skip_special_tokens) const {
  const auto& to_byte = unicode_to_byte();
  std::string bytes;
  for (int id : ids) {
    if (id < 0 || static_cast<size_t>(id) >= vocab_.size() || vocab_[id].empty()) continue;
    const std::string& token = vocab_[id];
    if (skip_special_tokens && special_[id]) continue;
    std::string decoded;
    bool all_mapped = true;
    for (size_t i = 0; i < token.size();) {
      size_t n = utf8_len(static_cast<unsigned char>(token[i]));
      auto it = to_byte.find(decode_utf8_at(token, i, std::min(n, token.size() - i)));
      if (it == to_byte.end()) {
        all_mapped = false;
        break;
      }
      decoded += static_cast<char>(it->second);
      i += n;
    }
    bytes += all_mapped ? decoded : token;  // e.g. added tokens of plain spaces
  }
  return utf8_lossy(bytes);
}

const std::string& BpeTokenizer::id_to_token_ref(int id) const {
  if (id < 0 || static_cast<size_t>(id) >= vocab_.size() || vocab_[id].empty())
    throw std::out_of_range("token id " + std::to_string(id) + " is not in the vocabulary of " +
                            source_ + " (size " + std::to_string(vocab_.size()) + ")");
  return vocab_[id];
}

int BpeTokenizer::token_id(const std::string& token) const {
  auto it = ids_.find(token);
  return it == ids_.end() ? -1 : it->second;
}

std::string BpeTokenizer::id_to_token(int id) const { return id_to_token_ref(id); }

bool BpeTokenizer::is_special(int id) const {
  return id >= 0 && static_cast<size_t>(id) < special_.size() && special_[id];
}

}  // namespace socnav::model
