#pragma once
// Subcommands register themselves: each sim/cli/cmd_*.cpp defines one static CommandRegistrar,
// so adding a subcommand never edits main.cpp. Exit codes: 0 success, 1 internal failure,
// 2 bad input (InputError, unknown names, bad flags).
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "agents/policies/policy.h"

namespace socnav::cli {

// Adds the subcommand to `app` and returns the function that runs it after parsing; the
// function returns the process exit code.
using CommandSetup = std::function<std::function<int()>(CLI::App& app)>;

struct CommandEntry {
  std::string name;
  CommandSetup setup;
};

std::vector<CommandEntry>& command_registry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, CommandSetup setup) {
    command_registry().push_back({std::move(name), std::move(setup)});
  }
};

// Thrown by commands for bad command-line input that CLI11 cannot catch itself (exit 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// --model, --endpoint and --api-model, the same for every command that runs policies. `what`
// ends each help text (slurm: "passed to socnav sweep").
inline void add_model_options(CLI::App* cmd, agents::ModelSettings* model,
                              const std::string& what = "") {
  cmd->add_option("--model", model->model_dir, "Model folder for model-backed policies" + what);
  cmd->add_option("--endpoint", model->endpoint,
                  "openai-compatible policy: chat-completions server URL" + what);
  cmd->add_option("--api-model", model->api_model,
                  "openai-compatible policy: model name to request" + what);
}

// Progress on long work: a bar with ETA on a terminal, plain lines otherwise (DESIGN.md §5).
class Progress {
 public:
  Progress(std::string label, long total);
  void update(long done);
  void finish();

 private:
  std::string label_;
  long total_;
  long last_printed_ = -1;
  bool tty_;
  double start_s_;
};

}  // namespace socnav::cli
