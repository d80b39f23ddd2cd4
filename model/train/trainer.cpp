// The stages of the E-SocialNav trainer (see trainer.h). One generic loop (seeded shuffles,
// warm-up + cosine schedule, AdamW, gradient clipping, loss CSV, resumable state) serves every
// stage; each stage only says which parameters train and how a batch becomes a loss.
#include "model/train/trainer.h"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "model/chat_template.h"
#include "model/config.h"
#include "model/image_preprocess.h"
#include "model/language_model.h"
#include "model/layers.h"
#include "model/runtime.h"
#include "model/safetensors.h"
#include "model/tokenizer.h"
#include "model/tokenizer_trainer.h"
#include "model/train/examples.h"
#include "model/train/png_image.h"
#include "model/vision.h"
#include "model/vlm.h"
#include "common/input_error.h"
#include "common/rng.h"

namespace socnav::model::train {
namespace {

namespace fs = std::filesystem;
using torch::Tensor;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void say(const RunOptions& o, const std::string& line) {
  if (o.log) o.log(line);
  else std::fprintf(stderr, "%s\n", line.c_str());
}

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, a);
  return buf;
}

void write_text(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    if (!out.flush()) throw std::runtime_error("write failed: " + tmp.string());
  }
  fs::rename(tmp, path);
}

at::ScalarType save_dtype(const TrainConfig& c) {
  if (c.save_dtype == "f32") return at::kFloat;
  if (c.save_dtype == "bf16") return at::kBFloat16;
  return at::kHalf;
}

fs::path data_file(const TrainConfig& c, const char* name) {
  fs::path p = fs::path(c.data) / name;
  if (!fs::exists(p))
    throw InputError({c.source, 0, 0}, "key 'data': " + p.string() + " does not exist (export a dataset "
                                       "with `socnav dataset` first)");
  return p;
}

// ---- tokenizer and model configuration ------------------------------------------------------

std::unique_ptr<Tokenizer> load_our_tokenizer(const TrainConfig& c) {
  const fs::path p = fs::path(c.out) / "tokenizer" / "tokenizer.json";
  if (!fs::exists(p)) throw std::invalid_argument("no tokenizer at " + p.string() + ": run `socnav train tokenizer` first");
  return load_tokenizer(p.string());
}

LmConfig lm_config(const ModelSizes& s, const Tokenizer& tok, int hidden, int layers, int heads, int intermediate) {
  LmConfig lm = lm_preset("tiny-" + s.lm_arch);  // the family's layer types; sizes below
  lm.vocab_size = static_cast<int>(tok.vocab_size());
  lm.hidden_size = hidden;
  lm.num_layers = layers;
  lm.num_heads = lm.num_kv_heads = heads;
  lm.head_dim = hidden / heads;
  lm.intermediate_size = intermediate;
  lm.max_position_embeddings = s.max_positions;
  if (lm.arch == LmArch::kPhi) lm.partial_rotary_factor = s.partial_rotary_factor;  // others: their own
  lm.bos_token_id = lm.eos_token_id = lm.pad_token_id = tok.eos_id;
  return lm;
}

VlmConfig vlm_config(const TrainConfig& c, const Tokenizer& tok) {
  const ModelSizes& s = c.model;
  VlmConfig v;
  v.vision = vision_preset("tiny-" + s.vision_arch);  // the family's layer types; sizes below
  v.vision.hidden_size = s.vision_hidden;
  v.vision.num_layers = s.vision_layers;
  v.vision.num_heads = s.vision_heads;
  v.vision.intermediate_size = s.vision_intermediate;
  v.vision.image_size = s.image_size;
  v.vision.patch_size = s.patch_size;
  v.lm = lm_config(s, tok, s.lm_hidden, s.lm_layers, s.lm_heads, s.lm_intermediate);
  v.processor = default_processor(v.vision);
  if (v.vision.arch == VisionArch::kDinov2) {
    // DINOv2's processor crops 224 px whatever the tower; ours is trained at image_size, with
    // the processor's 256 / 224 resize-then-crop ratio kept.
    v.processor.shortest_edge = static_cast<int>(std::lround(s.image_size * 256.0 / 224.0));
    v.processor.crop_height = v.processor.crop_width = s.image_size;
  }
  v.projector = parse_projector_type(s.projector, v.vision.hidden_size, v.lm.hidden_size, c.source);
  v.vision_feature_layer = s.vision_feature_layer;
  v.model_max_length = s.max_positions;
  v.chat_template = "phi";
  v.prompt_observation = s.observation;
  v.validate(c.source);
  return v;
}

// ---- dataset manifest ----------------------------------------------------------------------------

Json read_json_file(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw InputError({p.string(), 0, 0}, "cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(json_error_location(p.string(), text, e.byte), e.what());
  }
}

std::string join_words(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ",") + w;
  return out;
}

// The observation the config names must be exactly what the dataset's prompts carry: a model
// trained on prompts with route words must be asked with them, and one without never is.
void check_observation(const TrainConfig& c) {
  std::vector<std::string> have;
  const fs::path manifest = fs::path(c.data) / "dataset.json";
  if (fs::exists(manifest)) {
    const Json m = read_json_file(manifest);
    if (m.contains("observation")) {
      if (!m["observation"].is_array()) throw InputError({manifest.string(), 0, 0}, "'observation': expected a list");
      for (const auto& k : m["observation"]) {
        if (!k.is_string()) throw InputError({manifest.string(), 0, 0}, "'observation': expected strings");
        have.push_back(k.get<std::string>());
      }
    }
  }
  if (have == c.model.observation) return;
  const SourceLocation where = c.model.observation.empty() ? SourceLocation{c.source, 0, 0}
                                                           : c.model.observation_where;
  for (const auto& kind : c.model.observation)
    if (std::find(have.begin(), have.end(), kind) == have.end())
      throw InputError(where, "key 'model.observation': the dataset " + c.data + " has no '" + kind +
                                  "' observation (export it with `socnav dataset ... --observation " +
                                  join_words(c.model.observation) + "`)");
  throw InputError(where, "key 'model.observation': the dataset " + c.data + "'s prompts carry [" +
                              join_words(have) + "]; list exactly those");
}

// ---- optimiser --------------------------------------------------------------------------------

// AdamW (Loshchilov & Hutter) with its moments kept as plain tensors, so the resumable state is
// a safetensors file like the weights.
struct AdamW {
  std::vector<std::pair<std::string, Tensor>> params;
  std::vector<Tensor> m, v;
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8, weight_decay = 0;
  long step = 0;

