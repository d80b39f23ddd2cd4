#pragma once
// Trains our own small byte-level BPE vocabulary (the embedded model's tokenizer), the same way
// Hugging Face's BpeTrainer does: ids 0.. are the special tokens, then the 256 byte symbols in
// code-point order, then one id per merge; each step merges the most frequent adjacent pair
// (ties: the smaller pair of ids). Words come from the GPT-2 pre-tokeniser, so the result loads
// in both from_file() and the `tokenizers` library and encodes identically.
#include <memory>
#include <string>
#include <vector>

#include "model/tokenizer_bpe.h"

namespace socnav::model {

struct BpeTrainOptions {
  size_t vocab_size = 2048;  // total ids incl. special tokens and the 256 byte symbols
  std::vector<std::string> special_tokens = {"<|endoftext|>"};  // eos = bos = pad = the first
  long min_frequency = 2;    // pairs seen fewer times are never merged
  void validate() const;     // throws std::invalid_argument
};

// Deterministic: the same corpus and options give the same tokenizer.json bytes. Special tokens
// written in the corpus are cut out and never split into merges. Stops early (smaller vocab)
// when no pair reaches min_frequency.
std::unique_ptr<BpeTokenizer> train_bpe(const std::vector<std::string>& corpus,
                                        const BpeTrainOptions& options = {});

}  // namespace socnav::model
