// socnav merge --out DIR SHARD...: merges shard results databases into DIR/results.sqlite and
// DIR/results.csv.
#include <cstdio>
#include <filesystem>

#include "sim/cli/command.h"
#include "sim/results_db.h"
#include "sim/sweep.h"

namespace socnav::cli {
namespace {

struct MergeArgs {
  std::string out;
  std::vector<std::string> inputs;
};

int run(const MergeArgs& a) {
  sim::prepare_output_folder(a.out);  // a file or an unwritable place: exit 2 before reading
  std::string db = (std::filesystem::path(a.out) / sim::kResultsFile).string();
  std::vector<std::string> inputs;
  for (const auto& in : a.inputs) inputs.push_back(sim::results_path(in));
  long n = sim::merge_results(db, inputs);
  std::string csv = sim::write_results_csv(db, (std::filesystem::path(a.out) / sim::kResultsCsv).string());
  std::printf("merged %zu databases: %ld episodes -> %s, %s\n", inputs.size(), n, db.c_str(),
              csv.c_str());
  return 0;
}

CommandRegistrar reg("merge", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<MergeArgs>();
  auto* cmd = app.add_subcommand("merge", "Merge shard results databases");
  cmd->add_option("--out", a->out, "Output folder (must not hold results.sqlite yet)")->required();
  cmd->add_option("inputs", a->inputs, "Shard folders or .sqlite files")->required();
  return [a] { return run(*a); };
});

}  // namespace
}  // namespace socnav::cli