  void init() {
    m.clear();
    v.clear();
    for (auto& [name, p] : params) {
      m.push_back(torch::zeros_like(p, torch::MemoryFormat::Contiguous));
      v.push_back(torch::zeros_like(p, torch::MemoryFormat::Contiguous));
    }
  }
  void update(double lr) {
    torch::NoGradGuard guard;
    ++step;
    const double c1 = 1 - std::pow(beta1, static_cast<double>(step));
    const double c2 = 1 - std::pow(beta2, static_cast<double>(step));
    for (size_t i = 0; i < params.size(); ++i) {
      Tensor& p = params[i].second;
      if (!p.grad().defined()) continue;
      const Tensor g = p.grad();
      if (weight_decay > 0) p.mul_(1 - lr * weight_decay);
      m[i].mul_(beta1).add_(g, 1 - beta1);
      v[i].mul_(beta2).addcmul_(g, g, 1 - beta2);
      p.addcdiv_(m[i] / c1, (v[i] / c2).sqrt_().add_(eps), -lr);
    }
  }
  void zero_grad() {
    for (auto& [name, p] : params)
      if (p.grad().defined()) p.mutable_grad().zero_();
  }
};

// Linear warm-up over the first warmup_ratio of the steps, then cosine decay to zero (the
// schedule of TinyLLaVA's Hugging Face trainer).
double learning_rate(long step, long total, const OptimConfig& o) {
  const long warm = static_cast<long>(std::ceil(o.warmup_ratio * static_cast<double>(total)));
  if (step < warm) return o.lr * static_cast<double>(step + 1) / static_cast<double>(warm);
  const double progress = total > warm ? static_cast<double>(step - warm) / static_cast<double>(total - warm) : 1.0;
  return o.lr * 0.5 * (1 + std::cos(M_PI * progress));
}

std::vector<std::pair<std::string, Tensor>> trainable(torch::nn::Module& module) {
  std::vector<std::pair<std::string, Tensor>> out;
  for (const auto& item : module.named_parameters(true))
    if (item.value().requires_grad()) out.emplace_back(item.key(), item.value());
  return out;
}

void copy_weights(torch::nn::Module& module, const std::string& path, const std::string& prefix = "") {
  auto file = SafetensorsFile::open(path);
  torch::NoGradGuard guard;
  for (auto& item : module.named_parameters(true)) {
    const std::string name = prefix + item.key();
    if (!file->has(name)) throw InputError({path, 0, 0}, "tensor " + name + ": missing");
    Tensor t = file->tensor(name);
    if (t.sizes() != item.value().sizes())
      throw InputError({path, 0, 0}, "tensor " + name + ": expected shape " +
                                         shape_string(item.value().sizes().vec()) + ", got " +
                                         shape_string(t.sizes().vec()));
    item.value().copy_(t.to(at::kFloat));
  }
}

void save_module(torch::nn::Module& module, const std::string& path) {
  std::vector<std::pair<std::string, Tensor>> tensors;
  for (const auto& item : module.named_parameters(true))
    tensors.emplace_back(item.key(), item.value().detach().contiguous());
  save_safetensors(path, tensors);
}

// ---- the generic loop -----------------------------------------------------------------------

struct StepStats {
  double loss = 0;
  std::map<std::string, double> extra;  // more CSV columns (e.g. DPO reward accuracy)
};

struct Loop {
  std::string name;            // stage name, used for seeds and messages
  fs::path dir;                // state/ and loss.csv go here
  OptimConfig optim;
  long examples = 0;
  std::uint64_t seed = 0;
  int checkpoint_every = 200;
  std::vector<std::string> extra_columns;
  std::function<StepStats(const std::vector<long>& batch)> step;
  long epoch = 0;  // of the step being run (set by run_loop; per-epoch augmentation reads it)
};

struct LoopResult {
  long steps = 0;
  double last_epoch_loss = 0;
  bool complete = true;
};

std::vector<long> epoch_order(long n, std::uint64_t seed, const std::string& name, long epoch) {
  std::vector<long> order(static_cast<size_t>(n));
  for (long i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  Rng rng(derive_seed(seed, name + "/epoch/" + std::to_string(epoch)));
  for (long i = n - 1; i > 0; --i) std::swap(order[static_cast<size_t>(i)], order[rng.below(static_cast<std::uint64_t>(i + 1))]);
  return order;
}

void save_state(const Loop& loop, const AdamW& opt) {
  std::vector<std::pair<std::string, Tensor>> tensors;
  for (size_t i = 0; i < opt.params.size(); ++i) {
    tensors.emplace_back("param." + opt.params[i].first, opt.params[i].second.detach().contiguous());
    tensors.emplace_back("adam_m." + opt.params[i].first, opt.m[i]);
    tensors.emplace_back("adam_v." + opt.params[i].first, opt.v[i]);
  }
  fs::create_directories(loop.dir / "state");
  save_safetensors((loop.dir / "state" / "state.safetensors").string(), tensors,
                   {{"step", std::to_string(opt.step)}, {"stage", loop.name}});
}

// Returns the step the saved state reached (0 when there is none).
long load_state(const Loop& loop, AdamW& opt) {
  const fs::path p = loop.dir / "state" / "state.safetensors";
  if (!fs::exists(p)) return 0;
  auto file = SafetensorsFile::open(p.string());
  torch::NoGradGuard guard;
  for (size_t i = 0; i < opt.params.size(); ++i) {
    const std::string& n = opt.params[i].first;
    for (const char* kind : {"param.", "adam_m.", "adam_v."})
      if (!file->has(kind + n))
        throw InputError({p.string(), 0, 0}, "tensor " + std::string(kind) + n +
                                                 ": missing (the state belongs to another configuration; rerun with --restart)");
    opt.params[i].second.copy_(file->tensor("param." + n));
    opt.m[i].copy_(file->tensor("adam_m." + n));
    opt.v[i].copy_(file->tensor("adam_v." + n));
  }
  opt.step = std::stol(file->metadata().at("step"));
  return opt.step;
}

// Rewrites loss.csv keeping the header and the rows up to `step` (a resumed run continues it).
void trim_csv(const fs::path& csv, long step) {
  if (!fs::exists(csv)) return;
  std::ifstream in(csv);
  std::string line, kept;
  bool header = true;
  while (std::getline(in, line)) {
    if (header || std::stol(line.substr(0, line.find(','))) <= step) kept += line + "\n";
    header = false;
  }
  in.close();
  write_text(csv, kept);
}

// Sum and count of the losses loss.csv logged for `epoch` (columns step,epoch,loss,...).
void logged_epoch_loss(const fs::path& csv, long epoch, double* sum, long* count) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const size_t a = line.find(','), b = a == std::string::npos ? a : line.find(',', a + 1);
    if (b == std::string::npos) continue;
    const long e = std::strtol(line.c_str() + a + 1, nullptr, 10);
    if (e != epoch) continue;
    *sum += std::strtod(line.c_str() + b + 1, nullptr);
    ++*count;
  }
}

