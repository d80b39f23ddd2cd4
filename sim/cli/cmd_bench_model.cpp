// socnav bench model: how fast the E-SocialNav model answers (model/model_bench.h). With
// --model DIR: whole decisions as the esocialnav policy runs them (image encode, prefill, per
// generated token, total); with --config phi2-random: a Phi-2-sized language model with random
// weights, tokens/s against the measured memory bandwidth. Prints JSON.
#include <cstdio>

#include "model/esocialnav.h"
#include "model/model_bench.h"
#include "model/train/png_image.h"
#include "sim/cli/bench.h"
#include "sim/cli/option_ranges.h"

namespace socnav::cli {
namespace {

struct ModelArgs {
  model::ModelBenchOptions options;
  std::string image_path;
};

BenchRegistrar reg("model", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<ModelArgs>();
  auto* cmd =
      app.add_subcommand("model", "Model answer latency: encode, prefill, per token (JSON)");
  auto* model = cmd->add_option("--model", args->options.model_dir,
                                "Checkpoint folder (default: the embedded model)");
  cmd->add_option("--config", args->options.config,
                  "Random weights instead: phi2-random, esocialnav-tiny-random")
      ->excludes(model);
  cmd->add_option("--layers", args->options.layers, "phi2-random: decoder layers (default 32)")
      ->transform(IntRange(1, 32));
  cmd->add_option("--runs", args->options.runs, "Measured runs after one warm-up")
      ->capture_default_str()
      ->transform(IntRange(1, 1000));
  cmd->add_option("--threads", args->options.threads, "Torch threads")
      ->capture_default_str()
      ->transform(IntRange(1, 64));
  cmd->add_option("--max-new-tokens", args->options.max_new_tokens, "Checkpoint: answer length cap")
      ->capture_default_str()
      ->transform(IntRange(1, 4096));
  cmd->add_option("--prompt-tokens", args->options.random_prompt_tokens,
                  "phi2-random: prompt length")
      ->capture_default_str()
      ->transform(IntRange(1, 2048));
  cmd->add_option("--new-tokens", args->options.random_new_tokens,
                  "random configs: tokens per answer")
      ->capture_default_str()
      ->transform(IntRange(2, 2048));
  cmd->add_option("--question", args->options.question, "Checkpoint: the question asked")
      ->capture_default_str();
  cmd->add_flag("--dialog", args->options.dialog, "Checkpoint: the five-question dialog");
  cmd->add_option("--image", args->image_path, "Checkpoint: a PNG frame (default: synthetic)");
  return [args] {
    model::ModelBenchOptions o = args->options;
    if (o.model_dir.empty() && o.config.empty()) o.model_dir = model::default_model_dir();
    if (!args->image_path.empty()) o.image = model::train::read_png(args->image_path);
    std::printf("%s\n", model::run_model_bench(o).dump(2).c_str());
    return 0;
  };
});

}  // namespace
}  // namespace socnav::cli
