#pragma once
// Text similarity between a model's answer (candidate) and the annotated answer (reference), as
// the paper's Table 1 scores them, plus BLEU-4 and ROUGE-L. Everything here is pure text and
// arithmetic on vectors: the encoders that turn text into embeddings (BERT / RoBERTa / MiniLM)
// live in model/text_encoder.h and the caller hands their outputs in, so eval/ never depends on
// the model library. Undefined values (empty input) are NaN, never a silent zero.
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

namespace socnav::eval {

// ---- tokenisation --------------------------------------------------------------------------
// Lowercased words and single punctuation marks ("Stop, wait." -> stop , wait .): BLEU's view.
std::vector<std::string> bleu_tokens(const std::string& text);
// Lowercased runs of letters and digits only (the rouge-score package's tokenizer).
std::vector<std::string> word_tokens(const std::string& text);

// ---- BLEU-4 (Papineni et al. 2002) ----------------------------------------------------------
// Corpus BLEU over (candidate, reference) pairs, one reference each: clipped n-gram precisions
// for n = 1..4 summed over the corpus, geometric mean, brevity penalty exp(1 - r/c) when c < r.
// NaN for an empty corpus; 0 when some n-gram order has no match at all.
double corpus_bleu4(const std::vector<std::string>& candidates,
                    const std::vector<std::string>& references);
// Sentence BLEU-4 with add-one smoothing of the n > 1 precisions (Lin & Och 2004), for averages.
double sentence_bleu4(const std::string& candidate, const std::string& reference);

// ---- ROUGE-L (Lin 2004) ---------------------------------------------------------------------
struct PrecisionRecallF {
  double precision = 0, recall = 0, f = 0;
};
// Longest common subsequence of word_tokens: P = LCS/|cand|, R = LCS/|ref|, F = 2PR/(P+R).
// NaN when either side has no tokens.
PrecisionRecallF rouge_l(const std::string& candidate, const std::string& reference);

// ---- BERTScore (Zhang et al. 2020) ----------------------------------------------------------
// Contextual token embeddings of one sentence: (n_tokens) rows of equal width, already without
// the special tokens' rows when `weights` of those are 0 (see bertscore()).
using Embeddings = std::vector<std::vector<float>>;

// Inverse document frequency over the reference corpus, as bert_score computes it:
// idf(t) = log((M + 1) / (df(t) + 1)) for M references; tokens are ids of the encoder's vocab.
std::unordered_map<int, double> idf_weights(const std::vector<std::vector<int>>& reference_ids);

// Greedy cosine matching: P = sum_i w_i max_j cos(c_i, r_j) / sum_i w_i over candidate tokens,
// R the same over reference tokens, F = 2PR/(P+R). Weights per token (1 without idf; 0 drops a
// token, e.g. [CLS]/[SEP]). NaN when either side has no weight.
PrecisionRecallF bertscore(const Embeddings& candidate, const std::vector<double>& candidate_weights,
                           const Embeddings& reference, const std::vector<double>& reference_weights);
// Baseline rescaling: (x - b) / (1 - b) for each of P, R, F (the baseline is a per-model
// constant: the score of unrelated sentence pairs). Rescaled scores can be negative.
PrecisionRecallF rescale_with_baseline(const PrecisionRecallF& score, const PrecisionRecallF& baseline);

// ---- cosine (SBERT) -------------------------------------------------------------------------
// NaN when either vector is zero or the widths differ.
double cosine(const std::vector<float>& a, const std::vector<float>& b);

// ---- word vectors (GloVe text format) and Sentence Mover's Similarity --------------------------
// "word v1 v2 ... vd" per line, all lines the same width d. Words are stored lowercased; the
// first occurrence of a word wins.
class WordVectors {
 public:
  // Throws InputError with FILE:LINE for an unreadable file, a line with a bad number, a width
  // that differs from the first line, or a file with no vectors. max_words > 0 stops early
  // (GloVe files are sorted by frequency).
  static WordVectors load(const std::string& path, long max_words = 0);
  static WordVectors from_text(const std::string& text, const std::string& name_for_errors,
                               long max_words = 0);
  int dim() const { return dim_; }
  size_t size() const { return index_.size(); }
  const float* find(const std::string& word) const;  // nullptr when unknown

 private:
  int dim_ = 0;
  std::unordered_map<std::string, size_t> index_;
  std::vector<float> data_;  // (size x dim)
};

// English stop words removed before Sentence Mover's Similarity (the NLTK list).
bool is_stop_word(const std::string& lowercase_word);

// Earth mover's distance between two weighted point sets with Euclidean ground distance; the
// weights of each side are normalised to sum to 1. Exact (successive shortest paths). NaN when
// either side is empty or has no weight.
double earth_movers_distance(const std::vector<std::vector<float>>& a, const std::vector<double>& wa,
                             const std::vector<std::vector<float>>& b, const std::vector<double>& wb);

// Sentence Mover's Similarity (Clark et al. 2019, the SMS variant): each text is a bag of its
// sentences; a sentence is the mean word vector of its non-stop words found in the vectors,
// weighted by that word count; similarity = exp(-EMD). NaN when a side has no known word.
double sentence_movers_similarity(const std::string& candidate, const std::string& reference,
                                  const WordVectors& vectors);

}  // namespace socnav::eval
