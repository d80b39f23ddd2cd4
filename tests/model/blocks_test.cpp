// Each building block against a plain loop-by-loop reference written here, on tiny random
// inputs: activations, LayerNorm / RMSNorm, rotary (full and partial), attention (grouped heads,
// masks), patch embedding, and the vision towers' first layers.
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "model/config.h"
#include "model/layers.h"
#include "model/lora.h"
#include "model/vision.h"
#include "common/input_error.h"

namespace socnav::model {
namespace {

at::Tensor randn(std::vector<int64_t> shape, uint64_t seed) {
  return at::randn(shape, at::detail::createCPUGenerator(seed));
}

void expect_close(const at::Tensor& a, const at::Tensor& b, double tol = 1e-5) {
  ASSERT_EQ(a.sizes(), b.sizes());
  double diff = (a - b).abs().max().item<double>();
  EXPECT_LE(diff, tol) << "max abs difference " << diff;
}

// --- activations ------------------------------------------------------------------------------
TEST(Blocks, ActivationsMatchTheirFormulas) {
  at::Tensor x = at::linspace(-6, 6, 97);
  auto ref = [&](auto f) {
    at::Tensor y = at::empty_like(x);
    for (int64_t i = 0; i < x.numel(); ++i) y[i] = f(x[i].item<double>());
    return y;
  };
  const double k = std::sqrt(2.0 / M_PI);
  auto tanh_gelu = [&](double v) {
    return 0.5 * v * (1 + std::tanh(k * (v + 0.044715 * v * v * v)));
  };
  expect_close(activate(x, Activation::kGeluNew), ref(tanh_gelu));
  expect_close(activate(x, Activation::kGeluTanh), ref(tanh_gelu));
  expect_close(activate(x, Activation::kGelu),
               ref([](double v) { return 0.5 * v * (1 + std::erf(v / std::sqrt(2.0))); }));
  expect_close(activate(x, Activation::kQuickGelu),
               ref([](double v) { return v / (1 + std::exp(-1.702 * v)); }));
  expect_close(activate(x, Activation::kSilu),
               ref([](double v) { return v / (1 + std::exp(-v)); }));
  // The exact and tanh GELUs really differ (the test would catch a swapped name).
  EXPECT_GT((activate(x, Activation::kGelu) - activate(x, Activation::kGeluNew))
                .abs()
                .max()
                .item<double>(),
            1e-4);
  EXPECT_THROW(parse_activation("gelu_fancy", "cfg"), InputError);
  EXPECT_EQ(parse_activation("gelu_new", "cfg"), Activation::kGeluNew);
}

// --- norms ------------------------------------------------------------------------------------
TEST(Blocks, LayerNormAndRmsNormMatchLoops) {
  at::Tensor x = randn({3, 5, 16}, 1), w = randn({16}, 2), b = randn({16}, 3);
  at::Tensor ln = at::empty_like(x), rms = at::empty_like(x);
  for (int64_t i = 0; i < 3; ++i)
    for (int64_t j = 0; j < 5; ++j) {
      double mean = 0, sq = 0;
      for (int64_t c = 0; c < 16; ++c) mean += x[i][j][c].item<double>();
      mean /= 16;
      for (int64_t c = 0; c < 16; ++c) sq += std::pow(x[i][j][c].item<double>() - mean, 2);
      double var = sq / 16, ms = 0;
      for (int64_t c = 0; c < 16; ++c) ms += std::pow(x[i][j][c].item<double>(), 2);
      ms /= 16;
      for (int64_t c = 0; c < 16; ++c) {
        double v = x[i][j][c].item<double>();
        ln[i][j][c] =
            (v - mean) / std::sqrt(var + 1e-5) * w[c].item<double>() + b[c].item<double>();
        rms[i][j][c] = v / std::sqrt(ms + 1e-6) * w[c].item<double>();
      }
    }
  expect_close(layer_norm(x, w, b, 1e-5), ln, 1e-4);
  expect_close(rms_norm(x, w, 1e-6), rms, 1e-4);

  Norm layer(16, /*rms=*/false, /*bias=*/true, 1e-5), rms_layer(16, true, true, 1e-6);
  EXPECT_EQ(layer.named_parameters().size(), 2u);      // weight, bias
  EXPECT_EQ(rms_layer.named_parameters().size(), 1u);  // RMSNorm has no bias
}

// --- rotary -----------------------------------------------------------------------------------
// Reference: rotate pairs (i, i + rot/2) of the first `rot` dims by angle pos * theta^(-2i/rot).
at::Tensor rotary_reference(const at::Tensor& x, const at::Tensor& pos, int rot, double theta) {
  at::Tensor y = x.clone();
  const int64_t b = x.size(0), h = x.size(1), t = x.size(2);
  for (int64_t bi = 0; bi < b; ++bi)
    for (int64_t hi = 0; hi < h; ++hi)
      for (int64_t ti = 0; ti < t; ++ti)
        for (int i = 0; i < rot / 2; ++i) {
          double angle = pos[bi][ti].item<double>() * std::pow(theta, -2.0 * i / rot);
          double x1 = x[bi][hi][ti][i].item<double>(),
                 x2 = x[bi][hi][ti][i + rot / 2].item<double>();
          y[bi][hi][ti][i] = x1 * std::cos(angle) - x2 * std::sin(angle);
          y[bi][hi][ti][i + rot / 2] = x2 * std::cos(angle) + x1 * std::sin(angle);
        }
  return y;
}

TEST(Blocks, RotaryFullAndPartialMatchPairRotation) {
  at::Tensor x = randn({2, 3, 4, 16}, 4);
  at::Tensor pos = at::tensor({0, 1, 2, 7, 5, 6, 7, 300}, at::kLong).view({2, 4});
  for (int rot : {16, 6}) {  // full and partial (Phi-2 rotates 32 of 80)
    at::Tensor y = apply_rotary(x, rotary_tables(pos, rot, 10000.0));
    expect_close(y, rotary_reference(x, pos, rot, 10000.0), 2e-4);
    if (rot < 16) expect_close(y.narrow(-1, rot, 16 - rot), x.narrow(-1, rot, 16 - rot), 0);
  }
  // Position 0 is the identity.
  at::Tensor zero = at::zeros({1, 1}, at::kLong);
  at::Tensor x0 = randn({1, 2, 1, 8}, 5);
  expect_close(apply_rotary(x0, rotary_tables(zero, 8, 10000.0)), x0, 1e-6);
}

// --- attention --------------------------------------------------------------------------------
at::Tensor attention_reference(const at::Tensor& q, const at::Tensor& k, const at::Tensor& v,
                               const at::Tensor& masked) {
  const int64_t b = q.size(0), h = q.size(1), tq = q.size(2), d = q.size(3);
  const int64_t hkv = k.size(1), tk = k.size(2);
  at::Tensor out = at::zeros_like(q);
  for (int64_t bi = 0; bi < b; ++bi)
    for (int64_t hi = 0; hi < h; ++hi) {
      const int64_t kv = hi / (h / hkv);
      for (int64_t i = 0; i < tq; ++i) {
        std::vector<double> s(tk);
        double top = -1e300;
        for (int64_t j = 0; j < tk; ++j) {
          if (masked.defined() && masked[bi][0][i][j].item<bool>()) {
            s[j] = -1e300;
            continue;
          }
          double dot = 0;
          for (int64_t c = 0; c < d; ++c)
            dot += q[bi][hi][i][c].item<double>() * k[bi][kv][j][c].item<double>();
          s[j] = dot / std::sqrt(static_cast<double>(d));
          top = std::max(top, s[j]);
        }
        double z = 0;
        for (auto& e : s) z += e = (e <= -1e299 ? 0 : std::exp(e - top));
        for (int64_t c = 0; c < d; ++c) {
          double acc = 0;
          for (int64_t j = 0; j < tk; ++j) acc += s[j] / z * v[bi][kv][j][c].item<double>();
          out[bi][hi][i][c] = acc;
        }
      }
    }
  return out;
}

TEST(Blocks, AttentionWithGroupedHeadsAndCausalMask) {
  at::Tensor q = randn({2, 4, 5, 8}, 6), k = randn({2, 2, 5, 8}, 7), v = randn({2, 2, 5, 8}, 8);
  at::Tensor masked = causal_mask(2, 0, 5, {});
  ASSERT_TRUE(masked.defined());
  expect_close(attention(q, k, v, masked, 1.0 / std::sqrt(8.0)),
               attention_reference(q, k, v, masked), 1e-5);
  // No mask: every query sees every key.
  expect_close(attention(q, k, v, {}, 1.0 / std::sqrt(8.0)), attention_reference(q, k, v, {}),
               1e-5);
  // Padding: row 0's first two keys are padding; queries must ignore them.
  at::Tensor valid = at::ones({2, 5}, at::kBool);
  valid[0][0] = false;
  valid[0][1] = false;
  at::Tensor padded = causal_mask(2, 0, 5, valid);
  EXPECT_TRUE(padded[0][0][3][1].item<bool>());
  EXPECT_FALSE(padded[1][0][3][1].item<bool>());
  expect_close(attention(q, k, v, padded, 1.0 / std::sqrt(8.0)).narrow(2, 2, 3),
               attention_reference(q, k, v, padded).narrow(2, 2, 3), 1e-5);
  // A single new token after a cache of 4 needs no mask at all.
  EXPECT_FALSE(causal_mask(2, 4, 1, {}).defined());
}

// --- patch embedding and vision towers ---------------------------------------------------------
at::Tensor patch_embed_reference(const at::Tensor& px, const at::Tensor& w, const at::Tensor& bias,
                                 int p) {
  const int64_t b = px.size(0), c = px.size(1), gh = px.size(2) / p, gw = px.size(3) / p,
                hid = w.size(0);
  at::Tensor out = at::zeros({b, gh * gw, hid});
  auto pa = px.accessor<float, 4>();
  auto wa = w.accessor<float, 4>();
  for (int64_t bi = 0; bi < b; ++bi)
    for (int64_t gy = 0; gy < gh; ++gy)
      for (int64_t gx = 0; gx < gw; ++gx)
        for (int64_t o = 0; o < hid; ++o) {
          double acc = bias.defined() ? bias[o].item<double>() : 0.0;
          for (int64_t ci = 0; ci < c; ++ci)
            for (int y = 0; y < p; ++y)
              for (int x = 0; x < p; ++x)
                acc += pa[bi][ci][gy * p + y][gx * p + x] * wa[o][ci][y][x];
          out[bi][gy * gw + gx][o] = acc;
        }
  return out;
}

TEST(Blocks, SiglipEmbeddingsArePatchConvPlusPositions) {
  VisionConfig c = vision_preset("tiny-siglip");  // 32 px, patch 8 -> 16 patches, hidden 32
  VisionTower tower(c, 0);
  init_module(tower, 0.5, 11);
  auto params = tower.named_parameters();
  at::Tensor w = params["vision_model.embeddings.patch_embedding.weight"];
  at::Tensor b = params["vision_model.embeddings.patch_embedding.bias"];
  at::Tensor pos = params["vision_model.embeddings.position_embedding.weight"];
  EXPECT_EQ(pos.sizes(), (at::IntArrayRef{16, 32}));
  at::Tensor px = randn({2, 3, 32, 32}, 12);
  at::Tensor expected = patch_embed_reference(px, w, b, 8) + pos.unsqueeze(0);
  expect_close(tower.forward(px), expected, 1e-4);  // no CLS: 16 tokens
  // Sizes that are not a multiple of the patch floor, like so400m's 384 px / 14 = 27.
  c.image_size = 36;
  VisionTower floored(c, 0);
  EXPECT_EQ(floored.forward(randn({1, 3, 36, 36}, 13)).size(1), 16);
}

// One pre-LN block written out by hand.
at::Tensor vit_block_reference(const at::Tensor& x,
                               const torch::OrderedDict<std::string, at::Tensor>& p,
                               const std::string& pre, int heads, Activation act, double eps,
                               bool dino) {
  auto P = [&](const std::string& n) { return p[pre + n]; };
  auto lin = [&](const at::Tensor& h, const std::string& n) {
    return at::matmul(h, P(n + ".weight").t()) + P(n + ".bias");
  };
  const std::string n1 = dino ? "norm1" : "layer_norm1", n2 = dino ? "norm2" : "layer_norm2";
  const std::string q = dino ? "attention.attention.query" : "self_attn.q_proj";
  const std::string k = dino ? "attention.attention.key" : "self_attn.k_proj";
  const std::string v = dino ? "attention.attention.value" : "self_attn.v_proj";
  const std::string o = dino ? "attention.output.dense" : "self_attn.out_proj";
  const int64_t b = x.size(0), t = x.size(1), c = x.size(2), d = c / heads;
  at::Tensor h = layer_norm(x, P(n1 + ".weight"), P(n1 + ".bias"), eps);
  auto split = [&](const at::Tensor& y) { return y.view({b, t, heads, d}).transpose(1, 2); };
  at::Tensor a = attention_reference(split(lin(h, q)), split(lin(h, k)), split(lin(h, v)), {});
  a = lin(a.transpose(1, 2).reshape({b, t, c}), o);
  if (dino) a = a * P("layer_scale1.lambda1");
  at::Tensor y = x + a;
  at::Tensor m =
      lin(activate(lin(layer_norm(y, P(n2 + ".weight"), P(n2 + ".bias"), eps), "mlp.fc1"), act),
          "mlp.fc2");
  if (dino) m = m * P("layer_scale2.lambda1");
  return y + m;
}

TEST(Blocks, VisionTowersMatchHandWrittenBlocks) {
  for (const char* name : {"tiny-siglip", "tiny-clip", "tiny-dinov2"}) {
    SCOPED_TRACE(name);
    VisionConfig c = vision_preset(name);
    VisionTower tower(c, 1);
    init_module(tower, 0.3, 21, /*layer_scale=*/0.7);
    const auto params = tower.named_parameters();
    const bool dino = c.arch == VisionArch::kDinov2;
    const int side = dino ? 48 : 32;  // DINOv2 at its table size: no interpolation
    at::Tensor px = randn({1, 3, side, side}, 22);
    at::Tensor x0 = tower.embeddings(px);
    EXPECT_EQ(x0.size(1), c.num_patches() + (c.has_cls() ? 1 : 0));
    const std::string pre = dino ? "encoder.layer.0." : "vision_model.encoder.layers.0.";
    expect_close(tower.forward(px),
                 vit_block_reference(x0, params, pre, c.num_heads,
                                     parse_activation(c.hidden_act, ""), c.layer_norm_eps, dino),
                 2e-4);
    if (c.arch == VisionArch::kClip) {
      // CLS first, then patches; pre_layrnorm applied to the sum.
      at::Tensor cls = params["vision_model.embeddings.class_embedding"];
      at::Tensor pos = params["vision_model.embeddings.position_embedding.weight"];
      at::Tensor patches = patch_embed_reference(
          px, params["vision_model.embeddings.patch_embedding.weight"], {}, 8);
      at::Tensor raw = at::cat({cls.view({1, 1, -1}), patches}, 1) + pos.unsqueeze(0);
      expect_close(x0,
                   layer_norm(raw, params["vision_model.pre_layrnorm.weight"],
                              params["vision_model.pre_layrnorm.bias"], c.layer_norm_eps),
                   1e-4);
    }
  }
}

TEST(Blocks, Dinov2InterpolatesItsPositionTable) {
  VisionConfig c = vision_preset("tiny-dinov2");  // table 6x6 (48 px / 8)
  VisionTower tower(c, 0);
  init_module(tower, 0.3, 31);
  at::Tensor small = tower.embeddings(randn({1, 3, 32, 32}, 32));  // 4x4 grid
  EXPECT_EQ(small.sizes(), (at::IntArrayRef{1, 17, 32}));
  EXPECT_TRUE(at::isfinite(small).all().item<bool>());
  // Same-size input uses the table as it is (bicubic at scale 1 would be the identity too).
  at::Tensor px = randn({1, 3, 48, 48}, 33);
  at::Tensor pos = tower.named_parameters()["embeddings.position_embeddings"];
  at::Tensor patches = patch_embed_reference(
      px, tower.named_parameters()["embeddings.patch_embeddings.projection.weight"],
      tower.named_parameters()["embeddings.patch_embeddings.projection.bias"], 8);
  at::Tensor cls = tower.named_parameters()["embeddings.cls_token"];
  expect_close(tower.embeddings(px), at::cat({cls, patches}, 1) + pos, 1e-4);
}

TEST(Blocks, FeatureSelectionKeepsAllSiglipPatches) {
  VlmConfig c = vlm_preset("tiny");
  at::Tensor hidden = randn({1, 16, 8}, 41);
  EXPECT_EQ(select_image_features(hidden, c).size(1), 16);  // SigLIP: every patch
  c.drop_first_patch = true;                                // TinyLLaVA compatibility
  EXPECT_EQ(select_image_features(hidden, c).size(1), 15);
  EXPECT_EQ(c.image_tokens(), 15);
  c.vision = vision_preset("tiny-clip");
  c.drop_first_patch = false;
  at::Tensor with_cls = randn({1, 17, 8}, 42);
  expect_close(select_image_features(with_cls, c), with_cls.narrow(1, 1, 16), 0);  // CLS dropped
}

TEST(Blocks, LinearWithLoraMatchesItsDefinition) {
  Linear lin(6, 4, true);
  init_module(lin, 0.5, 51);
  lin.add_lora(3, 2.0, 0.0, 52, "x");
  {
    at::NoGradGuard g;
    lin.lora_b().copy_(randn({4, 3}, 53));  // B starts at zero; make the adapter visible
  }
  at::Tensor x = randn({2, 5, 6}, 54);
  at::Tensor expected = at::matmul(x, lin.weight().t()) + lin.bias() +
                        2.0 * at::matmul(at::matmul(x, lin.lora_a().t()), lin.lora_b().t());
  expect_close(lin.forward(x), expected, 1e-5);
  EXPECT_EQ(lin.named_parameters().size(), 4u);
  EXPECT_TRUE(lin.named_parameters().contains("lora_A.weight"));
  lin.merge();
  expect_close(lin.forward(x), expected, 1e-5);
  lin.unmerge();
  lin.remove_lora();
  EXPECT_EQ(lin.named_parameters().size(), 2u);
}

}  // namespace
}  // namespace socnav::model
