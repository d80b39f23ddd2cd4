// socnav slurm SUITE.yaml --out DIR --tasks N [--submit]: a sweep as a Slurm array job. Writes
// DIR/slurm/sweep.sbatch (array task K runs `socnav sweep --shard K/N --out DIR/shards/K
// --resume`) and DIR/slurm/merge.sbatch (`socnav merge` + `socnav report`, submitted with
// --dependency=afterok on the array); with --submit, submits them through sbatch. A rerun submits
// only the shards whose results.sqlite is missing or lacks some of the shard's episodes.
// socnav slurm status DIR: squeue/sacct state of the submitted jobs and per-shard progress.
// See docs/cluster.md.
#include <sys/wait.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>

#include "eval/metrics.h"
#include "scenarios/suite.h"
#include "sim/cli/command.h"
#include "sim/cli/option_ranges.h"
#include "common/input_error.h"
#include "common/outside_file.h"
#include "sim/results_db.h"
#include "sim/sweep.h"

namespace socnav::cli {
namespace {

namespace fs = std::filesystem;

struct SlurmArgs {
  std::string suite;
  std::string out;
  int tasks = 0;
  std::string partition;
  std::string time;
  int cpus = 1;
  bool submit = false;
  // Passed through to every shard's `socnav sweep`.
  std::string metrics_profile = eval::kDefaultProfile;
  double max_time = 0;
  std::string planner = agents::kDefaultPlanner;
  agents::ModelSettings model;
  std::string status_dir;  // slurm status DIR
};

// DIR/slurm/settings: what `status` needs to judge the shards (key=value lines).
constexpr const char* kSettingsFile = "settings";
constexpr const char* kJobsFile = "jobs";  // one line per submission: "array ID LIST" | "merge ID"

std::string quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./:=,+@%") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string absolute(const std::string& p) {
  return fs::weakly_canonical(fs::absolute(p)).string();
}

// The files socnav slurm keeps in DIR/slurm/ may have been edited or replaced by hand: read
// them as outside files (regular files only, size-capped), so a FIFO or folder there is one
// clear error instead of a hang.
std::string read_text(const fs::path& p) { return read_outside_file(p.string()); }

void write_text(const fs::path& p, const std::string& text, bool executable) {
  fs::path tmp = p;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  if (executable)
    fs::permissions(tmp, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add);
  fs::rename(tmp, p);
}

// Runs `command` through the shell; returns its exit code, stdout+stderr in `output`.
int run_command(const std::string& command, std::string* output) {
  output->clear();
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) output->append(buf, n);
  int rc = pclose(pipe);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

bool on_path(const std::string& program) {
  std::string out;
  return run_command("command -v " + program, &out) == 0;
}

std::string last_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  size_t nl = s.rfind('\n');
  return nl == std::string::npos ? s : s.substr(nl + 1);
}

std::string join(const std::vector<int>& v, const char* sep) {
  std::string s;
  for (int x : v) s += (s.empty() ? "" : sep) + std::to_string(x);
  return s;
}

// ---- shard completeness, from the shard's own results (as `sweep --resume` and merge see it)

struct ShardState {
  long expected = 0;  // episodes of the suite in this shard
  long stored = 0;    // of those, stored in DIR/shards/K/results.sqlite (ok or failed)
  long failed = 0;    // of the stored, failed
  bool exists = false;
  bool complete() const { return exists && stored == expected; }
};

fs::path shard_dir(const fs::path& out, int k) { return out / "shards" / std::to_string(k); }

