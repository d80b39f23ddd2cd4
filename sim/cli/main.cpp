// The socnav binary: one CLI11 app, every subcommand registered by its own file.
#include <cstdio>
#include <iostream>

#include "sim/cli/command.h"
#include "sim/core/input_error.h"

namespace socnav::cli {

std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

}  // namespace socnav::cli

int main(int argc, char** argv) {
  using namespace socnav;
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
