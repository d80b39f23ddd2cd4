// Byte-level BPE trainer. See tokenizer_trainer.h.
#include "model/tokenizer_trainer.h"

#include <algorithm>
#include <map>
#include <queue>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace socnav::model {
namespace {

using PairKey = std::uint64_t;
PairKey key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}
int left_of(PairKey k) { return static_cast<int>(k >> 32); }
int right_of(PairKey k) { return static_cast<int>(k & 0xFFFFFFFFu); }

struct Candidate {
  long count;
  PairKey pair;
  // Max-heap order: more frequent first, then the smaller pair.
  bool operator<(const Candidate& o) const {
    if (count != o.count) return count < o.count;
    return pair > o.pair;
  }
};

struct Word {
  std::vector<int> symbols;
  long count = 0;
};

// Text with the special tokens cut out.
std::vector<std::string> cut_specials(const std::string& text, const std::vector<std::string>& specials) {
  std::vector<std::string> out;
  size_t start = 0, i = 0;
  while (i < text.size()) {
    size_t len = 0;
    for (const auto& s : specials)
      if (!s.empty() && s.size() > len && text.compare(i, s.size(), s) == 0) len = s.size();
    if (len == 0) {
      ++i;
      continue;
    }
    if (i > start) out.push_back(text.substr(start, i - start));
    start = i = i + len;
  }
  if (start < text.size()) out.push_back(text.substr(start));
  return out;
}

}  // namespace

void BpeTrainOptions::validate() const {
  if (special_tokens.empty()) throw std::invalid_argument("train_bpe: at least one special token (eos)");
  std::unordered_set<std::string> seen;
  for (const auto& s : special_tokens)
    if (s.empty() || !seen.insert(s).second)
      throw std::invalid_argument("train_bpe: special tokens must be non-empty and distinct");
  if (vocab_size < special_tokens.size() + 256)
    throw std::invalid_argument("train_bpe: vocab_size " + std::to_string(vocab_size) +
                                " is below the special tokens + 256 byte symbols");
  if (min_frequency < 1) throw std::invalid_argument("train_bpe: min_frequency must be >= 1");
}

