#pragma once
// E-SocialNav behind a torch-free interface (pimpl): load a checkpoint folder, show it one frame
// and ask one question or a whole dialog; get the answers and where the time went. This is what
// agents/ (the esocialnav policy), `socnav ask` and `socnav serve` use; nothing here includes
// torch, so those compile quickly.
//
// Prompts are rendered and tokenised exactly as training does (model/chat_template.h:
// render_segments + tokenize_segments). Inference path: the frame is preprocessed and encoded
// once per call; the KV cache keeps the longest common token prefix between prompts, so the text
// before the image (system prompt, "USER: ") is prefilled once per model and each later dialog
// turn feeds only its new tokens. Runs under inference mode; see configure_cpu_runtime().
#include <memory>
#include <string>
#include <vector>

#include "model/generate.h"
#include "common/image.h"

namespace socnav::model {

struct AskTimings {
  double image_ms = 0;    // preprocessing + vision tower + projector
  double prefill_ms = 0;  // prompt forward passes (all turns) incl. each first token
  double decode_ms = 0;   // later tokens (all turns)
  double total_ms = 0;    // the whole call
  int prompt_tokens = 0;  // tokens prefilled in this call (image tokens included)
  int generated_tokens = 0;
  std::string status;           // of the last answer: eos, max_tokens, deadline, context_full
  double per_token_ms() const;  // (prefill + decode) / generated tokens: wall ms per answer token
};

struct EsocialnavLoadOptions {
  // torch intra-op threads. 1 by default: on this shared 2-core machine 2 threads made a decision
  // 10x slower (OpenMP barriers on an oversubscribed CPU; docs/model.md), and sweeps already run
  // episodes in parallel. BLAS keeps its own threads either way.
  int threads = 1;
  bool merge_adapter = true;  // merge a PEFT adapter found in the folder into the weights
  int drop_first_patch = -1;  // -1: as the config says; 0 / 1: override (TinyLLaVA compatibility)
  // Put E-SocialNav's task prompt before the first question (model/chat_template.h), as the
  // paper's compiled data does; only if the model was trained that way.
  bool task_system_prompt = false;
};

class EsocialnavModel {
 public:
  // DIR is a checkpoint folder (model/checkpoint.h) with a tokenizer. Throws InputError naming
  // the file for anything missing or malformed.
  static std::unique_ptr<EsocialnavModel> load(const std::string& dir,
                                               const EsocialnavLoadOptions& options = {});
  ~EsocialnavModel();

  // Asks the questions in order about one image, each turn seeing the earlier answers; returns
  // the last answer. The deadline in `options` bounds the whole call.
  std::string ask(const Image& image, const std::vector<std::string>& questions,
                  const GenerationOptions& options = {}, AskTimings* timings = nullptr);
  // Every answer of the dialog.
  std::vector<std::string> ask_dialog(const Image& image,
                                      const std::vector<std::string>& questions,
                                      const GenerationOptions& options = {},
                                      AskTimings* timings = nullptr);

  const std::string& dir() const;
  // The observation kinds the first question must carry in words (VlmConfig::
  // prompt_observation, e.g. {"route", "speed"}); empty: the image alone. The caller (which
  // knows the robot) writes those sentences before the first question.
  const std::vector<std::string>& prompt_observation() const;
  std::string describe() const;  // one line: architectures, sizes, parameter count
  long long parameter_count() const;

 private:
  EsocialnavModel();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The embedded default model folder: $SOCNAV_MODEL_DIR when set, else
// <source tree>/model/weights/esocialnav-tiny (compiled in), else
// <folder of the running binary>/model/weights/esocialnav-tiny. Returns the first that exists,
// or the source-tree path when none does (so the error names where it was expected).
std::string default_model_dir();

}  // namespace socnav::model
