#pragma once
// Training configuration (format socnav/train@1, YAML), for `socnav train STAGE --config FILE`.
// One file describes the whole recipe: the data folder (an export of `socnav dataset`), the
// model sizes, and the settings of every stage (tokenizer, foundations, SFT, DPO). Every key
// has a default (the paper's recipe where the paper has one); unknown keys and values of the
// wrong type or range are InputError "FILE:LINE:COL: key 'sft.lr': ...". Documented with
// examples in docs/training.md. Torch-free.
#include <cstdint>
#include <string>
#include <vector>

#include "common/input_error.h"

namespace socnav::model::train {

// The observation kinds a model may be trained with: agents/planning/route_words.h's
// observation_kinds(), which model/ cannot include (tests/train checks they agree).
inline constexpr const char* kTrainObservationKinds[] = {"route", "route_around_people", "speed",
                                                        "people"};

struct OptimConfig {
  int epochs = 1;
  double lr = 5e-5;
  double warmup_ratio = 0.03;  // share of all steps with linear warm-up, then cosine decay to 0
  double weight_decay = 0.0;   // AdamW, decoupled
  int batch_size = 4;
  double grad_clip = 1.0;      // global norm; <= 0: off
  long max_steps = 0;          // > 0: stop after this many steps (smoke runs, CI)
};

struct LoraSettings {
  int r = 64;
  double alpha = 16;
  double dropout = 0.05;
  std::vector<std::string> targets = {"q_proj", "k_proj", "v_proj", "dense", "fc1", "fc2"};
};

struct ModelSizes {
  int image_size = 128;  // px, the processor's resize target (frames are any size)
  int patch_size = 16;   // px
  int vision_hidden = 128, vision_layers = 4, vision_heads = 4, vision_intermediate = 512;
  int lm_hidden = 192, lm_layers = 4, lm_heads = 4, lm_intermediate = 768;
  // Families (the paper's Table 2 grid): vision siglip | clip | dinov2, LM phi | llama | stablelm.
  std::string vision_arch = "siglip", lm_arch = "phi";
  int max_positions = 768;     // LM context (tokens, image tokens included)
  double partial_rotary_factor = 0.5;
  std::string projector = "mlp2x_gelu";
  int vision_feature_layer = -2;
  // Observation sentences the first question carries ("route", "speed"; written by the dataset
  // export's --observation, docs/dataset.md). The dataset must have them; the checkpoint's
  // config.json records them so inference writes the same prompt.
  std::vector<std::string> observation;
  SourceLocation observation_where;  // of the key, for "the dataset lacks it" errors
};

struct TokenizerSettings {
  int vocab_size = 1024;
  long min_frequency = 2;
};

// Stage 0: the foundations that stand in for pretrained SigLIP and Phi-2.
struct FoundationSettings {
  OptimConfig vision{8, 1e-3, 0.05, 0.01, 32, 1.0, 0};  // SigLIP sigmoid image-text loss
  OptimConfig lm{4, 1e-3, 0.05, 0.01, 8, 1.0, 0};       // next-token loss on the dataset's text
  int embed_dim = 128;          // shared image-text embedding width
  int text_hidden = 128, text_layers = 2, text_heads = 4;  // the caption encoder (SigLIP only)
  int caption_tokens = 96;      // captions are cut to this many tokens
  // Stage-0 vision objective. siglip: the sigmoid image-caption loss (captions: the perception
  // answers). facts: supervised heads on the features the VLM reads (its feature layer, mean
  // over patches): each fact of samples.jsonl (sim/dataset/facts.h) and the teacher's action.
  std::string objective = "siglip";
  bool mirror = false;  // facts: every other epoch sees the frames flipped, targets mirrored
};

struct SftSettings {
  std::string variant = "projector";  // projector | projector+lora | projector+lora+vision | full
  OptimConfig optim{20, 5e-5, 0.03, 0.0, 4, 1.0, 0};
  LoraSettings lora;
  // Extra single-question examples besides the five-turn dialogs: none | action | all.
  std::string single_turn = "none";
  // Loss weight of the action answer's tokens relative to every other answer token (1: plain
  // next-token loss over all answers, the paper's). The decision is a few tokens of a long
  // five-turn dialog; a weight > 1 makes it count.
  double action_weight = 1.0;
  // Rare decisions repeated: the single-turn action example of a frame whose action the train
  // split has n times (the commonest: n_max) is seen round((n_max / n)^power) times, at most 8
  // (0: once each). The rare actions (stop, turns, follow) are a few percent of the frames and
  // are otherwise never answered.
  double rare_action_power = 0.0;
  // A finished full SFT run (its folder) to start from instead of the foundations: DAgger's
  // later rounds fine-tune the previous round's student on the aggregate rather than retrain
  // it from scratch (DAGGER_WARM_STEPS in scripts/dagger). Empty: the foundations.
  std::string warm_start;
};

struct DpoSettings {
  std::string init = "sft-projector";  // the SFT run (folder under out) DPO starts from
  std::string loss = "paper";          // paper (reference-free, summed log-probs) | standard
  double beta = 0.1;
  OptimConfig optim{5, 5e-5, 0.03, 0.0, 4, 1.0, 0};
  LoraSettings lora;
};

struct TrainConfig {
  std::string source;          // the config file (for messages)
  std::string data;            // dataset folder (relative paths: to the current directory)
  std::string out;             // work folder: tokenizer, stage outputs, CSVs, report
  std::uint64_t seed = 0;
  int threads = 2;
  int checkpoint_every = 200;  // steps between resumable checkpoints (and every epoch end)
  std::string save_dtype = "f16";  // f32 | f16 | bf16 for saved models
  bool task_prompt = false;    // prepend the ESocialNav task system prompt to the first question
  ModelSizes model;
  TokenizerSettings tokenizer;
  FoundationSettings foundation;
  SftSettings sft;
  DpoSettings dpo;
};

TrainConfig load_train_config(const std::string& path);
TrainConfig parse_train_config(const std::string& yaml, const std::string& name_for_errors);

}  // namespace socnav::model::train