std::unique_ptr<BpeTokenizer> train_bpe(const std::vector<std::string>& corpus,
                                        const BpeTrainOptions& options) {
  options.validate();
  // Word frequencies (byte-mapped pre-tokens), sorted for determinism.
  std::map<std::string, long> word_counts;
  for (const auto& line : corpus) {
    if (utf8_invalid_at(line) != std::string::npos)
      throw std::invalid_argument("train_bpe: corpus line is not valid UTF-8");
    for (const auto& chunk : cut_specials(line, options.special_tokens))
      for (const auto& w : gpt2_pre_tokenize(chunk)) ++word_counts[bytes_to_unicode_string(w)];
  }

  std::vector<std::string> vocab = options.special_tokens;
  std::vector<std::string> byte_symbols(byte_to_unicode().begin(), byte_to_unicode().end());
  // Code-point order of the symbols, as Hugging Face's trainer sorts its alphabet.
  auto code_point = [](const std::string& s) {
    unsigned char c = static_cast<unsigned char>(s[0]);
    if (c < 0x80) return static_cast<std::uint32_t>(c);
    return ((c & 0x1Fu) << 6) | (static_cast<unsigned char>(s[1]) & 0x3Fu);  // all are < U+0800
  };
  std::sort(byte_symbols.begin(), byte_symbols.end(),
            [&](const std::string& a, const std::string& b) { return code_point(a) < code_point(b); });
  std::unordered_map<std::string, int> id_of;
  for (size_t i = 0; i < vocab.size(); ++i) id_of[vocab[i]] = static_cast<int>(i);
  for (const auto& s : byte_symbols) {
    id_of[s] = static_cast<int>(vocab.size());
    vocab.push_back(s);
  }

  std::vector<Word> words;
  words.reserve(word_counts.size());
  for (const auto& [w, count] : word_counts) {
    Word word;
    word.count = count;
    for (size_t i = 0; i < w.size();) {
      size_t n = (static_cast<unsigned char>(w[i]) < 0x80) ? 1 : 2;  // mapped symbols: 1 or 2 bytes
      word.symbols.push_back(id_of.at(w.substr(i, n)));
      i += n;
    }
    words.push_back(std::move(word));
  }

  std::unordered_map<PairKey, long> pair_count;
  std::unordered_map<PairKey, std::vector<int>> pair_words;  // may list a word twice or stale
  for (size_t wi = 0; wi < words.size(); ++wi) {
    const auto& s = words[wi].symbols;
    for (size_t i = 0; i + 1 < s.size(); ++i) {
      PairKey k = key(s[i], s[i + 1]);
      pair_count[k] += words[wi].count;
      pair_words[k].push_back(static_cast<int>(wi));
    }
  }
  std::priority_queue<Candidate> heap;
  for (const auto& [k, c] : pair_count) heap.push({c, k});

  std::vector<std::pair<std::string, std::string>> merges;
  std::vector<int> last_seen(words.size(), -1);  // dedups pair_words per merge
  while (vocab.size() < options.vocab_size && !heap.empty()) {
    Candidate top = heap.top();
    heap.pop();
    long actual = pair_count.count(top.pair) ? pair_count[top.pair] : 0;
    if (actual != top.count) {  // stale entry: counts of old pairs only fall
      if (actual > 0) heap.push({actual, top.pair});
      continue;
    }
    if (top.count < options.min_frequency) break;
    int a = left_of(top.pair), b = right_of(top.pair);
    // Two different merges can spell the same token ("a"+"bc", "ab"+"c"): one id for both.
    std::string merged_token = vocab[a] + vocab[b];
    auto existing = id_of.find(merged_token);
    int merged = existing != id_of.end() ? existing->second : static_cast<int>(vocab.size());
    if (existing == id_of.end()) {
      id_of[merged_token] = merged;
      vocab.push_back(merged_token);
    }
    merges.emplace_back(vocab[a], vocab[b]);
    const int step = static_cast<int>(merges.size());

    std::unordered_set<PairKey> grown;
    std::vector<int> candidates = std::move(pair_words[top.pair]);
    pair_words.erase(top.pair);
    for (int wi : candidates) {
      if (last_seen[wi] == step) continue;
      last_seen[wi] = step;
      Word& w = words[wi];
      auto& s = w.symbols;
      bool has = false;
      for (size_t i = 0; i + 1 < s.size() && !has; ++i) has = s[i] == a && s[i + 1] == b;
      if (!has) continue;
      for (size_t i = 0; i + 1 < s.size(); ++i) pair_count[key(s[i], s[i + 1])] -= w.count;
      std::vector<int> next;
      next.reserve(s.size());
      for (size_t i = 0; i < s.size();) {
        if (i + 1 < s.size() && s[i] == a && s[i + 1] == b) {
          next.push_back(merged);
          i += 2;
        } else {
          next.push_back(s[i++]);
        }
      }
      s = std::move(next);
      for (size_t i = 0; i + 1 < s.size(); ++i) {
        PairKey k = key(s[i], s[i + 1]);
        pair_count[k] += w.count;
        if (s[i] == merged || s[i + 1] == merged) {
          pair_words[k].push_back(wi);
          grown.insert(k);
        }
      }
    }
    pair_count.erase(top.pair);
    // Push new pairs in a fixed order so the heap (and ties) never depend on hash order.
    std::vector<PairKey> fresh(grown.begin(), grown.end());
    std::sort(fresh.begin(), fresh.end());
    for (PairKey k : fresh)
      if (pair_count[k] > 0) heap.push({pair_count[k], k});
  }

  std::vector<AddedToken> added;
  for (size_t i = 0; i < options.special_tokens.size(); ++i) {
    AddedToken t;
    t.id = static_cast<int>(i);
    t.content = options.special_tokens[i];
    t.special = true;
    t.normalized = false;
    added.push_back(t);
  }
  auto tok = std::make_unique<BpeTokenizer>(std::move(vocab), std::move(merges), std::move(added),
                                            BpeOptions{}, "<trained bpe>");
  tok->eos_id = tok->bos_id = tok->pad_id = 0;
  return tok;
}

}  // namespace socnav::model
