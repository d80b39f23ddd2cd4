// socnav bench startup: how long a command takes to start and how much memory it needs, per
// command class: commands that need neither the model nor the renderer (run in `socnav` itself)
// and model commands (handed to socnav-model, which loads libtorch, OSMesa and OpenCV;
// sim/cli/model_handoff.h). Each case is run --runs times (after one untimed warm-up) by fork +
// exec; wall time is measured around fork..wait4. Peak RSS comes from GNU time (/usr/bin/time
// -f %M), because wait4's ru_maxrss of a child forked from here counts this process's own pages
// (the kernel records the forked copy's high-water mark at exec); GNU time forks from a 2 MB
// process. /bin/true is the floor of the method. Prints JSON with medians.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "sim/cli/bench.h"
#include "sim/cli/model_handoff.h"
#include "sim/cli/option_ranges.h"
#include "sim/episode_output.h"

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
  std::string klass;  // "floor", "start", "job", "model"
  std::vector<std::string> argv;
};

struct Sample {
  double wall_ms = 0;
  double rss_mb = 0;
  int status = 0;
};

constexpr const char* kGnuTime = "/usr/bin/time";

// One fork + exec of argv with stdin/stdout/stderr on /dev/null, through GNU time, which writes
// the peak RSS (KiB) to `rss_file`.
Sample run_once(const std::vector<std::string>& argv, const std::string& rss_file) {
  std::vector<std::string> full = {kGnuTime, "-q", "-f", "%M", "-o", rss_file};
  full.insert(full.end(), argv.begin(), argv.end());
  std::vector<char*> c_argv;
  for (const auto& a : full) c_argv.push_back(const_cast<char*>(a.c_str()));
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
  if (waitpid(pid, &status, 0) != pid) throw std::runtime_error("bench startup: waitpid failed");
  Sample s;
  s.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  s.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::FILE* f = std::fopen(rss_file.c_str(), "r");
  long kib = -1;
  if (f) {
    if (std::fscanf(f, "%ld", &kib) != 1) kib = -1;
    std::fclose(f);
  }
  if (kib < 0 && s.status == 0)
    throw std::runtime_error("bench startup: " + std::string(kGnuTime) + " wrote no peak RSS");
  s.rss_mb = kib / 1024.0;
  return s;
}

