#include "model/train/train_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <iterator>
#include <set>

#include "common/input_error.h"
#include "common/outside_file.h"
#include "common/yaml_limits.h"

namespace socnav::model::train {
namespace {

// A YAML node with its key path, so every error names FILE:LINE:COL and the key.
struct Node {
  YAML::Node node;
  std::string path;
  const std::string* file;

  [[noreturn]] void fail(const std::string& message) const {
    const YAML::Mark m = node.Mark();
    throw InputError({*file, m.is_null() ? 0 : m.line + 1, m.is_null() ? 0 : m.column + 1},
                     (path.empty() ? std::string() : "key '" + path + "': ") + message);
  }
  void check_keys(const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail("expected a map");
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string known;
        for (const auto& k : allowed) known += (known.empty() ? "" : ", ") + k;
        Node{kv.first, path.empty() ? key : path + "." + key, file}.fail("unknown key (known: " + known + ")");
      }
    }
  }
  bool has(const std::string& key) const { return node.IsMap() && node[key]; }
  Node child(const std::string& key) const {
    return {node[key], path.empty() ? key : path + "." + key, file};
  }
  template <class T>
  T scalar(const char* what) const {
    if (!node.IsScalar()) fail(std::string("expected ") + what);
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      fail(std::string("expected ") + what + ", got '" + node.Scalar() + "'");
    }
  }
};

void read_number(const Node& parent, const char* key, double& out, double lo, double hi) {
  if (!parent.has(key)) return;
  Node n = parent.child(key);
  double v = n.scalar<double>("a number");
  if (!(v >= lo && v <= hi)) n.fail("expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  out = v;
}

template <class Int>
void read_int(const Node& parent, const char* key, Int& out, long long lo, long long hi) {
  if (!parent.has(key)) return;
  Node n = parent.child(key);
  long long v = n.scalar<long long>("an integer");
  if (v < lo || v > hi) n.fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  out = static_cast<Int>(v);
}

void read_string(const Node& parent, const char* key, std::string& out,
                 const std::vector<std::string>& choices = {}) {
  if (!parent.has(key)) return;
  Node n = parent.child(key);
  std::string v = n.scalar<std::string>("a string");
  if (!choices.empty()) {
    bool ok = false;
    std::string known;
    for (const auto& c : choices) ok = ok || c == v, known += (known.empty() ? "" : ", ") + c;
    if (!ok) n.fail("expected one of " + known + ", got '" + v + "'");
  }
  out = v;
}

void read_bool(const Node& parent, const char* key, bool& out) {
  if (parent.has(key)) out = parent.child(key).scalar<bool>("true or false");
}

// The optimiser keys of a stage block (read from `n` itself).
void read_optim_fields(const Node& n, OptimConfig& o) {
  read_int(n, "epochs", o.epochs, 0, 100000);
  read_number(n, "lr", o.lr, 0, 10);
  read_number(n, "warmup", o.warmup_ratio, 0, 1);
  read_number(n, "weight_decay", o.weight_decay, 0, 10);
  read_int(n, "batch", o.batch_size, 1, 4096);
  read_number(n, "grad_clip", o.grad_clip, 0, 1e6);
  read_int(n, "max_steps", o.max_steps, 0, 1LL << 40);
}

void read_optim(const Node& parent, const char* key, OptimConfig& o) {
  if (!parent.has(key)) return;
  Node n = parent.child(key);
  n.check_keys({"epochs", "lr", "warmup", "weight_decay", "batch", "grad_clip", "max_steps"});
  read_optim_fields(n, o);
}

void read_lora(const Node& parent, LoraSettings& l) {
  if (!parent.has("lora")) return;
  Node n = parent.child("lora");
  n.check_keys({"r", "alpha", "dropout", "targets"});
  read_int(n, "r", l.r, 1, 4096);
  read_number(n, "alpha", l.alpha, 0, 1e6);
  read_number(n, "dropout", l.dropout, 0, 0.99);
  if (n.has("targets")) {
    Node t = n.child("targets");
    if (!t.node.IsSequence() || t.node.size() == 0) t.fail("expected a list of layer names");
    l.targets.clear();
    for (size_t i = 0; i < t.node.size(); ++i)
      l.targets.push_back(Node{t.node[i], t.path + "[" + std::to_string(i) + "]", t.file}.scalar<std::string>("a layer name"));
  }
}

}  // namespace