LoopResult run_loop(Loop& loop, AdamW& opt, const RunOptions& options, bool restart) {
  const long batch = loop.optim.batch_size;
  const long per_epoch = (loop.examples + batch - 1) / batch;
  long total = per_epoch * loop.optim.epochs;
  const long cap = options.max_steps > 0 ? options.max_steps : loop.optim.max_steps;
  if (cap > 0) total = std::min(total, cap);
  opt.weight_decay = loop.optim.weight_decay;
  opt.init();
  fs::create_directories(loop.dir);
  const fs::path csv = loop.dir / "loss.csv";
  long start = 0;
  if (restart) {
    fs::remove_all(loop.dir / "state");
    fs::remove(csv);
  } else {
    start = load_state(loop, opt);
    if (start > 0) say(options, loop.name + ": resuming at step " + std::to_string(start) + "/" + std::to_string(total));
    trim_csv(csv, start);
  }
  if (!fs::exists(csv)) {
    std::string header = "step,epoch,loss,lr,elapsed_s";
    for (const auto& c : loop.extra_columns) header += "," + c;
    write_text(csv, header + "\n");
  }
  std::ofstream rows(csv, std::ios::app);
  const auto t0 = Clock::now();
  double epoch_loss = 0;
  long epoch_steps = 0;
  // Resumed inside (or at the end of) an epoch: its logged steps count toward its mean loss, so
  // a stage resumed after its last step still reports one.
  if (start > 0) logged_epoch_loss(csv, (start - 1) / per_epoch, &epoch_loss, &epoch_steps);
  LoopResult result;
  for (long s = start; s < total; ++s) {
    if (options.stop_after > 0 && s - start >= options.stop_after) {
      save_state(loop, opt);
      result.steps = s;
      result.complete = false;
      say(options, loop.name + ": stopped at step " + std::to_string(s) + "/" + std::to_string(total) + " (rerun to resume)");
      return result;
    }
    const long epoch = s / per_epoch, in_epoch = s % per_epoch;
    loop.epoch = epoch;
    if (in_epoch == 0) epoch_loss = 0, epoch_steps = 0;
    const std::vector<long> order = epoch_order(loop.examples, loop.seed, loop.name, epoch);
    std::vector<long> idx(order.begin() + in_epoch * batch,
                          order.begin() + std::min(loop.examples, (in_epoch + 1) * batch));
    torch::manual_seed(derive_seed(loop.seed, loop.name + "/step/" + std::to_string(s)));  // dropout
    const double lr = learning_rate(s, total, loop.optim);
    StepStats st = loop.step(idx);
    if (loop.optim.grad_clip > 0) {
      std::vector<Tensor> ps;
      for (auto& [n, p] : opt.params) ps.push_back(p);
      torch::nn::utils::clip_grad_norm_(ps, loop.optim.grad_clip);
    }
    opt.update(lr);
    opt.zero_grad();
    epoch_loss += st.loss;
    ++epoch_steps;
    const double elapsed = seconds_since(t0);
    rows << (s + 1) << "," << epoch << "," << fmt("%.6f", st.loss) << "," << fmt("%.4g", lr) << ","
         << fmt("%.2f", elapsed);
    for (const auto& c : loop.extra_columns) rows << "," << fmt("%.6f", st.extra[c]);
    rows << "\n" << std::flush;
    const bool epoch_end = in_epoch + 1 == per_epoch || s + 1 == total;
    if ((s + 1) % loop.checkpoint_every == 0 || epoch_end) save_state(loop, opt);
    const long done = s + 1 - start;
    if (done == 1 || (s + 1) % 25 == 0 || s + 1 == total) {
      const double per_step = elapsed / static_cast<double>(done);
      say(options, loop.name + ": step " + std::to_string(s + 1) + "/" + std::to_string(total) + " epoch " +
                       std::to_string(epoch + 1) + " loss " + fmt("%.4f", st.loss) + " lr " + fmt("%.3g", lr) +
                       "  " + fmt("%.2f", per_step) + " s/step, ETA " +
                       fmt("%.0f", per_step * static_cast<double>(total - s - 1)) + " s");
    }
  }
  result.steps = total;
  result.last_epoch_loss = epoch_steps > 0 ? epoch_loss / static_cast<double>(epoch_steps) : NAN;
  return result;
}

bool stage_done(const fs::path& dir, bool restart) { return !restart && fs::exists(dir / "done.json"); }

void mark_done(const fs::path& dir, const StageResult& r, const Json& settings) {
  Json j = {{"stage", r.stage}, {"steps", r.steps}, {"seconds", r.seconds},
            {"final_loss", r.final_loss}, {"settings", settings}};
  write_text(dir / "done.json", j.dump(2) + "\n");
}

