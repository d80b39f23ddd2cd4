#pragma once
// Hugging Face tokenizer.json, byte-level BPE (GPT-2 / CodeGen / Phi-2 family), reimplemented so
// ids match the reference `tokenizers` library:
//   1. added tokens (special and not) are cut out of the text first, leftmost-longest, with their
//      lstrip / rstrip / single_word flags;
//   2. each remaining chunk gets the ByteLevel pre-tokenizer: optional prefix space, the GPT-2
//      split pattern  's|'t|'re|'ve|'m|'ll|'d| ?\p{L}+| ?\p{N}+| ?[^\s\p{L}\p{N}]+|\s+(?!\S)|\s+
//      (PCRE2 with UTF + Unicode properties; \s there is Unicode White_Space-like: \p{Z}, \h, \v),
//      then every byte is mapped to a printable character (byte_to_unicode);
//   3. BPE merges by rank, lowest first, leftmost on ties;
//   4. decode maps characters back to bytes (tokens with characters outside the map, such as
//      added tokens made of plain spaces, are emitted as their own bytes).
// Supported tokenizer.json parts: normalizer null; pre_tokenizer ByteLevel; decoder ByteLevel or
// null; model BPE (no continuing_subword_prefix / end_of_word_suffix / byte_fallback;
// ignore_merges honoured); post_processor is ignored (encode adds no special tokens).
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "model/tokenizer.h"

namespace socnav::model {

struct AddedToken {
  int id = -1;
  std::string content;
  bool special = true;       // skipped by decode(..., skip_special_tokens = true)
  bool lstrip = false;       // also swallows whitespace on its left
  bool rstrip = false;       // also swallows whitespace on its right
  bool single_word = false;  // only matches between non-word characters
  bool normalized = false;   // matched after normalisation (no normaliser here: same text)
};

struct BpeOptions {
  bool add_prefix_space = false;  // ByteLevel: prepend " " to each chunk not starting with one
  bool use_regex = true;          // ByteLevel: split with the GPT-2 pattern
  bool ignore_merges = false;     // a whole word found in the vocab is taken as is
  std::string unk_token;          // empty: none (byte-level needs none)
};

class BpeTokenizer : public Tokenizer {
 public:
  // vocab[id] = token (byte-level characters); ids without a token are "" (holes allowed).
  // Throws InputError(source, ...) if a merge names a token not in the vocabulary, the vocab
  // lacks a byte-level symbol, or an added token clashes.
  BpeTokenizer(std::vector<std::string> vocab, std::vector<std::pair<std::string, std::string>> merges,
               std::vector<AddedToken> added, BpeOptions options, std::string source = "<bpe>");

  static std::unique_ptr<BpeTokenizer> from_file(const std::string& path);
  static std::unique_ptr<BpeTokenizer> from_json_text(const std::string& json_text,
                                                      const std::string& source);
  // Writes a Hugging Face tokenizer.json that `tokenizers` and from_file() both load.
  void save(const std::string& path) const;
  std::string to_json_text() const;

  std::vector<int> encode(const std::string& text) const override;
  std::vector<std::string> encode_tokens(const std::string& text) const;  // token strings
  using Tokenizer::decode;
  std::string decode(const std::vector<int>& ids, bool skip_special_tokens) const override;
  int token_id(const std::string& token) const override;
  std::string id_to_token(int id) const override;
  bool is_special(int id) const override;
  size_t vocab_size() const override { return vocab_.size(); }  // highest id + 1
  std::string kind() const override { return "bpe"; }

  const std::vector<std::pair<std::string, std::string>>& merges() const { return merges_; }
  const std::vector<AddedToken>& added_tokens() const { return added_; }
  const BpeOptions& options() const { return options_; }

 private:
  void bpe_word(const std::string& mapped_word, std::vector<int>& out) const;
  const std::string& id_to_token_ref(int id) const;  // throws std::out_of_range
  // Text cut at added tokens: (added token index or -1, text piece).
  std::vector<std::pair<int, std::string>> split_added(const std::string& text) const;

  std::string source_;
  std::vector<std::string> vocab_;  // id -> token
  std::unordered_map<std::string, int> ids_;
  std::vector<std::pair<std::string, std::string>> merges_;
  struct Merge {
    int rank;
    int result;
  };
  std::unordered_map<std::uint64_t, Merge> merge_of_;  // (left id << 32 | right id) -> merge
  std::vector<bool> in_model_;  // by id: in model.vocab (not only an added token)
  std::vector<AddedToken> added_;
  std::vector<size_t> added_order_;  // indices into added_, longest content first
  std::vector<bool> special_;  // by id
  BpeOptions options_;
  int unk_id_ = -1;
};

// The GPT-2 byte <-> printable character map (as UTF-8 strings): printable Latin-1 bytes map to
// themselves, the other 68 bytes to U+0100.. in byte order ("Ġ" = space, "Ċ" = newline).
const std::array<std::string, 256>& byte_to_unicode();
// The GPT-2 pre-tokenisation split of `text` (valid UTF-8), before byte mapping.
std::vector<std::string> gpt2_pre_tokenize(const std::string& text);
// Maps every byte of `text` through byte_to_unicode().
std::string bytes_to_unicode_string(const std::string& text);

}  // namespace socnav::model
