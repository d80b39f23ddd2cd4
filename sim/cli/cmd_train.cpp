// socnav train STAGE --config FILE: the E-SocialNav trainer (docs/training.md). Stages:
// tokenizer, foundation (stage 0), sft (stage I), dpo (stage II), all (the four in order),
// report (loss curves and a table from what the stages wrote). Each stage resumes from its last
// checkpoint when rerun and skips itself when complete (--restart trains it again).
#include <cstdio>
#include <memory>

#include "model/train/train_config.h"
#include "model/train/trainer.h"
#include "sim/cli/command.h"
#include "sim/cli/option_ranges.h"

namespace socnav::cli {
namespace {

struct TrainArgs {
  std::string stage;
  std::string config;
  std::string variant;
  std::string loss;
  std::string init;
  std::string warm_start;
  std::string out;
  std::string data;
  long max_steps = 0;
  long stop_after = 0;
  bool restart = false;
};

void print(const model::train::StageResult& r) {
  if (r.skipped) return;
  if (!r.complete) {
    std::printf("%s: stopped at step %ld (rerun to resume) -> %s\n", r.stage.c_str(), r.steps, r.output.c_str());
    return;
  }
  std::printf("%s: %ld steps in %.1f s, final loss %.4f -> %s\n", r.stage.c_str(), r.steps, r.seconds,
              r.final_loss, r.output.c_str());
}

int run(const TrainArgs& a) {
  model::train::TrainConfig c = model::train::load_train_config(a.config);
  if (!a.variant.empty()) {
    if (a.variant != "projector" && a.variant != "projector+lora" && a.variant != "projector+lora+vision" &&
        a.variant != "full")
      throw UsageError("--variant must be projector, projector+lora, projector+lora+vision or full");
    c.sft.variant = a.variant;
  }
  if (!a.loss.empty()) {
    if (a.loss != "paper" && a.loss != "standard") throw UsageError("--loss must be paper or standard");
    c.dpo.loss = a.loss;
  }
  if (!a.init.empty()) c.dpo.init = a.init;
  if (!a.warm_start.empty()) {
    if (c.sft.variant != "full") throw UsageError("--warm-start needs the full SFT variant");
    c.sft.warm_start = a.warm_start;
  }
  if (!a.out.empty()) c.out = a.out;
  if (!a.data.empty()) c.data = a.data;
  model::train::RunOptions o;
  o.restart = a.restart;
  o.max_steps = a.max_steps;
  o.stop_after = a.stop_after;
  const std::string& s = a.stage;
  bool go_on = true;  // `all` stops at a stage that --stop-after left incomplete
  auto stage = [&](const char* name, auto&& train) {
    if (!go_on || (s != name && s != "all")) return;
    model::train::StageResult r = train(c, o);
    print(r);
    go_on = r.complete;
  };
  stage("tokenizer", model::train::train_tokenizer);
  stage("foundation", model::train::train_foundation);
  stage("sft", model::train::train_sft);
  stage("dpo", model::train::train_dpo);
  if (s != "tokenizer" && s != "foundation" && s != "sft" && s != "dpo" && s != "all" && s != "report")
    throw UsageError("unknown stage '" + s + "' (known: tokenizer, foundation, sft, dpo, all, report)");
  std::printf("report: %s\n", model::train::write_training_report(c).c_str());
  return 0;
}

CommandRegistrar reg("train", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<TrainArgs>();
  auto* cmd = app.add_subcommand("train", "Train E-SocialNav: tokenizer, foundation, sft, dpo, all, report");
  cmd->add_option("stage", args->stage, "tokenizer | foundation | sft | dpo | all | report")->required();
  cmd->add_option("--config", args->config, "Training config YAML (socnav/train@1)")->required();
  cmd->add_option("--variant", args->variant, "SFT variant: projector, projector+lora, projector+lora+vision, full");
  cmd->add_option("--loss", args->loss, "DPO loss: paper (reference-free) or standard (frozen reference)");
  cmd->add_option("--init", args->init, "DPO: the SFT run to start from (folder under out)");
  cmd->add_option("--warm-start", args->warm_start,
                  "SFT: start from this finished full SFT run (a folder) instead of the foundations");
  cmd->add_option("--out", args->out, "Work folder (default: the config's out)");
  cmd->add_option("--data", args->data, "Dataset folder (default: the config's data)");
  cmd->add_option("--max-steps", args->max_steps, "Stop every stage after N steps (smoke runs)")
      ->transform(IntRange(0, 1000000000));
  cmd->add_option("--stop-after", args->stop_after, "Run at most N steps of the stage now, then save and stop")
      ->transform(IntRange(0, 1000000000));
  cmd->add_flag("--restart", args->restart, "Ignore saved state and train the stage(s) again");
  return [args] { return run(*args); };
});

}  // namespace
}  // namespace socnav::cli
