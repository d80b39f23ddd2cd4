// socnav compare RESULTS [--policies a,b] [--format md|text]: side-by-side policy table with
// 95% intervals, the best in bold, and paired differences against the first policy.
#include <cstdio>

#include "eval/compare.h"
#include "sim/cli/command.h"
#include "sim/results_db.h"

namespace socnav::cli {
namespace {

struct CompareArgs {
  std::string results;
  std::vector<std::string> policies;
  std::vector<std::string> metrics;
  std::string format = "md";
  bool per_scenario = false;
};

int run(const CompareArgs& a) {
  eval::CompareOptions o;
  o.policies = a.policies;
  o.metrics = a.metrics;
  o.per_scenario = a.per_scenario;
  if (a.format == "md") o.format = eval::TableFormat::kMarkdown;
  else if (a.format == "text") o.format = eval::TableFormat::kText;
  else throw UsageError("--format must be md or text, got '" + a.format + "'");
  eval::ResultSet results = sim::read_results(a.results);
  std::fputs(eval::compare_table(results, o).c_str(), stdout);
  return 0;
}

CommandRegistrar reg("compare", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<CompareArgs>();
  auto* cmd = app.add_subcommand("compare", "Side-by-side policy comparison table");
  cmd->add_option("results", a->results, "Sweep folder or results.sqlite")->required();
  cmd->add_option("--policies", a->policies, "Policies to compare (first = reference)")
      ->delimiter(',');
  cmd->add_option("--metrics", a->metrics, "Metrics to show (default: headline set)")
      ->delimiter(',');
  cmd->add_option("--format", a->format, "md or text")->capture_default_str();
  cmd->add_flag("--per-scenario", a->per_scenario, "One table per scenario");
  return [a] { return run(*a); };
});

}  // namespace
}  // namespace socnav::cli
