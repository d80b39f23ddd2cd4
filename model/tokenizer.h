#pragma once
// Tokenizers: text <-> token ids. Two kinds, picked by the file:
//   tokenizer.json  Hugging Face byte-level BPE (GPT-2 / CodeGen / Phi-2 family), see
//                   model/tokenizer_bpe.h — ids identical to the reference tokenizer;
//   *.model         SentencePiece (TinyLlama / Llama family) through Debian's libsentencepiece.
// encode() never adds BOS/EOS by itself (Hugging Face add_special_tokens=False): the chat
// template decides. Special tokens written in the text ("<|endoftext|>", "</s>") become their
// ids. Torch-free; usable anywhere.
#include <memory>
#include <string>
#include <vector>

namespace socnav::model {

class Tokenizer {
 public:
  virtual ~Tokenizer() = default;
  // Throws InputError for text that is not valid UTF-8.
  virtual std::vector<int> encode(const std::string& text) const = 0;
  // Ids the vocabulary lacks are skipped, as Hugging Face does (a model's embedding table is
  // often padded past the tokenizer: Phi-2 has 51200 rows for 50295 tokens). Incomplete UTF-8
  // (ids cut mid-character) becomes U+FFFD, as Hugging Face does, so the result is always
  // valid UTF-8.
  virtual std::string decode(const std::vector<int>& ids, bool skip_special_tokens) const = 0;
  std::string decode(const std::vector<int>& ids) const { return decode(ids, false); }
  // Token string (as stored in the vocabulary) <-> id; -1 / throws std::out_of_range if absent.
  virtual int token_id(const std::string& token) const = 0;
  virtual std::string id_to_token(int id) const = 0;
  virtual bool is_special(int id) const = 0;
  virtual size_t vocab_size() const = 0;
  virtual std::string kind() const = 0;  // "bpe" or "sentencepiece"

  int eos_id = -1, bos_id = -1, pad_id = -1;  // -1: the tokenizer has none
};

// Loads PATH: a tokenizer.json, a SentencePiece *.model, or a folder holding one of them
// (tokenizer.json preferred). eos/bos/pad come from tokenizer_config.json beside the file when
// present, else from well-known special tokens (<|endoftext|>, </s>, <s>, <pad>, ...).
// Broken files throw InputError naming the file and what is wrong.
std::unique_ptr<Tokenizer> load_tokenizer(const std::string& path);

// UTF-8 helpers shared by the tokenizers.
// Byte offset of the first invalid sequence, or std::string::npos when `s` is valid UTF-8.
size_t utf8_invalid_at(const std::string& s);
// Replaces each invalid sequence with U+FFFD (like Rust's String::from_utf8_lossy).
std::string utf8_lossy(const std::string& s);

}  // namespace socnav::model