nlohmann::json worst_json(const std::map<std::string, std::pair<double, double>>& worst) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [klass, value] : worst)
    out[klass] = {{"wall_ms", value.first}, {"max_rss_mb", value.second}};
  return out;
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
  if (access(kGnuTime, X_OK) != 0)
    throw UsageError(std::string(kGnuTime) +
                     " (GNU time, Debian package `time`) is needed to "
                     "measure peak memory: scripts/install-deps installs it");
  const fs::path tmp =
      fs::temp_directory_path() / ("socnav-bench-startup-" + std::to_string(getpid()));
  fs::create_directories(tmp);
  const std::string rss_file = (tmp / "rss").string();

  // "start": the program up to where a command would begin its work (--version, --help), for
  // every class of no-model command; the target applies to these. "job": small real commands,
  // start plus their own work (a 1 s episode, a resumed sweep, a report that draws its plots).
  std::vector<Case> cases = {{"floor", {"/bin/true"}}, {"start", {socnav, "--version"}}};
  for (std::vector<std::string> command : {std::vector<std::string>{"run"},
                                           {"sweep"},
                                           {"scenarios", "validate"},
                                           {"action", "parse"},
                                           {"compare"},
                                           {"report"},
                                           {"regress"},
                                           {"merge"},
                                           {"bench", "crowd"},
                                           {"bench", "plan"}}) {
    command.insert(command.begin(), socnav);
    command.push_back("--help");
    cases.push_back({"start", command});
  }
  cases.push_back({"job", {socnav, "action", "parse", "veer left slowly"}});
  if (fs::is_regular_file(a.scenario)) {
    const std::string sweep_dir = (tmp / "sweep").string();
    const std::string suite = (tmp / "suite.yaml").string();
    sim::write_file_atomic(suite, "format: socnav/suite@1\nname: bench_startup\nscenarios: [" +
                                      fs::absolute(a.scenario).string() +
                                      "]\nseeds: 1\npolicies: [goal-straight]\n");
    cases.push_back({"job", {socnav, "scenarios", "validate", a.scenario}});
    cases.push_back({"job",
                     {socnav, "run", a.scenario, "--policy", "goal-straight", "--max-time", "1",
                      "--out", (tmp / "run").string()}});
    // A fresh sweep each time would measure the episode; --resume finds it stored.
    cases.push_back(
        {"job", {socnav, "sweep", suite, "--max-time", "1", "--out", sweep_dir, "--resume"}});
    cases.push_back(
        {"job", {socnav, "report", sweep_dir, "--out", (tmp / "report.html").string()}});
    cases.push_back(
        {"job", {socnav, "bench", "crowd", "--people", "10", "--steps", "1", "--repeats", "1"}});
  } else {
    std::fprintf(stderr,
                 "socnav: warning: %s not found (run from the repository root, or "
                 "--scenario): its cases are skipped\n",
                 a.scenario.c_str());
  }
  if (!a.skip_model) {
    cases.push_back({"model", {socnav, "eval-model", "--help"}});  // hand-off + libtorch
    if (fs::is_regular_file(a.scenario))  // hand-off + OSMesa: the renderer lives there too
      cases.push_back(
          {"model",
           {socnav, "render", a.scenario, "--t", "0", "--out", (tmp / "frame.png").string()}});
    if (fs::is_regular_file(model)) cases.push_back({"model", {model, "--version"}});  // directly
  }

  nlohmann::json rows = nlohmann::json::array();
  double version_ms = 0, version_mb = 0;
  std::map<std::string, std::pair<double, double>> worst;  // class -> worst median ms, MB
  for (const auto& c : cases) {
    std::vector<double> wall, rss;
    int status = run_once(c.argv, rss_file).status;  // warm-up: page cache, first-touch
    for (int i = 0; i < a.runs && status == 0; ++i) {
      Sample s = run_once(c.argv, rss_file);
      status = s.status;
      wall.push_back(s.wall_ms);
      rss.push_back(s.rss_mb);
    }
    nlohmann::json row = {{"class", c.klass}, {"command", joined(c.argv)}};
    if (status != 0 || wall.empty()) {
      row["error"] = "exit status " + std::to_string(status);
    } else {
      const double ms = median(wall), mb = median(rss);
      row["wall_ms"] = {{"median", ms}, {"max", *std::max_element(wall.begin(), wall.end())}};
      row["max_rss_mb"] = {{"median", mb}, {"max", *std::max_element(rss.begin(), rss.end())}};
      auto& [worst_ms, worst_mb] = worst[c.klass];
      worst_ms = std::max(worst_ms, ms);
      worst_mb = std::max(worst_mb, mb);
      if (c.argv.size() == 2 && c.argv[1] == "--version") version_ms = ms, version_mb = mb;
      if (c.klass == "model" && c.argv[0] == socnav) {
        row["extra_over_version"] = {{"wall_ms", ms - version_ms}, {"max_rss_mb", mb - version_mb}};
      }
    }
    rows.push_back(row);
  }
  std::error_code ec;
  fs::remove_all(tmp, ec);
  nlohmann::json out = {
      {"runs", a.runs},
      {"cases", rows},
      {"worst_median", worst_json(worst)},
      {"targets", {{"start", {{"wall_ms", 50}, {"max_rss_mb", 40}}}}},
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
  cmd->add_flag("--skip-model", args->skip_model,
                "Only the commands socnav runs itself (no hand-off)");
  return [args] { return run(*args); };
});

}  // namespace
}  // namespace socnav::cli