ShardState shard_state(const scenarios::Suite& suite, int k, int n, const fs::path& out,
                       std::map<std::string, std::string>* meta = nullptr) {
  ShardState s;
  std::set<std::string> keys;
  for (size_t i = static_cast<size_t>(k); i < suite.episodes.size(); i += static_cast<size_t>(n))
    keys.insert(suite.episodes[i].key());
  s.expected = static_cast<long>(keys.size());
  fs::path db = shard_dir(out, k) / sim::kResultsFile;
  if (!fs::exists(db)) return s;
  s.exists = true;
  eval::ResultSet r = sim::read_results(db.string());
  const std::string want = std::to_string(k) + "/" + std::to_string(n);
  const std::string have = r.meta.count("shard") ? r.meta.at("shard") : "";
  if (have != want)
    throw InputError({db.string(), 0, 0}, "holds shard " + have + " but --tasks " +
                                              std::to_string(n) + " makes it shard " + want +
                                              ": keep the --tasks it was started with, or use a "
                                              "new --out");
  if (r.meta.count("suite") && r.meta.at("suite") != suite.name)
    throw InputError({db.string(), 0, 0}, "holds suite '" + r.meta.at("suite") + "', not '" +
                                              suite.name + "': use a new --out");
  for (const auto& e : r.episodes) {
    if (!keys.count(e.key)) continue;
    ++s.stored;
    if (!e.ok()) ++s.failed;
  }
  if (meta) *meta = r.meta;
  return s;
}

// Episodes in DIR/results.sqlite, or -1 when there is none.
long merged_episodes(const fs::path& out) {
  fs::path db = out / sim::kResultsFile;
  if (!fs::exists(db)) return -1;
  return static_cast<long>(sim::read_results(db.string()).episodes.size());
}

std::map<std::string, std::string> read_settings(const fs::path& slurm_dir) {
  std::map<std::string, std::string> kv;
  if (!fs::exists(slurm_dir / kSettingsFile)) return kv;
  std::istringstream in(read_text(slurm_dir / kSettingsFile));
  std::string line;
  while (std::getline(in, line)) {
    size_t eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return kv;
}

// (kind, job id, array list) of every earlier submission.
struct Submission {
  std::string kind, id, list;
};
std::vector<Submission> read_jobs(const fs::path& slurm_dir) {
  std::vector<Submission> jobs;
  if (!fs::exists(slurm_dir / kJobsFile)) return jobs;
  std::istringstream in(read_text(slurm_dir / kJobsFile));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    Submission s;
    if (ls >> s.kind >> s.id) {
      ls >> s.list;
      jobs.push_back(s);
    }
  }
  return jobs;
}

// Job ids (array base ids) of this user's jobs that Slurm still has queued or running.
std::set<std::string> active_job_ids() {
  std::string out;
  if (run_command("squeue -h --me -o %F", &out) != 0)
    throw UsageError("squeue failed: " + last_line(out));
  std::set<std::string> ids;
  std::istringstream in(out);
  std::string id;
  while (in >> id) ids.insert(id);
  return ids;
}

// ---- the job scripts

struct Paths {
  std::string socnav, suite, out, slurm, logs;
};

std::string sbatch_lines(const SlurmArgs& a) {
  std::string s;
  if (!a.partition.empty()) s += "#SBATCH --partition=" + a.partition + "\n";
  if (!a.time.empty()) s += "#SBATCH --time=" + a.time + "\n";
  return s;
}

std::string job_name(const std::string& suite_name) {
  std::string n;
  for (char c : suite_name)
    n += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return n;
}

