#pragma once
// SentencePiece tokenizers (TinyLlama / Llama family *.model files) through Debian's
// libsentencepiece. Control pieces written in the text ("<s>", "</s>") become their ids; the text
// between them is encoded chunk by chunk, each with SentencePiece's own dummy-prefix rule (the
// Hugging Face "legacy" Llama behaviour).
//
// libsentencepiece is reached only through the dlmopen()ed shim libsocnav_sentencepiece.so
// (model/tokenizer_spm_shim/spm_shim.h says why: its private protobuf copy crashes processes that
// also load libtorch). The shim is looked up at $SOCNAV_SENTENCEPIECE_SHIM, then at the path of
// the build that compiled this file, then beside the running executable.
#include <memory>
#include <string>
#include <vector>

#include "model/tokenizer.h"

struct socnav_spm;

namespace socnav::model {

class SentencePieceTokenizer : public Tokenizer {
 public:
  // Throws InputError naming the file when it is missing or not a SentencePiece model.
  static std::unique_ptr<SentencePieceTokenizer> from_file(const std::string& path);
  ~SentencePieceTokenizer() override;
  SentencePieceTokenizer(const SentencePieceTokenizer&) = delete;
  SentencePieceTokenizer& operator=(const SentencePieceTokenizer&) = delete;

  std::vector<int> encode(const std::string& text) const override;
  std::vector<std::string> encode_pieces(const std::string& text) const;
  using Tokenizer::decode;
  std::string decode(const std::vector<int>& ids, bool skip_special_tokens) const override;
  int token_id(const std::string& token) const override;
  std::string id_to_token(int id) const override;
  bool is_special(int id) const override;
  size_t vocab_size() const override;
  std::string kind() const override { return "sentencepiece"; }
  int unk_id() const;

 private:
  SentencePieceTokenizer() = default;
  std::string path_;
  socnav_spm* sp_ = nullptr;  // owned; freed through the shim
  std::vector<std::pair<std::string, int>> control_;  // control pieces, longest first
};

// Trains a SentencePiece model (SentencePieceTrainer::Train with command-line style ARGS, e.g.
// "--input=corpus.txt --model_prefix=out/sp --vocab_size=1000"); throws std::runtime_error.
void train_sentencepiece(const std::string& args);

}  // namespace socnav::model
