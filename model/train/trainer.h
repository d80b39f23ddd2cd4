#pragma once
// The E-SocialNav trainer (libtorch), driven by `socnav train STAGE --config FILE`. It reads only
// the files a dataset export wrote (as the original Python trainer would) and writes, under the
// config's `out` folder:
//
//   tokenizer/tokenizer.json          our own byte-level BPE (A's trainer) on the train text
//   foundation/vision.safetensors     stage 0: ViT trained with the SigLIP sigmoid loss
//   foundation/lm.safetensors         stage 0: decoder LM trained on the simulator's text
//   sft-<variant>/                    stage I: a TinyLLaVA-layout checkpoint (config.json,
//                                     model.safetensors, tokenizer.json) + loss.csv
//   dpo-<loss>/                       stage II: same layout + loss.csv
//   <stage>/state/                    resumable state (trainable weights, AdamW moments, step)
//   report.md                         loss curves (SVG) and a table of every stage
//
// Every stage resumes from its last state when rerun (unless told to restart), and a finished
// stage is not retrained. Torch-free header.
#include <functional>
#include <string>

#include "model/train/train_config.h"

namespace socnav::model::train {

struct RunOptions {
  bool restart = false;        // ignore saved state and start the stage again
  long max_steps = 0;          // > 0: overrides every stage's max_steps (smoke runs)
  long stop_after = 0;         // > 0: run at most this many steps now, save the state and stop
                               // (the stage stays incomplete; the next run resumes it)
  std::function<void(const std::string&)> log;  // progress lines; default: stderr
};

struct StageResult {
  std::string stage;
  std::string output;      // folder or file written
  long steps = 0;          // optimiser steps run in total (including resumed ones)
  double seconds = 0;      // wall time of this invocation
  double final_loss = 0;   // mean loss over the last epoch (or the last steps)
  bool skipped = false;    // already complete
  bool complete = true;    // false when stopped early by stop_after (resume by running again)
};

StageResult train_tokenizer(const TrainConfig& config, const RunOptions& options = {});
StageResult train_foundation(const TrainConfig& config, const RunOptions& options = {});
StageResult train_sft(const TrainConfig& config, const RunOptions& options = {});
StageResult train_dpo(const TrainConfig& config, const RunOptions& options = {});
// Writes out/report.md from the loss CSVs and stage summaries present; returns its path.
std::string write_training_report(const TrainConfig& config);

// Folder names of the stage outputs under config.out.
std::string sft_dir_name(const std::string& variant);  // "sft-projector", "sft-projector+lora", ...
std::string dpo_dir_name(const DpoSettings& dpo);      // "dpo-paper" / "dpo-standard"

}  // namespace socnav::model::train