std::string sweep_script(const SlurmArgs& a, const Paths& p, const std::string& suite_name) {
  const std::string n = std::to_string(a.tasks);
  std::string extra;
  if (a.metrics_profile != eval::kDefaultProfile)
    extra += " --metrics-profile " + quote(a.metrics_profile);
  if (a.max_time > 0) {
    std::ostringstream t;
    t.precision(17);
    t << a.max_time;
    extra += " --max-time " + t.str();
  }
  if (a.planner != agents::kDefaultPlanner) extra += " --planner " + quote(a.planner);
  if (!a.model.model_dir.empty()) extra += " --model " + quote(a.model.model_dir);
  if (!a.model.endpoint.empty()) extra += " --endpoint " + quote(a.model.endpoint);
  if (!a.model.api_model.empty()) extra += " --api-model " + quote(a.model.api_model);
  return "#!/bin/bash\n"
         "# The sweep of suite " +
         suite_name +
         " as a Slurm array job, written by `socnav slurm`"
         " (edit freely:\n"
         "# a rerun of `socnav slurm` keeps an edited script). Array task K runs shard K of " +
         n +
         " into\n"
         "# OUT/shards/K; --resume makes a resubmitted task continue a killed shard. `socnav "
         "slurm\n"
         "# --submit` passes --array with only the shards still to run, overriding the line "
         "below.\n"
         "#SBATCH --job-name=socnav-" +
         job_name(suite_name) +
         "\n"
         "#SBATCH --array=0-" +
         std::to_string(a.tasks - 1) +
         "\n"
         "#SBATCH --cpus-per-task=" +
         std::to_string(a.cpus) + "\n" + sbatch_lines(a) + "#SBATCH --output=" + p.logs +
         "/sweep-%A_%a.out\n"
         "set -euo pipefail\n"
         "SOCNAV=" +
         quote(p.socnav) +
         "\n"
         "SUITE=" +
         quote(p.suite) +
         "\n"
         "OUT=" +
         quote(p.out) +
         "\n"
         "TASKS=" +
         n +
         "\n"
         "K=${SLURM_ARRAY_TASK_ID:?submit this script with sbatch --array}\n"
         "exec \"$SOCNAV\" sweep \"$SUITE\" --shard \"$K/$TASKS\" --out \"$OUT/shards/$K\" "
         "--resume \\\n"
         "  -j \"${SLURM_CPUS_PER_TASK:-1}\"" +
         extra + "\n";
}

std::string merge_script(const SlurmArgs& a, const Paths& p, const std::string& suite_name) {
  return "#!/bin/bash\n"
         "# Merges the " +
         std::to_string(a.tasks) + " shards of suite " + suite_name +
         " into OUT/results.sqlite and OUT/results.csv and\n"
         "# writes OUT/report.html. Written by `socnav slurm` (edit freely), which submits it "
         "with\n"
         "# --dependency=afterok:<the array job>, so it runs once every shard has succeeded.\n"
         "#SBATCH --job-name=socnav-merge-" +
         job_name(suite_name) +
         "\n"
         "#SBATCH --cpus-per-task=1\n" +
         sbatch_lines(a) +
         "#SBATCH --kill-on-invalid-dep=yes\n"
         "#SBATCH --output=" +
         p.logs +
         "/merge-%j.out\n"
         "set -euo pipefail\n"
         "SOCNAV=" +
         quote(p.socnav) +
         "\n"
         "OUT=" +
         quote(p.out) +
         "\n"
         "# socnav merge refuses an existing output: a rerun replaces the previous merge.\n"
         "rm -f \"$OUT/results.sqlite\" \"$OUT/results.sqlite-wal\" \"$OUT/results.sqlite-shm\" "
         "\"$OUT/results.csv\"\n"
         "\"$SOCNAV\" merge --out \"$OUT\" \"$OUT\"/shards/{0.." +
         std::to_string(a.tasks - 1) +
         "}\n"
         "\"$SOCNAV\" report \"$OUT\" -o \"$OUT/report.html\"\n";
}

// Writes `text` unless the file exists with other contents (the user's edit wins).
void write_script(const fs::path& path, const std::string& text) {
  if (fs::exists(path)) {
    if (read_text(path) == text) return;
    std::fprintf(stderr,
                 "socnav: note: %s differs from what socnav slurm writes: kept as it is "
                 "(delete it to get the generated one)\n",
                 path.c_str());
    return;
  }
  write_text(path, text, true);
}

void validate(const SlurmArgs& a) {
  if (a.tasks < 1) throw UsageError("--tasks must be at least 1, got " + std::to_string(a.tasks));
  if (a.cpus < 1) throw UsageError("--cpus must be at least 1, got " + std::to_string(a.cpus));
  // Slurm's --time formats: MIN, MIN:SEC, H:MIN:SEC, D-H, D-H:MIN, D-H:MIN:SEC.
  static const std::regex time_re(R"(^(\d+|\d+:\d+|\d+:\d+:\d+|\d+-\d+(:\d+){0,2})$)");
  if (!a.time.empty() && !std::regex_match(a.time, time_re))
    throw UsageError("--time expects a Slurm time limit (MIN, H:MM:SS or D-HH:MM:SS), got '" +
                     a.time + "'");
  if (a.partition.find_first_of(" \t\n'\"\\$`") != std::string::npos)
    throw UsageError("--partition '" + a.partition + "' is not a partition name");
  if (a.max_time < 0) throw UsageError("--max-time must be >= 0");
  eval::metric_profile(a.metrics_profile);  // throws listing the known profiles
}