StageResult skipped(const std::string& stage, const fs::path& dir, const RunOptions& o) {
  say(o, stage + ": already complete in " + dir.string() + " (use --restart to train again)");
  StageResult r;
  r.stage = stage;
  r.output = dir.string();
  r.skipped = true;
  std::ifstream in(dir / "done.json");
  if (in) {
    auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object()) {
      r.steps = j.value("steps", 0L);
      // A stage resumed after its last logged epoch has no final loss: null in done.json.
      const auto loss = j.find("final_loss");
      r.final_loss = loss != j.end() && loss->is_number() ? loss->get<double>()
                                                          : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return r;
}

StageResult interrupted(const std::string& stage, const fs::path& dir, const LoopResult& lr) {
  StageResult r;
  r.stage = stage;
  r.output = dir.string();
  r.steps = lr.steps;
  r.complete = false;
  return r;
}

Json optim_json(const OptimConfig& o) {
  return {{"epochs", o.epochs}, {"lr", o.lr}, {"warmup", o.warmup_ratio}, {"weight_decay", o.weight_decay},
          {"batch", o.batch_size}, {"grad_clip", o.grad_clip}, {"max_steps", o.max_steps}};
}

// ---- images -------------------------------------------------------------------------------------

// Pixel values of every frame a stage uses, preprocessed once (3, H, W) float.
class PixelCache {
 public:
  PixelCache(const TrainConfig& c, const ImageProcessorConfig& processor) : data_(c.data), proc_(processor) {}
  const Tensor& get(const std::string& image) {
    auto it = cache_.find(image);
    if (it != cache_.end()) return it->second;
    const fs::path p = fs::path(data_) / image;
    Image im = read_png(p.string());
    std::vector<float> v = preprocess_image(im, proc_);
    Tensor t = torch::from_blob(v.data(), {3, proc_.out_height(), proc_.out_width()}, torch::kFloat).clone();
    return cache_.emplace(image, std::move(t)).first->second;
  }
  Tensor batch(const std::vector<std::string>& images) {
    std::vector<Tensor> rows;
    for (const auto& i : images) rows.push_back(get(i));
    return torch::stack(rows);
  }

 private:
  std::string data_;
  ImageProcessorConfig proc_;
  std::map<std::string, Tensor> cache_;
};

// Right-padded (B, T) ids / labels / mask from encoded rows.
struct PaddedBatch {
  Tensor ids, labels, mask;
  Tensor weights;  // (B, T) float when every row has weights, else undefined
};
PaddedBatch pad_rows(const std::vector<const EncodedText*>& rows, int pad_id) {
  size_t longest = 0;
  for (const auto* r : rows) longest = std::max(longest, r->ids.size());
  const int64_t b = static_cast<int64_t>(rows.size()), t = static_cast<int64_t>(longest);
  PaddedBatch out{torch::full({b, t}, pad_id, torch::kLong), torch::full({b, t}, -100, torch::kLong),
                  torch::zeros({b, t}, torch::kLong), Tensor()};
  auto ids = out.ids.accessor<int64_t, 2>(), labels = out.labels.accessor<int64_t, 2>(), mask = out.mask.accessor<int64_t, 2>();
  for (int64_t r = 0; r < b; ++r)
    for (size_t i = 0; i < rows[r]->ids.size(); ++i) {
      ids[r][i] = rows[r]->ids[i];
      labels[r][i] = rows[r]->labels[i];
      mask[r][i] = 1;
    }
  bool weighted = true;
  for (const auto* r : rows) weighted = weighted && r->weights.size() == r->ids.size();
  if (weighted) {
    out.weights = torch::zeros({b, t}, torch::kFloat);
    auto w = out.weights.accessor<float, 2>();
    for (int64_t r = 0; r < b; ++r)
      for (size_t i = 0; i < rows[r]->weights.size(); ++i) w[r][i] = rows[r]->weights[i];
  }
  return out;
}

// ---- stage 0: SigLIP image-text pre-training ---------------------------------------------------

struct SiglipModel : torch::nn::Module {
  SiglipModel(const VisionConfig& v, const LmConfig& text, int embed_dim) {
    vision = register_module("vision", std::make_shared<VisionTower>(v, v.num_layers));
    text_tower = register_module("text", std::make_shared<LanguageModel>(text));
    image_proj = register_module("image_proj", torch::nn::Linear(v.hidden_size, embed_dim));
    text_proj = register_module("text_proj", torch::nn::Linear(text.hidden_size, embed_dim));
    // SigLIP's initialisation: t' = log 10, b = -10.
    logit_scale = register_parameter("logit_scale", torch::full({1}, std::log(10.0)));
    logit_bias = register_parameter("logit_bias", torch::full({1}, -10.0));
  }
  std::shared_ptr<VisionTower> vision;
  std::shared_ptr<LanguageModel> text_tower;
  torch::nn::Linear image_proj{nullptr}, text_proj{nullptr};
  Tensor logit_scale, logit_bias;
};

// ---- stage 0, objective "facts": supervised heads on the features the VLM reads ---------------

// A frame's targets from samples.jsonl: the annotator's yes/no facts and the teacher's action.
struct FrameTargets {
  std::vector<float> facts;
  std::string action;
};

std::map<std::string, FrameTargets> read_frame_targets(const TrainConfig& c, std::vector<std::string>& fact_names) {
  const fs::path manifest = data_file(c, "dataset.json");
  const Json m = read_json_file(manifest);
  if (!m.contains("fact_names") || !m["fact_names"].is_array() || m["fact_names"].empty())
    throw InputError({c.source, 0, 0}, "key 'foundation.objective': facts needs a dataset with per-frame "
                                       "facts (" + manifest.string() + " has no 'fact_names'; re-export it)");
  for (const auto& n : m["fact_names"]) fact_names.push_back(n.get<std::string>());
  const fs::path samples = data_file(c, "samples.jsonl");
  std::ifstream in(samples);
  std::map<std::string, FrameTargets> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    Json j = Json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("id") || !j.contains("facts") ||
        !j["facts"].is_array() || j["facts"].size() != fact_names.size() || !j.contains("action"))
      throw InputError({samples.string(), line_no, 1}, "expected {id, action, facts: [" +
                                                          std::to_string(fact_names.size()) + " x 0/1]}");
    FrameTargets t;
    for (const auto& v : j["facts"]) {
      if (!v.is_number()) throw InputError({samples.string(), line_no, 1}, "'facts': expected numbers");
      t.facts.push_back(v.get<float>());
    }
    t.action = j["action"].get<std::string>();
    out[j["id"].get<std::string>()] = std::move(t);
  }
  return out;
}

// The left-right mirror of a name ("person_left_close" <-> "person_right_close", "turn left"
// <-> "turn right"): a frame flipped left to right shows the mirrored facts and action.
std::string mirror_words(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    if (text.compare(i, 4, "left") == 0) out += "right", i += 4;
    else if (text.compare(i, 5, "right") == 0) out += "left", i += 5;
    else out += text[i++];
  }
  return out;
}

struct FactsHeads : torch::nn::Module {
  FactsHeads(int hidden, int facts, int actions) {
    fact_head = register_module("fact_head", torch::nn::Linear(hidden, facts));
    action_head = register_module("action_head", torch::nn::Linear(hidden, actions));
  }
  torch::nn::Linear fact_head{nullptr}, action_head{nullptr};
};

