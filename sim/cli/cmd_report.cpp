// socnav report RESULTS -o report.html: a self-contained HTML report with Cairo plots.
#include <cstdio>

#include "eval/report.h"
#include "sim/cli/command.h"
#include "sim/cli/option_ranges.h"
#include "sim/episode_output.h"
#include "sim/results_db.h"

namespace socnav::cli {
namespace {

struct ReportArgs {
  std::string results;
  std::string out = "report.html";
  std::vector<std::string> episodes;
  int max_plots = 40;
};

int run(const ReportArgs& a) {
  eval::ReportOptions o;
  o.episodes = a.episodes;
  o.max_scenario_plots = a.max_plots;
  eval::ResultSet results = sim::read_results(a.results, /*with_trajectories=*/true);
  std::string html = eval::report_html(results, o);
  sim::write_file_atomic(a.out, html);
  std::printf("report: %zu episodes, %zu policies -> %s (%.1f MB)\n", results.episodes.size(),
              results.policies().size(), a.out.c_str(), html.size() / 1e6);
  return 0;
}

CommandRegistrar reg("report", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<ReportArgs>();
  auto* cmd = app.add_subcommand("report", "Write a self-contained HTML report of sweep results");
  cmd->add_option("results", a->results, "Sweep folder or results.sqlite")->required();
  cmd->add_option("-o,--out", a->out, "HTML file")->capture_default_str();
  cmd->add_option("--episodes", a->episodes, "Episode keys to plot one by one")->delimiter(',');
  cmd->add_option("--max-plots", a->max_plots, "At most this many per-scenario trajectory plots")
      ->transform(IntRange(0, 100000))
      ->capture_default_str();
  return [a] { return run(*a); };
});

}  // namespace
}  // namespace socnav::cli
