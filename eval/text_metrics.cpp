#include "eval/text_metrics.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <unordered_set>

#include "common/input_error.h"
#include "common/outside_file.h"

namespace socnav::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using NgramCounts = std::map<std::vector<std::string>, int>;

NgramCounts ngrams(const std::vector<std::string>& tokens, size_t n) {
  NgramCounts out;
  for (size_t i = 0; i + n <= tokens.size(); ++i)
    out[std::vector<std::string>(tokens.begin() + i, tokens.begin() + i + n)] += 1;
  return out;
}

// Clipped matches and candidate n-gram count for one order n.
std::pair<long, long> clipped(const std::vector<std::string>& cand,
                              const std::vector<std::string>& ref, size_t n) {
  NgramCounts c = ngrams(cand, n), r = ngrams(ref, n);
  long matches = 0, total = 0;
  for (const auto& [g, k] : c) {
    total += k;
    auto it = r.find(g);
    if (it != r.end()) matches += std::min(k, it->second);
  }
  return {matches, total};
}

double brevity_penalty(double c, double r) {
  if (c <= 0) return 0;
  return c >= r ? 1.0 : std::exp(1.0 - r / c);
}

std::vector<std::string> split_sentences(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : text) {
    cur += ch;
    if (ch == '.' || ch == '!' || ch == '?' || ch == ';') {
      out.push_back(cur);
      cur.clear();
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

}  // namespace

std::vector<std::string> bleu_tokens(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(cur), cur.clear();
  };
  for (char ch : text) {
    unsigned char u = static_cast<unsigned char>(ch);
    if (std::isalnum(u) || ch == '\'') {
      cur += static_cast<char>(std::tolower(u));
    } else {
      flush();
      if (std::ispunct(u)) out.push_back(std::string(1, ch));
    }
  }
  flush();
  return out;
}

std::vector<std::string> word_tokens(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : text) {
    unsigned char u = static_cast<unsigned char>(ch);
    if (std::isalnum(u)) {
      cur += static_cast<char>(std::tolower(u));
    } else if (!cur.empty()) {
      out.push_back(cur);
      cur.clear();
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

double corpus_bleu4(const std::vector<std::string>& candidates,
                    const std::vector<std::string>& references) {
  if (candidates.empty() || candidates.size() != references.size()) return kNaN;
  long matches[4] = {0, 0, 0, 0}, totals[4] = {0, 0, 0, 0};
  double c_len = 0, r_len = 0;
  for (size_t i = 0; i < candidates.size(); ++i) {
    auto c = bleu_tokens(candidates[i]), r = bleu_tokens(references[i]);
    c_len += static_cast<double>(c.size());
    r_len += static_cast<double>(r.size());
    for (size_t n = 1; n <= 4; ++n) {
      auto [m, t] = clipped(c, r, n);
      matches[n - 1] += m;
      totals[n - 1] += t;
    }
  }
  double log_sum = 0;
  for (int n = 0; n < 4; ++n) {
    if (totals[n] == 0 || matches[n] == 0) return 0.0;
    log_sum += std::log(static_cast<double>(matches[n]) / static_cast<double>(totals[n]));
  }
  return brevity_penalty(c_len, r_len) * std::exp(log_sum / 4.0);
}

double sentence_bleu4(const std::string& candidate, const std::string& reference) {
  auto c = bleu_tokens(candidate), r = bleu_tokens(reference);
  if (c.empty() || r.empty()) return kNaN;
  double log_sum = 0;
  for (size_t n = 1; n <= 4; ++n) {
    auto [m, t] = clipped(c, r, n);
    double p = n == 1 ? (t > 0 ? static_cast<double>(m) / static_cast<double>(t) : 0.0)
                      : (static_cast<double>(m) + 1.0) / (static_cast<double>(t) + 1.0);
    if (p <= 0) return 0.0;
    log_sum += std::log(p);
  }
  return brevity_penalty(static_cast<double>(c.size()), static_cast<double>(r.size())) *
         std::exp(log_sum / 4.0);
}

PrecisionRecallF rouge_l(const std::string& candidate, const std::string& reference) {
  auto c = word_tokens(candidate), r = word_tokens(reference);
  if (c.empty() || r.empty()) return {kNaN, kNaN, kNaN};
  std::vector<std::vector<int>> lcs(c.size() + 1, std::vector<int>(r.size() + 1, 0));
  for (size_t i = 1; i <= c.size(); ++i)
    for (size_t j = 1; j <= r.size(); ++j)
      lcs[i][j] = c[i - 1] == r[j - 1] ? lcs[i - 1][j - 1] + 1 : std::max(lcs[i - 1][j], lcs[i][j - 1]);
  const double l = lcs[c.size()][r.size()];
  PrecisionRecallF s;
  s.precision = l / static_cast<double>(c.size());
  s.recall = l / static_cast<double>(r.size());
  s.f = l > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
  return s;
}

std::unordered_map<int, double> idf_weights(const std::vector<std::vector<int>>& reference_ids) {
  std::unordered_map<int, long> df;
  for (const auto& ids : reference_ids) {
    std::set<int> unique(ids.begin(), ids.end());
    for (int id : unique) df[id] += 1;
  }
  const double m = static_cast<double>(reference_ids.size());
  std::unordered_map<int, double> idf;
  for (const auto& [id, n] : df) idf[id] = std::log((m + 1.0) / (static_cast<double>(n) + 1.0));
  return idf;
}

namespace {

double dot_normalised(const std::vector<float>& a, const std::vector<float>& b) {
  double ab = 0, aa = 0, bb = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    ab += static_cast<double>(a[k]) * b[k];
    aa += static_cast<double>(a[k]) * a[k];
    bb += static_cast<double>(b[k]) * b[k];
  }
  if (aa <= 0 || bb <= 0) return kNaN;
  return ab / std::sqrt(aa * bb);
}

// Weighted mean over `from` rows of the best cosine to any `to` row.
double greedy_side(const Embeddings& from, const std::vector<double>& w, const Embeddings& to) {
  double num = 0, den = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    if (w[i] <= 0) continue;
    double best = -std::numeric_limits<double>::infinity();
    for (const auto& t : to) {
      double s = dot_normalised(from[i], t);
      if (!std::isnan(s)) best = std::max(best, s);
    }
    if (!std::isfinite(best)) continue;
    num += w[i] * best;
    den += w[i];
  }
  return den > 0 ? num / den : kNaN;
}

}  // namespace