// Trains `tower` (built with the layers the VLM runs) so that its selected features, averaged over
// patches, tell each fact (binary cross-entropy) and the teacher's action (cross-entropy). With
// `mirror`, every other epoch sees each frame flipped left to right with mirrored targets.
LoopResult train_vision_facts(const TrainConfig& c, const VlmConfig& vc, VisionTower& tower,
                              const std::vector<DialogSample>& dialogs, PixelCache& pixels,
                              const fs::path& dir, const RunOptions& o) {
  std::vector<std::string> fact_names;
  const std::map<std::string, FrameTargets> targets = read_frame_targets(c, fact_names);
  std::map<std::string, long> action_index;
  for (const auto& d : dialogs) {
    auto it = targets.find(d.id);
    if (it == targets.end())
      throw InputError({(fs::path(c.data) / "samples.jsonl").string(), 0, 0}, "no sample '" + d.id + "'");
    action_index.emplace(it->second.action, 0);
  }
  long next = 0;
  for (auto& [a, i] : action_index) i = next++;
  std::vector<long> fact_mirror(fact_names.size());
  for (size_t k = 0; k < fact_names.size(); ++k) {
    auto m = std::find(fact_names.begin(), fact_names.end(), mirror_words(fact_names[k]));
    fact_mirror[k] = m == fact_names.end() ? static_cast<long>(k) : m - fact_names.begin();
  }
  torch::manual_seed(derive_seed(c.seed, "foundation/facts/init"));
  auto heads = std::make_shared<FactsHeads>(vc.vision.hidden_size, static_cast<int>(fact_names.size()),
                                            static_cast<int>(action_index.size()));
  AdamW opt;
  opt.params = trainable(tower);
  for (auto& p : trainable(*heads)) opt.params.emplace_back("heads." + p.first, p.second);
  const long n = static_cast<long>(dialogs.size());
  Loop loop;
  loop.name = "foundation-vision-facts";
  loop.dir = dir / "vision";
  loop.optim = c.foundation.vision;
  loop.examples = n;
  loop.seed = c.seed;
  loop.checkpoint_every = c.checkpoint_every;
  loop.extra_columns = {"fact_accuracy", "action_accuracy"};
  loop.step = [&](const std::vector<long>& idx) {
    const bool mirrored = c.foundation.mirror && loop.epoch % 2 == 1;
    std::vector<std::string> images;
    std::vector<float> fact_rows;
    std::vector<int64_t> actions;
    for (long i : idx) {
      const FrameTargets& t = targets.at(dialogs[i].id);
      images.push_back(dialogs[i].image);
      for (size_t k = 0; k < t.facts.size(); ++k)
        fact_rows.push_back(t.facts[static_cast<size_t>(mirrored ? fact_mirror[k] : static_cast<long>(k))]);
      auto a = action_index.find(mirrored ? mirror_words(t.action) : t.action);
      actions.push_back(a == action_index.end() ? -100 : a->second);  // no mirrored class: facts only
    }
    Tensor px = pixels.batch(images);
    if (mirrored) px = px.flip({3});
    Tensor features = select_image_features(tower.forward(px), vc).mean(1);  // (B, hidden)
    const int64_t b = static_cast<int64_t>(idx.size());
    Tensor fact_target = torch::from_blob(fact_rows.data(), {b, static_cast<int64_t>(fact_names.size())}, torch::kFloat).clone();
    Tensor action_target = torch::from_blob(actions.data(), {b}, torch::kLong).clone();
    Tensor fact_logits = heads->fact_head(features), action_logits = heads->action_head(features);
    Tensor loss = torch::binary_cross_entropy_with_logits(fact_logits, fact_target) +
                  torch::nn::functional::cross_entropy(action_logits, action_target,
                                                       torch::nn::functional::CrossEntropyFuncOptions().ignore_index(-100));
    loss.backward();
    StepStats st{loss.item<double>(), {}};
    torch::NoGradGuard guard;
    st.extra["fact_accuracy"] = ((fact_logits > 0).to(torch::kFloat) == fact_target).to(torch::kFloat).mean().item<double>();
    Tensor known = action_target.ne(-100);
    st.extra["action_accuracy"] = (action_logits.argmax(1).eq(action_target) & known).sum().item<double>() /
                                  std::max(1.0, known.sum().item<double>());
    return st;
  };
  say(o, "foundation: vision facts on " + std::to_string(n) + " frames (" + std::to_string(fact_names.size()) +
             " facts, " + std::to_string(action_index.size()) + " actions)");
  return run_loop(loop, opt, o, o.restart);
}

}  // namespace

std::string sft_dir_name(const std::string& variant) { return "sft-" + variant; }
std::string dpo_dir_name(const DpoSettings& dpo) { return "dpo-" + dpo.loss; }

StageResult train_tokenizer(const TrainConfig& c, const RunOptions& o) {
  check_observation(c);
  const auto t0 = Clock::now();
  const fs::path dir = fs::path(c.out) / "tokenizer";
  if (stage_done(dir, o.restart)) return skipped("tokenizer", dir, o);
  auto dialogs = read_conversations(data_file(c, "sft.json").string());
  auto prefs = read_preferences(data_file(c, "dpo.json").string());
  if (dialogs.empty()) throw InputError({data_file(c, "sft.json").string(), 0, 0}, "no training samples");
  BpeTrainOptions bo;
  bo.vocab_size = static_cast<size_t>(c.tokenizer.vocab_size);
  bo.min_frequency = c.tokenizer.min_frequency;
  std::vector<std::string> corpus = corpus_lines(dialogs, prefs, c.task_prompt);
  corpus.push_back(kSocialNavTaskPrompt);  // the task prompt may be switched on later
  auto tok = train_bpe(corpus, bo);
  fs::create_directories(dir);
  tok->save((dir / "tokenizer.json").string());
  StageResult r;
  r.stage = "tokenizer";
  r.output = (dir / "tokenizer.json").string();
  r.seconds = seconds_since(t0);
  r.final_loss = 0;
  mark_done(dir, r, {{"vocab_size", tok->vocab_size()}, {"corpus_lines", corpus.size()}});
  say(o, "tokenizer: " + std::to_string(tok->vocab_size()) + " ids from " + std::to_string(corpus.size()) +
             " lines -> " + r.output);
  return r;
}

