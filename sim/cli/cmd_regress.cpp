// socnav regress RESULTS --baseline BASELINE.json [--tolerance FILE]: exit 1 when a metric got
// worse than the baseline beyond its tolerance and interval (eval/regress.h has the rule).
#include <cstdio>

#include "eval/regress.h"
#include "sim/cli/command.h"
#include "sim/results_db.h"

namespace socnav::cli {
namespace {

struct RegressArgs {
  std::string results;
  std::string baseline;
  std::string tolerance;
};

int run(const RegressArgs& a) {
  eval::Baseline baseline = eval::read_baseline(a.baseline);
  eval::Tolerances tolerances;
  if (!a.tolerance.empty()) tolerances = eval::read_tolerances(a.tolerance);
  eval::ResultSet results = sim::read_results(a.results);
  eval::RegressReport report = eval::regress(results, baseline, tolerances);
  std::fputs(eval::format_regress(report).c_str(), stdout);
  return report.regressions() > 0 ? 1 : 0;
}

CommandRegistrar reg("regress", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<RegressArgs>();
  auto* cmd = app.add_subcommand("regress", "Compare sweep results with a baseline; exit 1 on "
                                            "a regression");
  cmd->add_option("results", a->results, "Sweep folder or results.sqlite")->required();
  cmd->add_option("--baseline", a->baseline, "Baseline JSON (socnav baseline)")->required();
  cmd->add_option("--tolerance", a->tolerance, "Tolerance YAML (socnav/tolerance@1)");
  return [a] { return run(*a); };
});

}  // namespace
}  // namespace socnav::cli