PrecisionRecallF bertscore(const Embeddings& candidate, const std::vector<double>& cw,
                           const Embeddings& reference, const std::vector<double>& rw) {
  if (candidate.size() != cw.size() || reference.size() != rw.size())
    return {kNaN, kNaN, kNaN};
  PrecisionRecallF s;
  s.precision = greedy_side(candidate, cw, reference);
  s.recall = greedy_side(reference, rw, candidate);
  s.f = (std::isnan(s.precision) || std::isnan(s.recall) || s.precision + s.recall == 0)
            ? kNaN
            : 2 * s.precision * s.recall / (s.precision + s.recall);
  return s;
}

PrecisionRecallF rescale_with_baseline(const PrecisionRecallF& s, const PrecisionRecallF& b) {
  auto r = [](double x, double base) { return base >= 1 ? kNaN : (x - base) / (1 - base); };
  return {r(s.precision, b.precision), r(s.recall, b.recall), r(s.f, b.f)};
}

double cosine(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size() || a.empty()) return kNaN;
  return dot_normalised(a, b);
}

WordVectors WordVectors::load(const std::string& path, long max_words) {
  return from_text(read_outside_file(path), path, max_words);
}

WordVectors WordVectors::from_text(const std::string& text, const std::string& name,
                                   long max_words) {
  WordVectors wv;
  size_t pos = 0;
  int line_no = 0;
  std::vector<float> row;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const size_t sp = line.find(' ');
    if (sp == std::string::npos || sp == 0)
      throw InputError({name, line_no, 1}, "expected 'word v1 v2 ...' (a word, then numbers)");
    std::string word = line.substr(0, sp);
    for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    row.clear();
    const char* p = line.c_str() + sp;
    while (true) {
      while (*p == ' ' || *p == '\t') ++p;
      if (*p == '\0') break;
      char* e = nullptr;
      errno = 0;
      float v = std::strtof(p, &e);
      if (e == p || errno == ERANGE || !std::isfinite(v) || (*e != ' ' && *e != '\t' && *e != '\0'))
        throw InputError({name, line_no, static_cast<int>(p - line.c_str()) + 1},
                         "expected a number in word vector of '" + word + "'");
      row.push_back(v);
      p = e;
    }
    if (row.empty()) throw InputError({name, line_no, static_cast<int>(sp) + 1}, "word '" + word + "' has no vector");
    if (wv.dim_ == 0) wv.dim_ = static_cast<int>(row.size());
    if (static_cast<int>(row.size()) != wv.dim_)
      throw InputError({name, line_no, 1}, "vector of '" + word + "' has " + std::to_string(row.size()) +
                                               " numbers, expected " + std::to_string(wv.dim_) +
                                               " like the first line");
    if (wv.index_.emplace(word, wv.index_.size()).second)
      wv.data_.insert(wv.data_.end(), row.begin(), row.end());
    if (max_words > 0 && static_cast<long>(wv.index_.size()) >= max_words) break;
  }
  if (wv.index_.empty()) throw InputError({name, 0, 0}, "no word vectors in the file");
  return wv;
}