StageResult train_foundation(const TrainConfig& c, const RunOptions& o) {
  check_observation(c);
  configure_cpu_runtime(c.threads);
  const fs::path dir = fs::path(c.out) / "foundation";
  if (stage_done(dir, o.restart)) return skipped("foundation", dir, o);
  const auto t0 = Clock::now();
  auto tok = load_our_tokenizer(c);
  const VlmConfig vc = vlm_config(c, *tok);
  auto dialogs = read_conversations(data_file(c, "sft.json").string());
  auto prefs = read_preferences(data_file(c, "dpo.json").string());
  PixelCache pixels(c, vc.processor);
  StageResult result;
  result.stage = "foundation";
  result.output = dir.string();

  // (a) The ViT: supervised facts and action (objective facts), or with a caption encoder and the
  // SigLIP sigmoid loss (objective siglip; captions: the perception answers).
  if (c.foundation.objective == "facts") {
    torch::manual_seed(derive_seed(c.seed, "foundation/vision/init"));
    auto tower = std::make_shared<VisionTower>(vc.vision, vc.layers_to_run());
    init_module(*tower, 0.02, derive_seed(c.seed, "foundation/vision"));
    tower->train(true);
    LoopResult lr = train_vision_facts(c, vc, *tower, dialogs, pixels, dir, o);
    if (!lr.complete) return interrupted("foundation", dir, lr);
    save_module(*tower, (dir / "vision.safetensors").string());
    result.steps += lr.steps;
    result.final_loss = lr.last_epoch_loss;
  } else {
    const FoundationSettings& f = c.foundation;
    LmConfig text = lm_config(c.model, *tok, f.text_hidden, f.text_layers, f.text_heads, 4 * f.text_hidden);
    torch::manual_seed(derive_seed(c.seed, "foundation/vision/init"));
    auto model = std::make_shared<SiglipModel>(vc.vision, text, f.embed_dim);
    // The towers' constructors leave embeddings and patch weights at zero: initialise as the VLM
    // does (N(0, 0.02), norms 1, biases 0), deterministically from the seed.
    init_module(*model->vision, 0.02, derive_seed(c.seed, "foundation/vision"));
    init_module(*model->text_tower, 0.02, derive_seed(c.seed, "foundation/text"));
    model->train(true);
    std::vector<EncodedText> captions;
    std::vector<std::string> caption_text;
    for (const auto& d : dialogs) {
      EncodedText e;
      for (int id : tok->encode(d.turns.front().answer)) {
        if (static_cast<int>(e.ids.size()) + 1 >= f.caption_tokens) break;
        e.ids.push_back(id);
        e.labels.push_back(-100);
      }
      e.ids.push_back(tok->eos_id);
      e.labels.push_back(-100);
      captions.push_back(std::move(e));
      caption_text.push_back(d.turns.front().answer);
    }
    AdamW opt;
    opt.params = trainable(*model);
    Loop loop;
    loop.name = "foundation-vision";
    loop.dir = dir / "vision";
    loop.optim = f.vision;
    loop.examples = static_cast<long>(dialogs.size());
    loop.seed = c.seed;
    loop.checkpoint_every = c.checkpoint_every;
    loop.step = [&](const std::vector<long>& idx) {
      std::vector<const EncodedText*> rows;
      std::vector<std::string> images;
      for (long i : idx) rows.push_back(&captions[i]), images.push_back(dialogs[i].image);
      PaddedBatch pb = pad_rows(rows, tok->eos_id);
      Tensor img = model->vision->forward(pixels.batch(images)).mean(1);  // (B, hidden)
      Tensor positions = torch::arange(pb.ids.size(1), torch::kLong).unsqueeze(0).expand_as(pb.ids);
      Tensor hidden = model->text_tower->forward(model->text_tower->embed(pb.ids), positions, Tensor(), nullptr);
      Tensor last = pb.mask.sum(1) - 1;  // (B) index of the end-of-text token
      Tensor txt = hidden.gather(1, last.view({-1, 1, 1}).expand({-1, 1, hidden.size(2)})).squeeze(1);
      Tensor zi = torch::nn::functional::normalize(model->image_proj(img), torch::nn::functional::NormalizeFuncOptions().dim(-1));
      Tensor zt = torch::nn::functional::normalize(model->text_proj(txt), torch::nn::functional::NormalizeFuncOptions().dim(-1));
      Tensor logits = zi.matmul(zt.t()) * model->logit_scale.exp() + model->logit_bias;
      // Positive pairs: the same caption (many frames are described alike, e.g. nobody in view).
      const int64_t b = static_cast<int64_t>(idx.size());
      Tensor labels = -torch::ones({b, b});
      for (int64_t i = 0; i < b; ++i)
        for (int64_t j = 0; j < b; ++j)
          if (caption_text[idx[i]] == caption_text[idx[j]]) labels[i][j] = 1;
      Tensor loss = -torch::log_sigmoid(labels * logits).sum() / static_cast<double>(b);
      loss.backward();
      return StepStats{loss.item<double>(), {}};
    };
    say(o, "foundation: SigLIP on " + std::to_string(dialogs.size()) + " frames + captions");
    LoopResult lr = run_loop(loop, opt, o, o.restart);
    if (!lr.complete) return interrupted("foundation", dir, lr);
    save_module(*model->vision, (dir / "vision.safetensors").string());
    result.steps += lr.steps;
    result.final_loss = lr.last_epoch_loss;
  }
  // (b) The decoder LM on the text of the train split (every token of the formatted dialogs).
  {
    torch::manual_seed(derive_seed(c.seed, "foundation/lm/init"));
    auto lm = std::make_shared<LanguageModel>(vc.lm);
    init_module(*lm, 0.02, derive_seed(c.seed, "foundation/lm"));
    lm->train(true);
    std::vector<EncodedText> texts;
    for (const std::string& line : corpus_lines(dialogs, prefs, c.task_prompt)) {
      EncodedText e;
      for (int id : tok->encode(line)) e.ids.push_back(id), e.labels.push_back(id);
      e.ids.push_back(tok->eos_id);
      e.labels.push_back(tok->eos_id);
      if (static_cast<int>(e.ids.size()) > c.model.max_positions) {
        e.ids.resize(static_cast<size_t>(c.model.max_positions));
        e.labels.resize(e.ids.size());
      }
      texts.push_back(std::move(e));
    }
    AdamW opt;
    opt.params = trainable(*lm);
    Loop loop;
    loop.name = "foundation-lm";
    loop.dir = dir / "lm";
    loop.optim = c.foundation.lm;
    loop.examples = static_cast<long>(texts.size());
    loop.seed = c.seed;
    loop.checkpoint_every = c.checkpoint_every;
    loop.step = [&](const std::vector<long>& idx) {
      std::vector<const EncodedText*> rows;
      for (long i : idx) rows.push_back(&texts[i]);
      PaddedBatch pb = pad_rows(rows, tok->eos_id);
      Tensor positions = torch::arange(pb.ids.size(1), torch::kLong).unsqueeze(0).expand_as(pb.ids);
      Tensor logits = lm->logits(lm->forward(lm->embed(pb.ids), positions, Tensor(), nullptr));
      Tensor loss = next_token_loss(logits, pb.labels);
      loss.backward();
      return StepStats{loss.item<double>(), {}};
    };
    say(o, "foundation: language model on " + std::to_string(texts.size()) + " texts");
    LoopResult lr = run_loop(loop, opt, o, o.restart);
    if (!lr.complete) return interrupted("foundation", dir, lr);
    save_module(*lm, (dir / "lm.safetensors").string());
    result.steps += lr.steps;
  }
  result.seconds = seconds_since(t0);
  mark_done(dir, result, {{"vision", optim_json(c.foundation.vision)}, {"lm", optim_json(c.foundation.lm)},
                          {"objective", c.foundation.objective}, {"mirror", c.foundation.mirror}});
  return result;
}

