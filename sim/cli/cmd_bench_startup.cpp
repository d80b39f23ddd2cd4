// socnav bench startup: how long a command takes to start and how much memory it needs, per
// command class: commands that need no model (run in `socnav` itself) and model commands (handed
// to socnav-model, which loads libtorch; sim/cli/model_handoff.h). Each case is run --runs times
// (after one untimed warm-up) by fork + exec of the binary; wall time is measured around
// fork..wait4 and peak RSS is wait4's ru_maxrss. /bin/true is the floor of that method (a forked
// child starts with the parent's anonymous pages counted). Prints JSON with medians.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "sim/cli/bench.h"
#include "sim/cli/model_handoff.h"
#include "sim/cli/option_ranges.h"

namespace socnav::cli {
namespace {

namespace fs = std::filesystem;

struct Args {
  int runs = 20;
  std::string scenario = "scenarios/canonical/frontal_approach.yaml";
  bool skip_model = false;
  std::string binary;  // "" = the socnav next to this program
};

struct Case {
  std::string klass;  // "floor", "no-model", "model"
  std::vector<std::string> argv;
};

struct Sample {
  double wall_ms = 0;
  double rss_mb = 0;
  int status = 0;
};

// One fork + exec of argv with stdin/stdout/stderr on /dev/null.
Sample run_once(const std::vector<std::string>& argv) {
  std::vector<char*> c_argv;
  for (const auto& a : argv) c_argv.push_back(const_cast<char*>(a.c_str()));
  c_argv.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("bench startup: fork failed");
  if (pid == 0) {
    const int null = open("/dev/null", O_RDWR);
    for (int fd = 0; fd <= 2; ++fd) dup2(null, fd);
    execv(c_argv[0], c_argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid)
    throw std::runtime_error("bench startup: wait4 failed");
  Sample s;
  s.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  s.rss_mb = usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
  s.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string joined(const std::vector<std::string>& argv) {
  std::string s = fs::path(argv[0]).filename().string();
  for (size_t i = 1; i < argv.size(); ++i) s += " " + argv[i];
  return s;
}

int run(const Args& a) {
  // Measure `socnav`, also when this is socnav-model (then the model cases measure the hand-off).
  const fs::path dir = fs::path(model_executable_path()).parent_path();
  const std::string socnav = a.binary.empty() ? (dir / "socnav").string() : a.binary;
  const std::string model = (fs::path(socnav).parent_path() / "socnav-model").string();
  const fs::path tmp =
      fs::temp_directory_path() / ("socnav-bench-startup-" + std::to_string(getpid()));
  fs::create_directories(tmp);

  std::vector<Case> cases = {
      {"floor", {"/bin/true"}},
      {"no-model", {socnav, "--version"}},
      {"no-model", {socnav, "action", "parse", "veer left slowly"}},
  };
  if (fs::is_regular_file(a.scenario)) {
    cases.push_back({"no-model", {socnav, "scenarios", "validate", a.scenario}});
    cases.push_back({"no-model",
                     {socnav, "run", a.scenario, "--policy", "goal-straight", "--max-time", "1",
                      "--out", (tmp / "run").string()}});
  } else {
    std::fprintf(stderr,
                 "socnav: warning: %s not found (run from the repository root, or "
                 "--scenario): its cases are skipped\n",
                 a.scenario.c_str());
  }
  if (!a.skip_model) {
    cases.push_back({"model", {socnav, "eval-model", "--help"}});  // hand-off + libtorch
    if (fs::is_regular_file(model)) cases.push_back({"model", {model, "--version"}});  // directly
  }

  nlohmann::json rows = nlohmann::json::array();
  double version_ms = 0, version_mb = 0, worst_ms = 0, worst_mb = 0;
  for (const auto& c : cases) {
    std::vector<double> wall, rss;
    int status = run_once(c.argv).status;  // warm-up: page cache, first-touch
    for (int i = 0; i < a.runs && status == 0; ++i) {
      Sample s = run_once(c.argv);
      status = s.status;
      wall.push_back(s.wall_ms);
      rss.push_back(s.rss_mb);
    }
    nlohmann::json row = {{"class", c.klass}, {"command", joined(c.argv)}};
    if (status != 0 || wall.empty()) {
      row["error"] = "exit status " + std::to_string(status);
    } else {
      row["wall_ms"] = {{"median", median(wall)},
                        {"max", *std::max_element(wall.begin(), wall.end())}};
      row["max_rss_mb"] = {{"median", median(rss)},
                           {"max", *std::max_element(rss.begin(), rss.end())}};
      if (c.klass == "no-model") {
        worst_ms = std::max(worst_ms, median(wall));
        worst_mb = std::max(worst_mb, median(rss));
        if (c.argv.size() == 2 && c.argv[1] == "--version")
          version_ms = median(wall), version_mb = median(rss);
      }
      if (c.klass == "model" && c.argv[0] == socnav) {
        row["extra_over_version"] = {{"wall_ms", median(wall) - version_ms},
                                     {"max_rss_mb", median(rss) - version_mb}};
      }
    }
    rows.push_back(row);
  }
  std::error_code ec;
  fs::remove_all(tmp, ec);
  nlohmann::json out = {
      {"runs", a.runs},
      {"cases", rows},
      {"no_model_worst_median", {{"wall_ms", worst_ms}, {"max_rss_mb", worst_mb}}},
      {"targets", {{"wall_ms", 50}, {"max_rss_mb", 40}}},
  };
  std::printf("%s\n", out.dump(2).c_str());
  for (const auto& row : rows)
    if (row.contains("error")) return 1;
  return 0;
}

BenchRegistrar reg("startup", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("startup", "Start-up wall time and peak memory per command class");
  cmd->add_option("--runs", args->runs, "Timed runs per command; medians are reported")
      ->transform(IntRange(1, 1000))
      ->capture_default_str();
  cmd->add_option("--scenario", args->scenario, "Scenario for the validate and run cases")
      ->capture_default_str();
  cmd->add_option("--binary", args->binary,
                  "The socnav to measure (default: the one next to "
                  "this program), e.g. an older build to compare");
  cmd->add_flag("--skip-model", args->skip_model, "Only the commands that need no model");
  return [args] { return run(*args); };
});

}  // namespace
}  // namespace socnav::cli