const float* WordVectors::find(const std::string& word) const {
  auto it = index_.find(word);
  return it == index_.end() ? nullptr : data_.data() + it->second * static_cast<size_t>(dim_);
}

bool is_stop_word(const std::string& w) {
  // NLTK's English stop-word list.
  static const std::unordered_set<std::string> kStop = {
      "i", "me", "my", "myself", "we", "our", "ours", "ourselves", "you", "you're", "you've",
      "you'll", "you'd", "your", "yours", "yourself", "yourselves", "he", "him", "his", "himself",
      "she", "she's", "her", "hers", "herself", "it", "it's", "its", "itself", "they", "them",
      "their", "theirs", "themselves", "what", "which", "who", "whom", "this", "that", "that'll",
      "these", "those", "am", "is", "are", "was", "were", "be", "been", "being", "have", "has",
      "had", "having", "do", "does", "did", "doing", "a", "an", "the", "and", "but", "if", "or",
      "because", "as", "until", "while", "of", "at", "by", "for", "with", "about", "against",
      "between", "into", "through", "during", "before", "after", "above", "below", "to", "from",
      "up", "down", "in", "out", "on", "off", "over", "under", "again", "further", "then",
      "once", "here", "there", "when", "where", "why", "how", "all", "any", "both", "each",
      "few", "more", "most", "other", "some", "such", "no", "nor", "not", "only", "own", "same",
      "so", "than", "too", "very", "s", "t", "can", "will", "just", "don", "don't", "should",
      "should've", "now", "d", "ll", "m", "o", "re", "ve", "y", "ain", "aren", "aren't", "couldn",
      "couldn't", "didn", "didn't", "doesn", "doesn't", "hadn", "hadn't", "hasn", "hasn't",
      "haven", "haven't", "isn", "isn't", "ma", "mightn", "mightn't", "mustn", "mustn't", "needn",
      "needn't", "shan", "shan't", "shouldn", "shouldn't", "wasn", "wasn't", "weren", "weren't",
      "won", "won't", "wouldn", "wouldn't"};
  return kStop.count(w) > 0;
}