namespace {

// The tokenizer files beside a saved checkpoint, so the folder is a complete model.
void copy_tokenizer(const TrainConfig& c, const fs::path& dir) {
  fs::copy_file(fs::path(c.out) / "tokenizer" / "tokenizer.json", dir / "tokenizer.json",
                fs::copy_options::overwrite_existing);
  Json tc = {{"eos_token", "<|endoftext|>"}, {"bos_token", "<|endoftext|>"}, {"pad_token", "<|endoftext|>"},
             {"model_max_length", c.model.max_positions}};
  write_text(dir / "tokenizer_config.json", tc.dump(2) + "\n");
}

// The end of a VLM stage (SFT, DPO): the checkpoint with LoRA merged, the tokenizer beside it,
// and done.json with the stage's settings.
StageResult finish_vlm_stage(const std::string& stage, const TrainConfig& c, const fs::path& dir,
                             Vlm& vlm, const LoopResult& lr, Clock::time_point t0,
                             const Json& settings) {
  vlm.train(false);
  VlmSaveOptions so;
  so.dtype = save_dtype(c);
  so.merge_lora = true;
  vlm.save_checkpoint(dir.string(), so);
  copy_tokenizer(c, dir);
  StageResult r;
  r.stage = stage;
  r.output = dir.string();
  r.steps = lr.steps;
  r.seconds = seconds_since(t0);
  r.final_loss = lr.last_epoch_loss;
  mark_done(dir, r, settings);
  return r;
}

}  // namespace

StageResult train_sft(const TrainConfig& c, const RunOptions& o) {
  check_observation(c);
  configure_cpu_runtime(c.threads);
  const SftSettings& s = c.sft;
  const fs::path dir = fs::path(c.out) / sft_dir_name(s.variant);
  if (stage_done(dir, o.restart)) return skipped("sft", dir, o);
  const auto t0 = Clock::now();
  auto tok = load_our_tokenizer(c);
  const VlmConfig vc = vlm_config(c, *tok);
  std::shared_ptr<Vlm> vlm;
  if (!s.warm_start.empty()) {
    // A warm start: every weight from a finished full SFT run (a DAgger round's student).
    if (!fs::exists(fs::path(s.warm_start) / "done.json"))
      throw std::invalid_argument("sft.warm_start: no finished SFT run in " + s.warm_start);
    vlm = Vlm::load(s.warm_start);
    if (vlm->config().lm.vocab_size != vc.lm.vocab_size || vlm->config().image_tokens() != vc.image_tokens())
      throw std::invalid_argument("sft.warm_start: " + s.warm_start + " has another tokenizer or image size than " + c.source);
  } else {
    const fs::path foundation = fs::path(c.out) / "foundation";
    if (!fs::exists(foundation / "done.json"))
      throw std::invalid_argument("no foundation models in " + foundation.string() + ": run `socnav train foundation` first");
    vlm = std::make_shared<Vlm>(vc, derive_seed(c.seed, "sft/init"));
    copy_weights(vlm->vision_tower(), (foundation / "vision.safetensors").string());
    copy_weights(vlm->language_model(), (foundation / "lm.safetensors").string());
  }
  // projector | projector+lora | projector+lora+vision (the paper's Table 1) | full: vision,
  // projector and every LM weight (no adapter: at these sizes LoRA's alpha / r = 0.25 scaling
  // only slows the LM down).
  const bool full = s.variant == "full";
  const bool lora = s.variant != "projector" && !full;
  if (lora) {
    LoraConfig lc;
    lc.r = s.lora.r;
    lc.alpha = s.lora.alpha;
    lc.dropout = s.lora.dropout;
    lc.target_modules = s.lora.targets;
    lc.seed = derive_seed(c.seed, "sft/lora");
    vlm->add_lora(lc);
  }
  vlm->set_trainable(true, s.variant == "projector+lora+vision" || full, full, lora);
  vlm->train(true);

  auto dialogs = read_conversations(data_file(c, "sft.json").string());
  std::vector<EncodedText> texts;
  std::vector<std::string> images;
  auto encode = [&](const std::vector<QaTurn>& turns) {
    EncodedText e = encode_dialog(*tok, turns, vc.image_token_index, c.task_prompt);
    if (s.action_weight != 1.0)
      e.weights = action_answer_weights(*tok, turns, e, vc.image_token_index, c.task_prompt, s.action_weight);
    return e;
  };
  const std::map<std::string, int> repeats = rare_action_repeats(dialogs, s.rare_action_power);
  for (const auto& d : dialogs) {
    texts.push_back(encode(d.turns));
    images.push_back(d.image);
    for (size_t q = 0; q < d.turns.size(); ++q) {
      const bool action = is_action_question(d.turns[q].question);
      if (s.single_turn == "all" || (s.single_turn == "action" && action)) {
        QaTurn t = d.turns[q];
        // Asked alone, the question opens the prompt: the image and the observation go first.
        if (t.question.find(kImageTag) == std::string::npos)
          t.question = std::string(kImageTag) + "\n" + (d.observation.empty() ? "" : d.observation + "\n") + t.question;
        const auto repeat = action ? repeats.find(t.answer) : repeats.end();
        const int n = repeat == repeats.end() ? 1 : repeat->second;
        texts.insert(texts.end(), n, encode({t}));
        images.insert(images.end(), n, d.image);
      }
    }
  }
  for (const auto& t : texts)
    if (static_cast<int>(t.ids.size()) - 1 + vc.image_tokens() > c.model.max_positions)
      throw InputError({c.source, 0, 0}, "key 'model.max_positions': a training dialog needs " +
                                             std::to_string(t.ids.size() - 1 + vc.image_tokens()) + " positions");
  PixelCache pixels(c, vc.processor);
  AdamW opt;
  opt.params = trainable(*vlm);
  Loop loop;
  loop.name = "sft-" + s.variant;
  loop.dir = dir;
  loop.optim = s.optim;
  loop.examples = static_cast<long>(texts.size());
  loop.seed = c.seed;
  loop.checkpoint_every = c.checkpoint_every;
  loop.step = [&](const std::vector<long>& idx) {
    std::vector<const EncodedText*> rows;
    std::vector<std::string> ims;
    for (long i : idx) rows.push_back(&texts[i]), ims.push_back(images[i]);
    PaddedBatch pb = pad_rows(rows, tok->eos_id);
    VlmBatch batch{pb.ids, pb.mask, pb.labels, pixels.batch(ims), pb.weights};
    Tensor loss = vlm->forward(batch).loss;
    loss.backward();
    return StepStats{loss.item<double>(), {}};
  };
  say(o, "sft (" + s.variant + "): " + std::to_string(texts.size()) + " examples, " +
             std::to_string(opt.params.size()) + " trainable tensors");
  LoopResult lr = run_loop(loop, opt, o, o.restart);
  if (!lr.complete) return interrupted(loop.name, dir, lr);
  Json settings = optim_json(s.optim);
  settings["variant"] = s.variant;
  settings["single_turn"] = s.single_turn;
  settings["action_weight"] = s.action_weight;
  settings["rare_action_power"] = s.rare_action_power;
  settings["warm_start"] = s.warm_start;
  settings["examples"] = texts.size();
  return finish_vlm_stage("sft", c, dir, *vlm, lr, t0, settings);
}

