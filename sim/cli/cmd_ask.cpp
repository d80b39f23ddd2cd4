// socnav ask --model DIR --image frame.png "What should the robot do?" [more questions]: one
// frame, the questions asked in order (each turn sees the earlier answers), one answer per line;
// --json adds token counts and timings.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "model/esocialnav.h"
#include "model/http_codec.h"
#include "sim/cli/command.h"
#include "common/utf8.h"
#include "sim/cli/option_ranges.h"

namespace socnav::cli {
namespace {

struct AskArgs {
  std::string model_dir;
  std::string image;
  std::vector<std::string> questions;
  int max_tokens = 128;
  double temperature = 0;
  double top_p = 1;
  std::uint64_t seed = 0;
  int threads = 2;
  bool task_prompt = false;
  bool json = false;
};

int run(const AskArgs& a) {
  if (a.max_tokens < 1) throw UsageError("--max-tokens must be >= 1");
  size_t prompt_bytes = 0;
  for (size_t i = 0; i < a.questions.size(); ++i) {
    if (size_t bad = utf8_invalid_offset(a.questions[i]); bad != std::string::npos)
      throw UsageError("question " + std::to_string(i + 1) + " is not valid UTF-8 (byte " +
                       std::to_string(bad) + ")");
    prompt_bytes += a.questions[i].size();
  }
  if (prompt_bytes > model::kMaxPromptBytes)
    throw UsageError("the questions are longer than the limit of " +
                     std::to_string(model::kMaxPromptBytes) + " bytes");
  // Before the model loads: the image's size is checked from its header, then it is decoded
  // (model::decode_image, the same path as `socnav serve`).
  Image image = model::read_image_file(a.image);
  model::EsocialnavLoadOptions load;
  load.threads = a.threads;
  load.task_system_prompt = a.task_prompt;
  auto net = model::EsocialnavModel::load(a.model_dir.empty() ? model::default_model_dir() : a.model_dir, load);
  model::GenerationOptions g;
  g.max_new_tokens = a.max_tokens;
  g.temperature = a.temperature;
  g.top_p = a.top_p;
  g.seed = a.seed;
  model::AskTimings t;
  std::vector<std::string> answers = net->ask_dialog(image, a.questions, g, &t);
  if (!a.json) {
    for (const auto& answer : answers) std::printf("%s\n", answer.c_str());
    return 0;
  }
  nlohmann::json out = {{"model", net->dir()},
                        {"questions", a.questions},
                        {"answers", answers},
                        {"status", t.status},
                        {"prompt_tokens", t.prompt_tokens},
                        {"generated_tokens", t.generated_tokens},
                        {"timings_ms", {{"image", t.image_ms}, {"prefill", t.prefill_ms},
                                        {"decode", t.decode_ms}, {"total", t.total_ms},
                                        {"per_token", t.per_token_ms()}}}};
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

CommandRegistrar reg("ask", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<AskArgs>();
  auto* cmd = app.add_subcommand("ask", "Ask the model about one image");
  cmd->add_option("--model", args->model_dir, "Checkpoint folder (default: the embedded model)");
  cmd->add_option("--image", args->image, "Image file (PNG, JPEG, ...)")->required();
  cmd->add_option("questions", args->questions, "Question(s), asked in order")->required();
  cmd->add_option("--max-tokens", args->max_tokens, "New tokens per answer")
      ->transform(IntRange(1, 4096))
      ->capture_default_str();
  cmd->add_option("--temperature", args->temperature, "0: greedy")
      ->check(RealRange(0, 100))
      ->capture_default_str();
  cmd->add_option("--top-p", args->top_p, "Nucleus sampling when temperature > 0")
      ->check(RealRange(0, 1));
  cmd->add_option("--seed", args->seed, "Sampling seed")->transform(SeedRange());
  cmd->add_option("--threads", args->threads, "Torch threads")
      ->transform(IntRange(1, 256))
      ->capture_default_str();
  cmd->add_flag("--task-prompt", args->task_prompt, "Prepend E-SocialNav's task prompt");
  cmd->add_flag("--json", args->json, "Print answers, token counts and timings as JSON");
  return [args] { return run(*args); };
});

}  // namespace
}  // namespace socnav::cli