// A training config is a page of YAML; anything near this is not one.
constexpr std::uintmax_t kMaxTrainConfigBytes = 1 << 20;

TrainConfig parse_train_config(const std::string& yaml, const std::string& name) {
  YAML::Node doc;
  try {
    check_yaml_limits(yaml, name);  // UTF-8, depth and aliases bounded before any tree is built
    doc = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {  // parse errors
    throw InputError(yaml_location(name, e.mark), "malformed YAML: " + e.msg);
  }
  const Node root{doc, "", &name};
  if (!doc.IsMap()) throw InputError({name, 1, 1}, "expected a training config (a YAML map)");
  root.check_keys({"format", "data", "out", "seed", "threads", "checkpoint_every", "save_dtype",
                   "task_prompt", "model", "tokenizer", "foundation", "sft", "dpo"});
  TrainConfig c;
  c.source = name;
  std::string format;
  read_string(root, "format", format);
  if (format != "socnav/train@1") {
    if (!root.has("format")) throw InputError({name, 1, 1}, "key 'format': missing (expected socnav/train@1)");
    root.child("format").fail("expected socnav/train@1");
  }
  if (!root.has("data")) throw InputError({name, 1, 1}, "key 'data': missing (the dataset folder)");
  if (!root.has("out")) throw InputError({name, 1, 1}, "key 'out': missing (the work folder)");
  read_string(root, "data", c.data);
  read_string(root, "out", c.out);
  read_int(root, "seed", c.seed, 0, (1LL << 53));
  read_int(root, "threads", c.threads, 1, 256);
  read_int(root, "checkpoint_every", c.checkpoint_every, 1, 1 << 30);
  read_string(root, "save_dtype", c.save_dtype, {"f32", "f16", "bf16"});
  read_bool(root, "task_prompt", c.task_prompt);

  if (root.has("model")) {
    Node m = root.child("model");
    m.check_keys({"image_size", "patch_size", "vision", "lm", "max_positions", "partial_rotary_factor",
                  "projector", "vision_feature_layer", "observation"});
    ModelSizes& s = c.model;
    read_int(m, "image_size", s.image_size, 8, 1024);
    read_int(m, "patch_size", s.patch_size, 1, 256);
    read_int(m, "max_positions", s.max_positions, 16, 1 << 16);
    read_number(m, "partial_rotary_factor", s.partial_rotary_factor, 0.01, 1);
    read_string(m, "projector", s.projector, {"mlp2x_gelu", "mlp3x_gelu", "linear"});
    read_int(m, "vision_feature_layer", s.vision_feature_layer, -64, 64);
    if (m.has("observation")) {
      Node o = m.child("observation");
      if (!o.node.IsSequence()) o.fail("expected a list of observation kinds (route, speed, people)");
      for (size_t i = 0; i < o.node.size(); ++i) {
        const Node k{o.node[i], o.path + "[" + std::to_string(i) + "]", o.file};
        // The kinds agents/planning/route_words.h writes (model/ may not depend on agents;
        // tests/train checks the two lists agree).
        const std::string kind = k.scalar<std::string>("an observation kind");
        if (std::find(std::begin(kTrainObservationKinds), std::end(kTrainObservationKinds), kind) ==
            std::end(kTrainObservationKinds))
          k.fail("expected route, speed or people, got '" + kind + "'");
        for (const auto& seen : s.observation)
          if (seen == kind) k.fail("'" + kind + "' is listed twice");
        s.observation.push_back(kind);
      }
      const YAML::Mark mark = o.node.Mark();
      s.observation_where = {name, mark.is_null() ? 0 : mark.line + 1, mark.is_null() ? 0 : mark.column + 1};
    }
    for (const char* part : {"vision", "lm"}) {
      if (!m.has(part)) continue;
      Node p = m.child(part);
      p.check_keys({"hidden", "layers", "heads", "intermediate", "arch"});
      const bool v = std::string(part) == "vision";
      if (v) read_string(p, "arch", s.vision_arch, {"siglip", "clip", "dinov2"});
      else read_string(p, "arch", s.lm_arch, {"phi", "llama", "stablelm"});
      read_int(p, "hidden", v ? s.vision_hidden : s.lm_hidden, 8, 8192);
      read_int(p, "layers", v ? s.vision_layers : s.lm_layers, 1, 128);
      read_int(p, "heads", v ? s.vision_heads : s.lm_heads, 1, 128);
      read_int(p, "intermediate", v ? s.vision_intermediate : s.lm_intermediate, 8, 65536);
    }
    if (s.image_size % s.patch_size != 0) m.child("patch_size").fail("image_size must be a multiple of patch_size");
    if (s.vision_hidden % s.vision_heads != 0 || s.lm_hidden % s.lm_heads != 0)
      m.fail("hidden must be a multiple of heads");
  }
  if (root.has("tokenizer")) {
    Node t = root.child("tokenizer");
    t.check_keys({"vocab_size", "min_frequency"});
    read_int(t, "vocab_size", c.tokenizer.vocab_size, 260, 1 << 20);
    read_int(t, "min_frequency", c.tokenizer.min_frequency, 1, 1 << 30);
  }
  if (root.has("foundation")) {
    Node f = root.child("foundation");
    f.check_keys({"vision", "lm", "embed_dim", "text_hidden", "text_layers", "text_heads", "caption_tokens",
                  "objective", "mirror"});
    read_bool(f, "mirror", c.foundation.mirror);
    read_string(f, "objective", c.foundation.objective, {"siglip", "facts"});
    read_optim(f, "vision", c.foundation.vision);
    read_optim(f, "lm", c.foundation.lm);
    read_int(f, "embed_dim", c.foundation.embed_dim, 4, 8192);
    read_int(f, "text_hidden", c.foundation.text_hidden, 8, 8192);
    read_int(f, "text_layers", c.foundation.text_layers, 1, 64);
    read_int(f, "text_heads", c.foundation.text_heads, 1, 64);
    read_int(f, "caption_tokens", c.foundation.caption_tokens, 4, 4096);
  }
  if (root.has("sft")) {
    Node s = root.child("sft");
    s.check_keys({"variant", "epochs", "lr", "warmup", "weight_decay", "batch", "grad_clip",
                  "max_steps", "lora", "single_turn", "action_weight", "rare_action_power", "warm_start"});
    read_number(s, "action_weight", c.sft.action_weight, 0.01, 1000);
    read_number(s, "rare_action_power", c.sft.rare_action_power, 0, 4);
    read_string(s, "variant", c.sft.variant, {"projector", "projector+lora", "projector+lora+vision", "full"});
    read_string(s, "single_turn", c.sft.single_turn, {"none", "action", "all"});
    read_string(s, "warm_start", c.sft.warm_start);
    if (!c.sft.warm_start.empty() && c.sft.variant != "full")
      s.child("warm_start").fail("starts from a full SFT run: set 'sft.variant' to full");
    if (c.sft.rare_action_power > 0 && c.sft.single_turn == "none")
      s.child("rare_action_power").fail("repeats the single-turn action examples: set 'sft.single_turn' to action or all");
    read_optim_fields(s, c.sft.optim);  // the optimiser keys sit directly in the stage block
    read_lora(s, c.sft.lora);
  }
  if (root.has("dpo")) {
    Node d = root.child("dpo");
    d.check_keys({"init", "loss", "beta", "epochs", "lr", "warmup", "weight_decay", "batch",
                  "grad_clip", "max_steps", "lora"});
    read_string(d, "init", c.dpo.init);
    read_string(d, "loss", c.dpo.loss, {"paper", "standard"});
    read_number(d, "beta", c.dpo.beta, 0, 1000);
    read_optim_fields(d, c.dpo.optim);
    read_lora(d, c.dpo.lora);
  }
  return c;
}

TrainConfig load_train_config(const std::string& path) {
  // The one reader for outside files: a FIFO, device or folder is one error, not a hang.
  return parse_train_config(read_outside_file(path, kMaxTrainConfigBytes), path);
}

}  // namespace socnav::model::train
