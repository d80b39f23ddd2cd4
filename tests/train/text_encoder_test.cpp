// Text encoders (model/text_encoder.h) on tiny BERT / RoBERTa folders written here, against a
// plain-loop reference of the BERT forward pass; WordPiece; broken folders give InputError.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "model/safetensors.h"
#include "model/text_encoder.h"
#include "model/tokenizer_trainer.h"
#include "common/input_error.h"

namespace socnav::model {
namespace {

namespace fs = std::filesystem;
using torch::Tensor;

constexpr int kHidden = 8, kLayers = 2, kHeads = 2, kInter = 16, kPositions = 16;
const std::vector<std::string> kVocab = {"[PAD]", "[UNK]", "[CLS]", "[SEP]", "the", "robot", "should",
                                         "stop", ".", "turn", "left", "##s", "walk", "##ing", ","};

std::map<std::string, Tensor> random_weights(int vocab, std::uint64_t seed) {
  torch::manual_seed(seed);
  std::map<std::string, Tensor> w;
  auto r = [](std::vector<int64_t> shape) { return torch::randn(shape) * 0.5; };
  w["embeddings.word_embeddings.weight"] = r({vocab, kHidden});
  w["embeddings.position_embeddings.weight"] = r({kPositions, kHidden});
  w["embeddings.token_type_embeddings.weight"] = r({2, kHidden});
  w["embeddings.LayerNorm.weight"] = 1 + r({kHidden}) * 0.1;
  w["embeddings.LayerNorm.bias"] = r({kHidden}) * 0.1;
  for (int l = 0; l < kLayers; ++l) {
    const std::string p = "encoder.layer." + std::to_string(l) + ".";
    for (const char* n : {"attention.self.query", "attention.self.key", "attention.self.value", "attention.output.dense"}) {
      w[p + n + ".weight"] = r({kHidden, kHidden});
      w[p + n + ".bias"] = r({kHidden});
    }
    w[p + "intermediate.dense.weight"] = r({kInter, kHidden});
    w[p + "intermediate.dense.bias"] = r({kInter});
    w[p + "output.dense.weight"] = r({kHidden, kInter});
    w[p + "output.dense.bias"] = r({kHidden});
    for (const char* n : {"attention.output.LayerNorm", "output.LayerNorm"}) {
      w[p + n + ".weight"] = 1 + r({kHidden}) * 0.1;
      w[p + n + ".bias"] = r({kHidden}) * 0.1;
    }
  }
  return w;
}

void write_folder(const fs::path& dir, const std::string& model_type, const std::map<std::string, Tensor>& w,
                  const std::string& prefix) {
  fs::create_directories(dir);
  std::ofstream(dir / "config.json") << "{\"model_type\": \"" << model_type << "\", \"hidden_size\": " << kHidden
                                     << ", \"num_hidden_layers\": " << kLayers << ", \"num_attention_heads\": " << kHeads
                                     << ", \"intermediate_size\": " << kInter << ", \"max_position_embeddings\": "
                                     << kPositions << ", \"type_vocab_size\": 2, \"layer_norm_eps\": 1e-12}";
  std::vector<std::pair<std::string, Tensor>> tensors;
  for (const auto& [n, t] : w) tensors.emplace_back(prefix + n, t);
  save_safetensors((dir / "model.safetensors").string(), tensors);
}

// Plain loops over std::vector, independent of the encoder's tensor code.
using Mat = std::vector<std::vector<double>>;
Mat linear(const Mat& x, const Tensor& w, const Tensor& b) {
  Mat y(x.size(), std::vector<double>(w.size(0)));
  auto wa = w.accessor<float, 2>();
  auto ba = b.accessor<float, 1>();
  for (size_t i = 0; i < x.size(); ++i)
    for (int64_t o = 0; o < w.size(0); ++o) {
      double s = ba[o];
      for (int64_t k = 0; k < w.size(1); ++k) s += wa[o][k] * x[i][k];
      y[i][o] = s;
    }
  return y;
}
Mat layer_norm(const Mat& x, const Tensor& g, const Tensor& b) {
  Mat y = x;
  for (auto& row : y) {
    double mean = 0, var = 0;
    for (double v : row) mean += v;
    mean /= row.size();
    for (double v : row) var += (v - mean) * (v - mean);
    var /= row.size();
    for (size_t k = 0; k < row.size(); ++k)
      row[k] = (row[k] - mean) / std::sqrt(var + 1e-12) * g[k].item<double>() + b[k].item<double>();
  }
  return y;
}
Mat add(const Mat& a, const Mat& b) {
  Mat y = a;
  for (size_t i = 0; i < y.size(); ++i)
    for (size_t k = 0; k < y[i].size(); ++k) y[i][k] += b[i][k];
  return y;
}

Mat reference_bert(const std::map<std::string, Tensor>& w, const std::vector<int>& ids, int position_offset) {
  Mat x(ids.size(), std::vector<double>(kHidden));
  for (size_t i = 0; i < ids.size(); ++i)
    for (int k = 0; k < kHidden; ++k)
      x[i][k] = w.at("embeddings.word_embeddings.weight")[ids[i]][k].item<double>() +
                w.at("embeddings.position_embeddings.weight")[static_cast<int64_t>(i) + position_offset][k].item<double>() +
                w.at("embeddings.token_type_embeddings.weight")[0][k].item<double>();
  x = layer_norm(x, w.at("embeddings.LayerNorm.weight"), w.at("embeddings.LayerNorm.bias"));
  const int d = kHidden / kHeads;
  for (int l = 0; l < kLayers; ++l) {
    const std::string p = "encoder.layer." + std::to_string(l) + ".";
    Mat q = linear(x, w.at(p + "attention.self.query.weight"), w.at(p + "attention.self.query.bias"));
    Mat k = linear(x, w.at(p + "attention.self.key.weight"), w.at(p + "attention.self.key.bias"));
    Mat v = linear(x, w.at(p + "attention.self.value.weight"), w.at(p + "attention.self.value.bias"));
    Mat ctx(x.size(), std::vector<double>(kHidden, 0));
    for (int h = 0; h < kHeads; ++h)
      for (size_t i = 0; i < x.size(); ++i) {
        std::vector<double> s(x.size());
        double mx = -1e300, z = 0;
        for (size_t j = 0; j < x.size(); ++j) {
          double dot = 0;
          for (int e = 0; e < d; ++e) dot += q[i][h * d + e] * k[j][h * d + e];
          s[j] = dot / std::sqrt(static_cast<double>(d));
          mx = std::max(mx, s[j]);
        }
        for (double& sj : s) z += (sj = std::exp(sj - mx));
        for (size_t j = 0; j < x.size(); ++j)
          for (int e = 0; e < d; ++e) ctx[i][h * d + e] += s[j] / z * v[j][h * d + e];
      }
    Mat a = linear(ctx, w.at(p + "attention.output.dense.weight"), w.at(p + "attention.output.dense.bias"));
    x = layer_norm(add(a, x), w.at(p + "attention.output.LayerNorm.weight"), w.at(p + "attention.output.LayerNorm.bias"));
    Mat m = linear(x, w.at(p + "intermediate.dense.weight"), w.at(p + "intermediate.dense.bias"));
    for (auto& row : m)
      for (double& t : row) t = 0.5 * t * (1 + std::erf(t / std::sqrt(2.0)));
    Mat o = linear(m, w.at(p + "output.dense.weight"), w.at(p + "output.dense.bias"));
    x = layer_norm(add(o, x), w.at(p + "output.LayerNorm.weight"), w.at(p + "output.LayerNorm.bias"));
  }
  return x;
}

TEST(TextEncoder, WordPiece) {
  EXPECT_EQ(wordpiece_tokenize(kVocab, "The robot, walking left."),
            (std::vector<std::string>{"the", "robot", ",", "walk", "##ing", "left", "."}));
  EXPECT_EQ(wordpiece_tokenize(kVocab, "turns zebra"), (std::vector<std::string>{"turn", "##s", "[UNK]"}));
  EXPECT_TRUE(wordpiece_tokenize(kVocab, "  ").empty());
}

TEST(TextEncoder, BertMatchesPlainReference) {
  const fs::path dir = fs::path(::testing::TempDir()) / "socnav_tiny_bert";
  fs::remove_all(dir);
  auto w = random_weights(static_cast<int>(kVocab.size()), 3);
  write_folder(dir, "bert", w, "bert.");
  {
    std::ofstream v(dir / "vocab.txt");
    for (const auto& t : kVocab) v << t << "\n";
  }
  auto enc = TextEncoder::load(dir.string(), 1);
  EXPECT_EQ(enc->kind(), "bert");
  EXPECT_EQ(enc->num_layers(), kLayers);
  auto e = enc->encode("The robot should stop.");
  ASSERT_EQ(e.ids, (std::vector<int>{2, 4, 5, 6, 7, 8, 3}));
  EXPECT_TRUE(e.special.front() && e.special.back() && !e.special[1]);
  Mat ref = reference_bert(w, e.ids, 0);
  for (size_t i = 0; i < ref.size(); ++i)
    for (int k = 0; k < kHidden; ++k) EXPECT_NEAR(e.embeddings[i][k], ref[i][k], 1e-4);
  // Layer 0 is the embedding output; the sentence embedding is the normalised mean.
  EXPECT_EQ(enc->encode("stop", 0).embeddings.size(), 3u);
  auto s = enc->sentence_embedding("The robot should stop.");
  double norm = 0, dot = 0;
  std::vector<double> mean(kHidden, 0);
  for (const auto& row : ref)
    for (int k = 0; k < kHidden; ++k) mean[k] += row[k] / ref.size();
  for (int k = 0; k < kHidden; ++k) norm += mean[k] * mean[k];
  for (int k = 0; k < kHidden; ++k) dot += s[k] * mean[k] / std::sqrt(norm);
  EXPECT_NEAR(dot, 1.0, 1e-5);
  EXPECT_THROW(enc->encode("x", kLayers + 1), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(TextEncoder, RobertaWithByteLevelBpe) {
  const fs::path dir = fs::path(::testing::TempDir()) / "socnav_tiny_roberta";
  fs::remove_all(dir);
  BpeTrainOptions bo;
  bo.vocab_size = 300;
  bo.special_tokens = {"<s>", "<pad>", "</s>", "<unk>"};
  auto tok = train_bpe({"the robot should stop", "the robot should turn left"}, bo);
  fs::create_directories(dir);
  tok->save((dir / "tokenizer.json").string());
  auto w = random_weights(static_cast<int>(tok->vocab_size()), 4);
  write_folder(dir, "roberta", w, "roberta.");
  {  // RoBERTa's pad_token_id (1) decides where positions start (pad + 1 = 2).
    std::ifstream in(dir / "config.json");
    std::string cfg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    cfg.insert(cfg.size() - 1, ", \"pad_token_id\": 1");
    std::ofstream(dir / "config.json") << cfg;
  }
  auto enc = TextEncoder::load(dir.string(), 1);
  EXPECT_EQ(enc->kind(), "roberta");
  auto e = enc->encode("the robot");
  EXPECT_EQ(e.ids.front(), tok->token_id("<s>"));
  EXPECT_EQ(e.ids.back(), tok->token_id("</s>"));
  Mat ref = reference_bert(w, e.ids, 2);
  for (size_t i = 0; i < ref.size(); ++i)
    for (int k = 0; k < kHidden; ++k) EXPECT_NEAR(e.embeddings[i][k], ref[i][k], 1e-4);
  fs::remove_all(dir);
}

TEST(TextEncoder, BrokenFoldersAreInputErrors) {
  const fs::path dir = fs::path(::testing::TempDir()) / "socnav_broken_bert";
  fs::remove_all(dir);
  EXPECT_THROW(TextEncoder::load(dir.string()), InputError);  // missing
  fs::create_directories(dir);
  EXPECT_THROW(TextEncoder::load(dir.string()), InputError);  // no config.json
  auto w = random_weights(static_cast<int>(kVocab.size()), 5);
  write_folder(dir, "bert", w, "");
  EXPECT_THROW(TextEncoder::load(dir.string()), InputError);  // no tokenizer
  {
    std::ofstream v(dir / "vocab.txt");
    for (const auto& t : kVocab) v << t << "\n";
  }
  EXPECT_NO_THROW(TextEncoder::load(dir.string()));
  // A wrong shape names the tensor.
  auto bad = w;
  bad["encoder.layer.1.output.dense.weight"] = torch::zeros({kHidden, kInter + 1});
  write_folder(dir, "bert", bad, "");
  try {
    TextEncoder::load(dir.string());
    FAIL() << "no error for a wrong shape";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("encoder.layer.1.output.dense.weight"), std::string::npos) << e.what();
  }
  // A missing tensor, an unknown model type, a vocab without [CLS].
  auto missing = w;
  missing.erase("encoder.layer.0.attention.self.key.bias");
  write_folder(dir, "bert", missing, "");
  EXPECT_THROW(TextEncoder::load(dir.string()), InputError);
  write_folder(dir, "gpt2", w, "");
  EXPECT_THROW(TextEncoder::load(dir.string()), InputError);
  write_folder(dir, "bert", w, "");
  std::ofstream(dir / "vocab.txt") << "[PAD]\n[SEP]\nthe\n";
  EXPECT_THROW(TextEncoder::load(dir.string()), InputError);
  {
    std::ofstream v(dir / "vocab.txt");
    for (const auto& t : kVocab) v << t << "\n";
  }
  std::ofstream(dir / "model.safetensors") << "not a safetensors file";
  EXPECT_THROW(TextEncoder::load(dir.string()), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace socnav::model
