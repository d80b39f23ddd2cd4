// socnav bench: the parent of every benchmark subcommand (crowd, render, plan, model, ...).
#include "sim/cli/bench.h"

#include "agents/policies/policy.h"

namespace socnav::cli {

std::vector<CommandEntry>& bench_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

namespace {

CommandRegistrar reg("bench", [](CLI::App& app) -> std::function<int()> {
  auto* bench = app.add_subcommand("bench", "Benchmarks; each prints its figures as JSON");
  bench->require_subcommand(1);
  auto runners = std::make_shared<std::vector<std::pair<CLI::App*, std::function<int()>>>>();
  for (auto& entry : bench_registry()) {
    size_t before = bench->get_subcommands({}).size();
    auto run = entry.setup(*bench);
    auto subs = bench->get_subcommands({});
    if (subs.size() > before) runners->emplace_back(subs.back(), std::move(run));
  }
  // Listed in socnav's help too; main() hands them to socnav-model before parsing.
  if (!agents::model_policies_linked())
    for (const char* name : {"model", "render"})
      bench->add_subcommand(name, "(runs in socnav-model, which has the model and the renderer)")
          ->allow_extras();
  return [runners] {
    for (auto& [sub, run] : *runners)
      if (sub->parsed()) return run();
    return 2;
  };
});

}  // namespace
}  // namespace socnav::cli
