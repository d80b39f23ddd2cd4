// socnav baseline RESULTS -o BASELINE.json: the per-group metric means and intervals that
// `socnav regress` compares later runs against.
#include <cstdio>

#include "eval/regress.h"
#include "sim/cli/command.h"
#include "sim/episode_output.h"
#include "sim/results_db.h"

namespace socnav::cli {
namespace {

struct BaselineArgs {
  std::string results;
  std::string out;
  std::string by = "scenario";
};

int run(const BaselineArgs& a) {
  eval::GroupBy by = eval::group_by_from_string(a.by);
  eval::ResultSet results = sim::read_results(a.results);
  eval::Baseline baseline = eval::make_baseline(results, by);
  sim::write_file_atomic(a.out, eval::baseline_to_json(baseline).dump(1) + "\n");
  std::printf("baseline: %zu groups (by %s) from %zu episodes -> %s\n", baseline.groups.size(),
              a.by.c_str(), results.episodes.size(), a.out.c_str());
  return 0;
}

CommandRegistrar reg("baseline", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<BaselineArgs>();
  auto* cmd = app.add_subcommand("baseline", "Write a regression baseline from sweep results");
  cmd->add_option("results", a->results, "Sweep folder or results.sqlite")->required();
  cmd->add_option("-o,--out", a->out, "Baseline JSON file")->required();
  cmd->add_option("--by", a->by, "Groups: scenario (x policy), policy, variation")
      ->capture_default_str();
  return [a] { return run(*a); };
});

}  // namespace
}  // namespace socnav::cli