// The sweep settings a shard's database was started with must be the ones asked for now, or the
// resumed task would stop at `cannot resume`: say so here instead.
void check_resumable(const std::map<std::string, std::string>& meta, const SlurmArgs& a,
                     const std::string& db) {
  const std::map<std::string, std::string> want = {{"metrics_profile", a.metrics_profile},
                                                   {"max_time", std::to_string(a.max_time)},
                                                   {"planner", a.planner},
                                                   {"model", a.model.model_dir},
                                                   {"endpoint", a.model.endpoint},
                                                   {"api_model", a.model.api_model}};
  for (const auto& [k, v] : want) {
    const std::string have = meta.count(k) ? meta.at(k) : "";
    if (have != v)
      throw InputError({db, 0, 0}, k + " is '" + have + "' in this shard but '" + v +
                                       "' now: rerun with the same sweep options, or use a new "
                                       "--out");
  }
}

std::string sbatch(const std::string& args, const char* what) {
  std::string out;
  int rc = run_command("sbatch --parsable " + args, &out);
  std::string id = last_line(out);
  id = id.substr(0, id.find(';'));  // "ID;CLUSTER" on multi-cluster setups
  if (rc != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw UsageError(std::string("sbatch refused the ") + what + ": " + last_line(out));
  return id;
}

int run(SlurmArgs a) {
  validate(a);
  scenarios::Suite suite = scenarios::load_suite(a.suite);
  if (static_cast<size_t>(a.tasks) > suite.episodes.size())
    throw UsageError("--tasks " + std::to_string(a.tasks) + " is more than the suite's " +
                     std::to_string(suite.episodes.size()) + " episodes");
  Paths p;
  p.socnav = fs::read_symlink("/proc/self/exe").string();
  p.suite = absolute(a.suite);
  p.out = absolute(a.out);
  p.slurm = (fs::path(p.out) / "slurm").string();
  p.logs = (fs::path(p.slurm) / "logs").string();
  if (!a.model.model_dir.empty()) a.model.model_dir = absolute(a.model.model_dir);

  // Shards of this folder still queued or running must not be submitted twice.
  std::vector<Submission> earlier = read_jobs(p.slurm);
  if (a.submit) {
    if (!on_path("sbatch") || !on_path("squeue"))
      throw UsageError(
          "--submit needs Slurm's sbatch and squeue on PATH (without --submit, "
          "socnav slurm only writes the job scripts)");
    std::set<std::string> active = active_job_ids();
    for (const auto& j : earlier)
      if (active.count(j.id))
        throw UsageError("job " + j.id + " (" + j.kind + ") of an earlier submission for " + p.out +
                         " is still queued or running: wait for it (socnav slurm status " +
                         quote(p.out) + ") or scancel " + j.id);
  }
  // What is done: every shard judged from its own results database.
  const fs::path out(p.out);
  std::vector<int> todo;
  long stored = 0, failed = 0;
  for (int k = 0; k < a.tasks; ++k) {
    std::map<std::string, std::string> meta;
    ShardState s = shard_state(suite, k, a.tasks, out, &meta);
    if (s.exists) check_resumable(meta, a, (shard_dir(out, k) / sim::kResultsFile).string());
    stored += s.stored;
    failed += s.failed;
    if (!s.complete()) todo.push_back(k);
  }

  fs::create_directories(p.logs);
  write_text(fs::path(p.slurm) / kSettingsFile,
             "suite=" + p.suite + "\ntasks=" + std::to_string(a.tasks) + "\n", false);
  const fs::path sweep_sh = fs::path(p.slurm) / "sweep.sbatch";
  const fs::path merge_sh = fs::path(p.slurm) / "merge.sbatch";
  write_script(sweep_sh, sweep_script(a, p, suite.name));
  write_script(merge_sh, merge_script(a, p, suite.name));

  const long merged = merged_episodes(out);
  const bool merge_done = todo.empty() && merged == static_cast<long>(suite.episodes.size());
  std::printf("suite %s: %zu episodes in %d shards; %ld stored (%ld failed); shards to run: %s\n",
              suite.name.c_str(), suite.episodes.size(), a.tasks, stored, failed,
              todo.empty() ? "none" : join(todo, ",").c_str());
  std::printf("scripts: %s, %s\n", sweep_sh.c_str(), merge_sh.c_str());
  if (merge_done) {
    std::printf("nothing to submit: every shard and the merged %s are complete\n",
                (out / sim::kResultsFile).c_str());
    return 0;
  }
  const std::string array = todo.empty() ? "" : "--array=" + join(todo, ",");
  if (!a.submit) {
    if (!todo.empty())
      std::printf(
          "submit with --submit, or by hand:\n  id=$(sbatch --parsable %s %s)\n"
          "  sbatch --dependency=afterok:$id %s\n",
          array.c_str(), quote(sweep_sh.string()).c_str(), quote(merge_sh.string()).c_str());
    else
      std::printf("submit with --submit, or by hand:\n  sbatch %s\n",
                  quote(merge_sh.string()).c_str());
    return 0;
  }
  std::ofstream jobs(fs::path(p.slurm) / kJobsFile, std::ios::app);
  std::string array_id;
  if (!todo.empty()) {
    array_id = sbatch(array + " " + quote(sweep_sh.string()), "array job");
    jobs << "array " << array_id << " " << join(todo, ",") << "\n" << std::flush;
    std::printf("submitted array job %s (shards %s)\n", array_id.c_str(), join(todo, ",").c_str());
  }
  const std::string after = array_id.empty() ? "" : "--dependency=afterok:" + array_id + " ";
  std::string merge_id = sbatch(after + quote(merge_sh.string()), "merge job");
  jobs << "merge " << merge_id << "\n";
  std::printf("submitted merge job %s%s\nprogress: socnav slurm status %s\n", merge_id.c_str(),
              array_id.empty() ? "" : (" (afterok:" + array_id + ")").c_str(),
              quote(p.out).c_str());
  return 0;
}

int status(const std::string& dir) {
  const fs::path out = absolute(dir);
  const fs::path slurm = out / "slurm";
  auto settings = read_settings(slurm);
  if (!settings.count("suite") || !settings.count("tasks"))
    throw UsageError(out.string() + " was not set up by socnav slurm (no " +
                     (slurm / kSettingsFile).string() + ")");
  scenarios::Suite suite = scenarios::load_suite(settings.at("suite"));
  const int n = std::stoi(settings.at("tasks"));
  std::vector<Submission> jobs = read_jobs(slurm);

  std::printf("%s: suite %s, %zu episodes in %d shards\n", out.c_str(), suite.name.c_str(),
              suite.episodes.size(), n);
  if (jobs.empty()) {
    std::printf("jobs: none submitted yet\n");
  } else {
    std::string ids;
    for (const auto& j : jobs) ids += (ids.empty() ? "" : ",") + j.id;
    std::printf("jobs submitted: ");
    for (const auto& j : jobs)
      std::printf("%s %s%s%s; ", j.kind.c_str(), j.id.c_str(), j.list.empty() ? "" : " shards ",
                  j.list.c_str());
    std::printf("\n");
    std::set<std::string> mine;
    for (const auto& j : jobs) mine.insert(j.id);
    std::string text;
    if (run_command("squeue -h -r --me -o '%F|%i|%j|%T|%M|%R'", &text) == 0) {
      std::istringstream in(text);
      std::string line, rows;
      while (std::getline(in, line)) {
        if (!mine.count(line.substr(0, line.find('|')))) continue;
        std::string rest = line.substr(line.find('|') + 1);
        for (auto& c : rest)
          if (c == '|') c = ' ';
        rows += "  " + rest + "\n";
      }
      std::printf("squeue (JOBID NAME STATE TIME REASON):\n%s",
                  rows.empty() ? "  none queued or running\n" : rows.c_str());
    } else {
      std::printf("squeue: %s\n", last_line(text).c_str());
    }
    if (run_command("sacct -n -X -P -j " + ids + " -o JobID,JobName,State,ExitCode,Elapsed",
                    &text) == 0) {
      for (auto& c : text)
        if (c == '|') c = ' ';
      std::printf("sacct (JOBID NAME STATE EXIT ELAPSED):\n");
      std::istringstream in(text);
      std::string line;
      while (std::getline(in, line)) std::printf("  %s\n", line.c_str());
    } else {
      std::printf("sacct: %s\n", last_line(text).c_str());
    }
  }
  long complete = 0;
  std::printf("shards:\n");
  for (int k = 0; k < n; ++k) {
    ShardState s;
    try {
      s = shard_state(suite, k, n, out);
    } catch (const std::exception& e) {  // e.g. a running shard's WAL seen from another host
      std::printf("  %d  unreadable: %s\n", k, e.what());
      continue;
    }
    if (s.complete()) ++complete;
    std::printf("  %d  %ld/%ld episodes%s  %s\n", k, s.stored, s.expected,
                s.failed ? (" (" + std::to_string(s.failed) + " failed)").c_str() : "",
                s.complete() ? "complete"
                : s.exists   ? "incomplete"
                             : "not started");
  }
  long merged = -1;
  try {
    merged = merged_episodes(out);
  } catch (const std::exception& e) {
    std::printf("merged results unreadable: %s\n", e.what());
  }
  std::printf("%ld/%d shards complete; merged: %s\n", complete, n,
              merged < 0 ? "not yet"
                         : (std::to_string(merged) + "/" + std::to_string(suite.episodes.size()) +
                            " episodes in " + (out / sim::kResultsFile).string())
                               .c_str());
  return 0;
}

CommandRegistrar reg("slurm", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<SlurmArgs>();
  auto* cmd =
      app.add_subcommand("slurm",
                         "Write (and --submit) a sweep as a Slurm array job plus a merge job; "
                         "'slurm status DIR' shows its progress");
  auto* suite_opt = cmd->add_option("suite", a->suite, "Suite YAML file");
  auto* out_opt = cmd->add_option("--out", a->out,
                                  "Output folder (shards/K, slurm/ job scripts, "
                                  "merged results)");
  auto* tasks_opt = cmd->add_option("--tasks", a->tasks, "Array tasks = shards");
  tasks_opt->transform(IntRange(1, 1000000));
  cmd->add_option("--partition", a->partition, "Slurm partition (default: the cluster's)");
  cmd->add_option("--time", a->time, "Time limit per task, Slurm format (e.g. 30, 2:00:00)");
  cmd->add_option("--cpus", a->cpus, "CPUs per task (the sweep's -j)")
      ->transform(IntRange(1, 256))
      ->capture_default_str();
  cmd->add_flag("--submit", a->submit,
                "Submit through sbatch (only missing or incomplete "
                "shards)");
  cmd->add_option("--metrics-profile", a->metrics_profile, "Passed to socnav sweep")
      ->capture_default_str();
  cmd->add_option("--max-time", a->max_time, "Passed to socnav sweep")
      ->check(RealRange(0, scenarios::kMaxEpisodeTime));
  cmd->add_option("--planner", a->planner, "Passed to socnav sweep")->capture_default_str();
  add_model_options(cmd, &a->model, " (passed to socnav sweep; --model made absolute)");
  auto* status_cmd = cmd->add_subcommand("status", "squeue/sacct state and per-shard progress");
  status_cmd->add_option("dir", a->status_dir, "Folder given to socnav slurm --out")->required();
  return [a, status_cmd, suite_opt, out_opt, tasks_opt] {
    if (status_cmd->parsed()) return status(a->status_dir);
    if (!suite_opt->count() || !out_opt->count() || !tasks_opt->count())
      throw UsageError("slurm needs SUITE.yaml, --out DIR and --tasks N (or: slurm status DIR)");
    return run(*a);
  };
});

}  // namespace
}  // namespace socnav::cli
