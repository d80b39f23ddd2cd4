// The socnav and socnav-model binaries: one CLI11 app, every subcommand registered by its own
// file; socnav hands model commands to socnav-model (sim/cli/model_handoff.h).
#include <cstdio>
#include <iostream>

#include "agents/policies/policy.h"
#include "common/input_error.h"
#include "sim/cli/command.h"
#include "sim/cli/model_handoff.h"

namespace socnav::cli {

std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

}  // namespace socnav::cli

int main(int argc, char** argv) {
  using namespace socnav;
  cli::remember_argv(argc, argv);
  const bool has_model = agents::model_policies_linked();
  if (!has_model && cli::is_model_command(argc, argv)) {
    try {
      cli::hand_off_to_model();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "socnav: error: %s\n", e.what());
      return 1;
    }
  }
  CLI::App app{"socnav: closed-loop social-navigation simulator"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "socnav 0.1.0");
  // A bad option is one line, like every other input error (CLI11 adds a second by default).
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("socnav: error: ") + e.what() + " (--help lists the options)\n";
  });
  std::vector<std::pair<CLI::App*, std::function<int()>>> runners;
  for (auto& entry : cli::command_registry()) {
    size_t before = app.get_subcommands({}).size();
    auto run = entry.setup(app);
    auto subs = app.get_subcommands({});
    if (subs.size() > before) runners.emplace_back(subs.back(), std::move(run));
  }
  // Listed in --help (`socnav COMMAND --help` shows the real one); never run here (handed off
  // above).
  if (!has_model)
    for (const auto& name : cli::model_commands())
      app.add_subcommand(name, "(runs in socnav-model, which has the model and the renderer)")
          ->allow_extras();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const InputError& e) {
    std::fprintf(stderr, "socnav: error: %s\n", e.what());
    return 2;
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "socnav: error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "socnav: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "socnav: internal error: %s\n", e.what());
    return 1;
  }
  return 1;
}