StageResult train_dpo(const TrainConfig& c, const RunOptions& o) {
  configure_cpu_runtime(c.threads);
  const DpoSettings& d = c.dpo;
  const fs::path dir = fs::path(c.out) / dpo_dir_name(d);
  if (stage_done(dir, o.restart)) return skipped("dpo", dir, o);
  const auto t0 = Clock::now();
  const fs::path init = fs::path(c.out) / d.init;
  if (!fs::exists(init / "done.json"))
    throw std::invalid_argument("dpo.init: no finished SFT run in " + init.string());
  auto tok = load_tokenizer((init / "tokenizer.json").string());
  VlmLoadOptions lo;
  auto vlm = Vlm::load(init.string(), lo);
  LoraConfig lc;
  lc.r = d.lora.r;
  lc.alpha = d.lora.alpha;
  lc.dropout = d.lora.dropout;
  lc.target_modules = d.lora.targets;
  lc.seed = derive_seed(c.seed, "dpo/lora");
  vlm->add_lora(lc);
  vlm->set_trainable(false, false, false, true);
  const VlmConfig& vc = vlm->config();

  auto prefs = read_preferences(data_file(c, "dpo.json").string());
  std::vector<EncodedText> chosen, rejected;
  for (const auto& p : prefs) {
    chosen.push_back(encode_dialog(*tok, {{p.question, p.chosen}}, vc.image_token_index, c.task_prompt));
    rejected.push_back(encode_dialog(*tok, {{p.question, p.rejected}}, vc.image_token_index, c.task_prompt));
  }
  PixelCache pixels(c, vc.processor);
  auto log_probs = [&](const std::vector<long>& idx) {  // (2B): chosen rows, then rejected rows
    std::vector<const EncodedText*> rows;
    std::vector<std::string> ims;
    for (long i : idx) rows.push_back(&chosen[i]), ims.push_back(prefs[i].image);
    for (long i : idx) rows.push_back(&rejected[i]), ims.push_back(prefs[i].image);
    PaddedBatch pb = pad_rows(rows, tok->eos_id);
    VlmBatch batch{pb.ids, pb.mask, pb.labels, pixels.batch(ims), Tensor()};
    VlmOutput out = vlm->forward(batch);
    return sequence_log_probs(out.logits, out.labels, false);
  };
  // Standard DPO: the frozen reference is the SFT model itself (LoRA B starts at zero, so the
  // adapted model equals it before the first step); its log-probs are computed once.
  std::vector<double> ref_chosen(prefs.size(), 0), ref_rejected(prefs.size(), 0);
  if (d.loss == "standard") {
    torch::NoGradGuard guard;
    vlm->train(false);
    const long bs = std::max(1, d.optim.batch_size);
    for (long start = 0; start < static_cast<long>(prefs.size()); start += bs) {
      std::vector<long> idx;
      for (long i = start; i < std::min<long>(start + bs, static_cast<long>(prefs.size())); ++i) idx.push_back(i);
      Tensor lp = log_probs(idx);
      for (size_t k = 0; k < idx.size(); ++k) {
        ref_chosen[idx[k]] = lp[static_cast<int64_t>(k)].item<double>();
        ref_rejected[idx[k]] = lp[static_cast<int64_t>(k + idx.size())].item<double>();
      }
    }
  }
  vlm->train(true);
  AdamW opt;
  opt.params = trainable(*vlm);
  Loop loop;
  loop.name = "dpo-" + d.loss;
  loop.dir = dir;
  loop.optim = d.optim;
  loop.examples = static_cast<long>(prefs.size());
  loop.seed = c.seed;
  loop.checkpoint_every = c.checkpoint_every;
  loop.extra_columns = {"reward_accuracy", "margin"};
  loop.step = [&](const std::vector<long>& idx) {
    const int64_t b = static_cast<int64_t>(idx.size());
    Tensor lp = log_probs(idx);
    Tensor lc_ = lp.narrow(0, 0, b), lr_ = lp.narrow(0, b, b);
    Tensor margin = lc_ - lr_;  // paper: sum log p(chosen) - sum log p(rejected)
    if (d.loss == "standard") {
      std::vector<double> ref(static_cast<size_t>(b));
      for (int64_t k = 0; k < b; ++k) ref[static_cast<size_t>(k)] = ref_chosen[idx[k]] - ref_rejected[idx[k]];
      margin = margin - torch::tensor(ref, torch::kDouble).to(torch::kFloat);
    }
    Tensor loss = -torch::log_sigmoid(d.beta * margin).mean();
    loss.backward();
    StepStats st{loss.item<double>(), {}};
    st.extra["reward_accuracy"] = (margin > 0).to(torch::kFloat).mean().item<double>();
    st.extra["margin"] = margin.mean().item<double>();
    return st;
  };
  say(o, "dpo (" + d.loss + ", from " + d.init + "): " + std::to_string(prefs.size()) + " pairs");
  LoopResult lr = run_loop(loop, opt, o, o.restart);
  if (!lr.complete) return interrupted(loop.name, dir, lr);
  Json settings = optim_json(d.optim);
  settings["loss"] = d.loss;
  settings["beta"] = d.beta;
  settings["init"] = d.init;
  settings["pairs"] = prefs.size();
  return finish_vlm_stage("dpo", c, dir, *vlm, lr, t0, settings);
}

}  // namespace socnav::model::train
