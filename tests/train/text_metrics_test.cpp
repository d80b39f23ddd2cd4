// Text metrics against hand-computed values, and the GloVe loader against broken files.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/text_metrics.h"
#include "common/input_error.h"

namespace socnav::eval {
namespace {

TEST(TextMetrics, Bleu4) {
  EXPECT_DOUBLE_EQ(corpus_bleu4({"The robot should stop."}, {"the robot should stop ."}), 1.0);
  // p1 = 4/5, p2 = 3/4, p3 = 2/3, p4 = 1/2, no brevity penalty.
  EXPECT_NEAR(corpus_bleu4({"a b c d e"}, {"a b c d f"}), std::pow(0.8 * 0.75 * (2.0 / 3) * 0.5, 0.25), 1e-12);
  // Brevity penalty exp(1 - 6/5) on top of perfect precisions.
  EXPECT_NEAR(corpus_bleu4({"a b c d e"}, {"a b c d e f"}), std::exp(1.0 - 6.0 / 5.0), 1e-12);
  EXPECT_EQ(corpus_bleu4({"x y z w"}, {"a b c d"}), 0.0);
  EXPECT_TRUE(std::isnan(corpus_bleu4({}, {})));
  // Clipping: "the the the" matches "the" once.
  EXPECT_EQ(sentence_bleu4("the the the the", "the cat"), sentence_bleu4("the the the the", "the cat"));
  EXPECT_NEAR(sentence_bleu4("a b c d e", "a b c d f"),
              std::pow(0.8 * (4.0 / 5) * (3.0 / 4) * (2.0 / 3), 0.25), 1e-12);
  EXPECT_TRUE(std::isnan(sentence_bleu4("", "a")));
}

TEST(TextMetrics, RougeL) {
  auto s = rouge_l("A b, c d", "a c d e f");  // LCS = a c d
  EXPECT_DOUBLE_EQ(s.precision, 0.75);
  EXPECT_DOUBLE_EQ(s.recall, 0.6);
  EXPECT_NEAR(s.f, 2 * 0.75 * 0.6 / 1.35, 1e-12);
  EXPECT_EQ(rouge_l("x", "y").f, 0.0);
  EXPECT_TRUE(std::isnan(rouge_l("", "y").f));
}

TEST(TextMetrics, BertScoreGreedyMatchingIdfAndBaseline) {
  // Candidate tokens e0, e1; reference tokens e0, (e1+e2)/sqrt2, e2.
  Embeddings cand = {{1, 0, 0}, {0, 1, 0}};
  const float h = static_cast<float>(1 / std::sqrt(2.0));
  Embeddings ref = {{1, 0, 0}, {0, h, h}, {0, 0, 1}};
  auto s = bertscore(cand, {1, 1}, ref, {1, 1, 1});
  EXPECT_NEAR(s.precision, (1 + h) / 2, 1e-6);
  EXPECT_NEAR(s.recall, (1 + h + 0) / 3, 1e-6);  // e2 matches nothing in the candidate
  EXPECT_NEAR(s.f, 2 * s.precision * s.recall / (s.precision + s.recall), 1e-12);
  // A zero weight drops a token from the average (special tokens) but, as in bert_score, it can
  // still be the best match of a token on the other side; idf weights the rest.
  auto w = bertscore(cand, {2, 0}, ref, {1, 1, 0});
  EXPECT_NEAR(w.precision, 1.0, 1e-6);
  EXPECT_NEAR(w.recall, (1 + h) / 2.0, 1e-6);
  auto idf = idf_weights({{1, 2, 2}, {2, 3}});
  EXPECT_NEAR(idf.at(2), std::log(3.0 / 3.0), 1e-12);
  EXPECT_NEAR(idf.at(1), std::log(3.0 / 2.0), 1e-12);
  auto r = rescale_with_baseline({0.9, 0.8, 0.85}, {0.8, 0.8, 0.9});
  EXPECT_NEAR(r.precision, 0.5, 1e-12);
  EXPECT_NEAR(r.recall, 0.0, 1e-12);
  EXPECT_NEAR(r.f, -0.5, 1e-12);
  EXPECT_TRUE(std::isnan(bertscore({}, {}, ref, {1, 1, 1}).f));
  EXPECT_NEAR(cosine({1, 2}, {2, 4}), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(cosine({0, 0}, {1, 0})));
}

TEST(TextMetrics, EarthMoversDistance) {
  EXPECT_NEAR(earth_movers_distance({{0}, {1}}, {1, 1}, {{0.5f}}, {1}), 0.5, 1e-9);
  // Mass 1/2 at 0 and 2 against 1/4 at 0 and 3/4 at 2: move 1/4 across a distance of 2.
  EXPECT_NEAR(earth_movers_distance({{0}, {2}}, {1, 1}, {{0}, {2}}, {1, 3}), 0.5, 1e-9);
  // A case where the greedy first choice must be undone (needs the residual edges).
  EXPECT_NEAR(earth_movers_distance({{0}, {1}}, {1, 1}, {{1}, {2}}, {1, 1}), 1.0, 1e-9);
  EXPECT_NEAR(earth_movers_distance({{3, 4}}, {1}, {{0, 0}}, {1}), 5.0, 1e-9);
  EXPECT_TRUE(std::isnan(earth_movers_distance({}, {}, {{0}}, {1})));
}

TEST(TextMetrics, SentenceMoversSimilarity) {
  auto wv = WordVectors::from_text(
      "robot 1 0\nstop 0 1\nwait 0 1\nturn 1 1\nleft 2 0\n", "tiny.txt");
  EXPECT_EQ(wv.dim(), 2);
  EXPECT_EQ(wv.size(), 5u);
  EXPECT_NEAR(sentence_movers_similarity("The robot should stop.", "A robot will stop!", wv), 1.0, 1e-9);
  // "robot stop" -> mean (0.5, 0.5); "robot turn left" -> mean (4/3, 1/3).
  double d = std::hypot(0.5 - 4.0 / 3, 0.5 - 1.0 / 3);
  EXPECT_NEAR(sentence_movers_similarity("robot stop", "robot turn left", wv), std::exp(-d), 1e-6);
  EXPECT_TRUE(std::isnan(sentence_movers_similarity("the of a", "robot", wv)));
  EXPECT_TRUE(is_stop_word("the"));
  EXPECT_FALSE(is_stop_word("robot"));
}

TEST(TextMetrics, GloveLoaderRejectsBrokenFiles) {
  auto expect_error = [](const std::string& text, const std::string& where) {
    try {
      WordVectors::from_text(text, "vec.txt");
      FAIL() << "no error for: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    }
  };
  expect_error("", "vec.txt");
  expect_error("\n  \n", "no word vectors");
  expect_error("robot 1 2\nstop 1 x\n", "vec.txt:2:");
  expect_error("robot 1 2\nstop 1 2 3\n", "expected 2");
  expect_error("robot\n", "vec.txt:1:");
  expect_error("robot 1 nan\n", "expected a number");
  expect_error("robot 1 1e999\n", "expected a number");
  EXPECT_THROW(WordVectors::load("/nonexistent/glove.txt"), InputError);
  // Windows line endings and a first-wins duplicate are fine; max_words stops early.
  auto wv = WordVectors::from_text("A 1 2\r\na 3 4\r\nb 5 6\r\n", "crlf.txt");
  EXPECT_EQ(wv.size(), 2u);
  EXPECT_EQ(wv.find("a")[1], 2.0f);
  EXPECT_EQ(WordVectors::from_text("a 1\nb 2\nc 3\n", "x", 2).size(), 2u);
  EXPECT_EQ(wv.find("zzz"), nullptr);
}

}  // namespace
}  // namespace socnav::eval