double earth_movers_distance(const std::vector<std::vector<float>>& a, const std::vector<double>& wa,
                             const std::vector<std::vector<float>>& b, const std::vector<double>& wb) {
  const size_t n = a.size(), m = b.size();
  if (n == 0 || m == 0 || wa.size() != n || wb.size() != m) return kNaN;
  double sa = 0, sb = 0;
  for (double w : wa) sa += std::max(0.0, w);
  for (double w : wb) sb += std::max(0.0, w);
  if (sa <= 0 || sb <= 0) return kNaN;
  std::vector<double> supply(n), demand(m);
  for (size_t i = 0; i < n; ++i) supply[i] = std::max(0.0, wa[i]) / sa;
  for (size_t j = 0; j < m; ++j) demand[j] = std::max(0.0, wb[j]) / sb;
  std::vector<std::vector<double>> cost(n, std::vector<double>(m)), flow(n, std::vector<double>(m, 0));
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < m; ++j) {
      double d2 = 0;
      for (size_t k = 0; k < a[i].size() && k < b[j].size(); ++k) {
        double d = static_cast<double>(a[i][k]) - b[j][k];
        d2 += d * d;
      }
      cost[i][j] = std::sqrt(d2);
    }
  // Successive shortest paths (Bellman-Ford) on the residual transport graph. Nodes: 0..n-1
  // sources, n..n+m-1 sinks. Each augmentation empties a supply, fills a demand or cancels a
  // flow, so it ends after a few rounds for the small sets here.
  constexpr double kEps = 1e-12;
  const double inf = std::numeric_limits<double>::infinity();
  for (int iter = 0; iter < 1000 * static_cast<int>(n + m); ++iter) {
    double remaining = 0;
    for (double s : supply) remaining += s;
    if (remaining <= 1e-9) break;
    std::vector<double> dist(n + m, inf);
    std::vector<int> prev(n + m, -1);
    for (size_t i = 0; i < n; ++i)
      if (supply[i] > kEps) dist[i] = 0;
    for (size_t round = 0; round < n + m; ++round) {
      bool changed = false;
      for (size_t i = 0; i < n; ++i) {
        if (dist[i] == inf) continue;
        for (size_t j = 0; j < m; ++j)
          if (dist[i] + cost[i][j] < dist[n + j] - kEps) {
            dist[n + j] = dist[i] + cost[i][j];
            prev[n + j] = static_cast<int>(i);
            changed = true;
          }
      }
      for (size_t j = 0; j < m; ++j) {
        if (dist[n + j] == inf) continue;
        for (size_t i = 0; i < n; ++i)
          if (flow[i][j] > kEps && dist[n + j] - cost[i][j] < dist[i] - kEps) {
            dist[i] = dist[n + j] - cost[i][j];
            prev[i] = static_cast<int>(n + j);
            changed = true;
          }
      }
      if (!changed) break;
    }
    int best = -1;
    for (size_t j = 0; j < m; ++j)
      if (demand[j] > kEps && dist[n + j] < inf && (best < 0 || dist[n + j] < dist[best]))
        best = static_cast<int>(n + j);
    if (best < 0) break;
    // Bottleneck along the path back to a source.
    double amount = demand[best - n];
    int v = best;
    while (prev[v] >= 0) {
      int u = prev[v];
      if (u >= static_cast<int>(n)) amount = std::min(amount, flow[v][u - n]);  // cancel flow u->v
      v = u;
    }
    amount = std::min(amount, supply[v]);
    demand[best - n] -= amount;
    supply[v] -= amount;
    v = best;
    while (prev[v] >= 0) {
      int u = prev[v];
      if (u < static_cast<int>(n)) flow[u][v - n] += amount;
      else flow[v][u - n] -= amount;
      v = u;
    }
  }
  double total = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < m; ++j) total += flow[i][j] * cost[i][j];
  return total;
}

double sentence_movers_similarity(const std::string& candidate, const std::string& reference,
                                  const WordVectors& vectors) {
  auto bag = [&](const std::string& text, std::vector<std::vector<float>>& points,
                 std::vector<double>& weights) {
    for (const std::string& sentence : split_sentences(text)) {
      std::vector<float> mean(vectors.dim(), 0.0f);
      int count = 0;
      for (const std::string& w : word_tokens(sentence)) {
        if (is_stop_word(w)) continue;
        const float* v = vectors.find(w);
        if (!v) continue;
        for (int k = 0; k < vectors.dim(); ++k) mean[k] += v[k];
        ++count;
      }
      if (count == 0) continue;
      for (float& x : mean) x /= static_cast<float>(count);
      points.push_back(std::move(mean));
      weights.push_back(count);
    }
  };
  std::vector<std::vector<float>> pa, pb;
  std::vector<double> wa, wb;
  bag(candidate, pa, wa);
  bag(reference, pb, wb);
  const double d = earth_movers_distance(pa, wa, pb, wb);
  return std::isnan(d) ? kNaN : std::exp(-d);
}

}  // namespace socnav::eval
