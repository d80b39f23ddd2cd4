#pragma once
// Text encoders for the evaluation metrics: BERT-family transformer encoders (BERT, RoBERTa,
// MiniLM / sentence-transformers) loaded from Hugging Face folders with safetensors weights, so
// `socnav eval-model` can compute BERTScore (contextual token embeddings of one layer) and SBERT
// cosine (mean-pooled sentence embeddings) like the Python packages do.
//
// A folder holds config.json (model_type bert | roberta; hidden_size, num_hidden_layers,
// num_attention_heads, intermediate_size, max_position_embeddings, type_vocab_size,
// layer_norm_eps, pad_token_id), model.safetensors (tensor names with or without the "bert." /
// "roberta." prefix) and a tokenizer: vocab.txt or a tokenizer.json of type WordPiece (BERT,
// MiniLM: lowercased, punctuation split, greedy longest-match "##" pieces), or a byte-level BPE
// tokenizer.json (RoBERTa, through model/tokenizer.h). A path to model.safetensors names its
// folder. Errors are InputError naming the file and the tensor or key. Torch-free (pimpl).
#include <memory>
#include <string>
#include <vector>

namespace socnav::model {

struct TokenEmbeddings {
  std::vector<int> ids;                       // with the special tokens ([CLS] ... [SEP] / <s> ... </s>)
  std::vector<bool> special;                  // (n) true for the special tokens
  std::vector<std::vector<float>> embeddings; // (n, hidden): one layer's hidden states
};

class TextEncoder {
 public:
  static std::unique_ptr<TextEncoder> load(const std::string& path, int threads = 2);
  ~TextEncoder();

  // Hidden states of `layer` (0 = embeddings, 1..num_layers = after that encoder layer,
  // negative counts from the end: -1 = last), one row per token. Text longer than the model's
  // positions is cut (keeping the special tokens).
  TokenEmbeddings encode(const std::string& text, int layer = -1) const;
  // Sentence embedding: mean of the last layer over all tokens (sentence-transformers' mean
  // pooling), L2-normalised when `normalise`.
  std::vector<float> sentence_embedding(const std::string& text, bool normalise = true) const;
  // Token ids without special tokens (for idf weights).
  std::vector<int> tokenize(const std::string& text) const;

  int num_layers() const;
  int hidden_size() const;
  std::string kind() const;  // "bert" or "roberta"

 private:
  TextEncoder();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The WordPiece tokenizer of BERT (exposed for tests): lowercases when `lowercase`, splits on
// whitespace and punctuation, then greedy longest-match-first pieces ("##" continuation);
// unknown words become [UNK]. Returns token strings.
std::vector<std::string> wordpiece_tokenize(const std::vector<std::string>& vocab, const std::string& text,
                                            bool lowercase = true);

}  // namespace socnav::model
