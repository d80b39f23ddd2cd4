#include "sim/sweep.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "eval/metrics.h"
#include "common/input_error.h"
#include "sim/core/shortest_path.h"
#include "sim/episode_output.h"
#include "sim/results_db.h"

namespace socnav::sim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void append_number(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  if (std::string(buf) == "-0.000") std::snprintf(buf, sizeof buf, "0.000");
  out += buf;
}

// "[a,b,...]" with append_number's rounding.
void append_numbers(std::string& out, std::initializer_list<double> values) {
  out += "[";
  bool first = true;
  for (double v : values) {
    if (!first) out += ",";
    first = false;
    append_number(out, v);
  }
  out += "]";
}

// Everything episodes of one (scenario file, variation) share: the materialised scenario, its
// shortest path (l*, computed once by whichever worker needs it first) and its map JSON.
struct ScenarioEntry {
  std::shared_ptr<const scenarios::Scenario> scenario;  // null when it failed to load
  std::string error;
  std::string map;
  std::once_flag reference_once;
  double reference_length = 0;
  std::vector<Vec2> reference_path;
};

struct Job {
  long index = 0;
  const scenarios::EpisodeSpec* spec = nullptr;
  ScenarioEntry* entry = nullptr;
  std::string config_hash;
};

eval::EpisodeRecord run_job(const Job& job, const SweepOptions& o, double prep_share_ms) {
  auto t0 = Clock::now();
  const scenarios::EpisodeSpec& spec = *job.spec;
  eval::EpisodeRecord r;
  r.index = job.index;
  r.key = spec.key();
  r.config_hash = job.config_hash;
  r.scenario = spec.scenario_name;
  r.scenario_file = spec.scenario_file;
  r.variation = spec.variation;
  r.seed = spec.seed;
  r.policy = spec.policy;
  ScenarioEntry& entry = *job.entry;
  if (!entry.scenario) {
    r.status = "failed";
    r.error = entry.error;
    r.setup_ms = prep_share_ms + ms_since(t0);
    return r;
  }
  try {
    const scenarios::Scenario& scenario = *entry.scenario;
    RunOptions run;
    run.policy = spec.policy;
    run.seed = spec.seed;
    run.max_time = o.max_time;
    run.planner = o.planner;
    run.model = o.model;
    if (o.make_renderer) run.render_frame = o.make_renderer(spec.seed);
    r.setup_ms = prep_share_ms + ms_since(t0);
    EpisodeResult result = run_episode(scenario, run);
    r.wall_ms = result.wall_ms;

    auto t1 = Clock::now();
    std::call_once(entry.reference_once, [&] {
      entry.reference_path = shortest_path(scenario.map, scenario.robot.start.position(),
                                           scenario.robot.goal, scenario.robot.radius);
      entry.reference_length = entry.reference_path.empty() ? INFINITY : 0.0;
      for (size_t i = 1; i < entry.reference_path.size(); ++i)
        entry.reference_length += (entry.reference_path[i] - entry.reference_path[i - 1]).norm();
    });
    eval::EpisodeInfo info = episode_info(scenario);
    if (o.max_time > 0) info.time_limit = o.max_time;
    info.reference_path_length = entry.reference_length;
    info.reference_path = entry.reference_path;
    r.metrics = eval::compute_metrics(result.log, info, o.metrics_profile);
    r.metrics_ms = ms_since(t1);
    for (const auto& d : result.log.decisions)
      if (d.plan_status == agents::to_string(agents::PlanStatus::kTimeoutStop)) ++r.plan_timeouts;
    r.outcome = to_string(result.log.outcome);
    r.steps = static_cast<long>(result.log.steps.size());
    r.sim_time = result.log.steps.empty() ? 0.0 : result.log.steps.back().t;
    long every = std::max(1L, std::lround(o.trajectory_dt / scenario.physics_dt));
    r.trajectory = trajectory_json(result.log, scenario.robot, every);
  } catch (const std::exception& e) {
    r.status = "failed";
    r.error = e.what();
    r.metrics.clear();
    r.trajectory.clear();
    r.outcome.clear();
  } catch (...) {
    r.status = "failed";
    r.error = "unknown exception";
  }
  return r;
}

std::map<std::string, std::string> sweep_meta(const scenarios::Suite& suite,
                                              const SweepOptions& o) {
  return {{"suite", suite.name},
          {"suite_file", suite.source_file},
          {"metrics_profile", o.metrics_profile},
          {"socnav_version", socnav_version()},
          {"suite_episodes", std::to_string(suite.episodes.size())},
          {"shard", std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count)},
          {"trajectory_dt", std::to_string(o.trajectory_dt)},
          {"max_time", std::to_string(o.max_time)},
          {"planner", o.planner},
          {"model", o.model.model_dir},  // empty: the embedded default
          {"endpoint", o.model.endpoint},
          {"api_model", o.model.api_model}};
}

void validate(const SweepOptions& o) {
  if (o.jobs < 1 || o.jobs > 256) throw std::invalid_argument("-j must be between 1 and 256");
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count)
    throw std::invalid_argument("--shard I/N needs 0 <= I < N (got " +
                                std::to_string(o.shard_index) + "/" +
                                std::to_string(o.shard_count) + ")");
  if (!(o.trajectory_dt > 0)) throw std::invalid_argument("trajectory dt must be > 0");
  // The cap a scenario's time_limit has (scenarios/loader.cpp): a larger or non-finite limit on
  // a scenario that never ends early would run, and grow its log, for days.
  if (!(o.max_time >= 0 && o.max_time <= scenarios::kMaxEpisodeTime))
    throw std::invalid_argument("--max-time must be between 0 (the scenario's) and " +
                                std::to_string(static_cast<int>(scenarios::kMaxEpisodeTime)) + " s, got " +
                                std::to_string(o.max_time));
  if (o.retry_failed && !o.resume) throw std::invalid_argument("--retry-failed needs --resume");
  eval::metric_profile(o.metrics_profile);  // throws listing the known profiles
}

}  // namespace

std::string trajectory_json(const EpisodeLog& log, const scenarios::RobotSpec& robot, long every) {
  const Pose2& start = robot.start;
  const Vec2& goal = robot.goal;
  double robot_radius = robot.radius, goal_radius = robot.goal_radius;
  std::vector<size_t> picks;
  for (size_t i = 0; i < log.steps.size(); i += static_cast<size_t>(every)) picks.push_back(i);
  if (!log.steps.empty() && picks.back() != log.steps.size() - 1)
    picks.push_back(log.steps.size() - 1);
  std::string out = "{\"dt\":";
  append_number(out, log.dt * static_cast<double>(every));
  out += ",\"robot_radius\":";
  append_number(out, robot_radius);
  out += ",\"goal\":";
  append_numbers(out, {goal.x(), goal.y()});
  out += ",\"goal_radius\":";
  append_number(out, goal_radius);
  out += ",\"start\":[";
  append_number(out, start.x);
  out += ",";
  append_number(out, start.y);
  out += ",";
  append_number(out, start.theta);
  out += "],\"t\":[";
  for (size_t j = 0; j < picks.size(); ++j) {
    if (j) out += ",";
    append_number(out, log.steps[picks[j]].t);
  }
  out += "],\"robot\":[";
  for (size_t j = 0; j < picks.size(); ++j) {
    const auto& r = log.steps[picks[j]].robot;
    out += j ? "," : "";
    append_numbers(out, {r.pose.x, r.pose.y, r.pose.theta, r.v, r.w});
  }
  out += "],\"people_radius\":[";
  for (size_t k = 0; k < log.attributes.size(); ++k) {
    if (k) out += ",";
    append_number(out, log.attributes[k].radius);
  }
  out += "],\"people\":[";
  size_t n = log.steps.empty() ? 0 : log.steps.front().people.size();
  for (size_t k = 0; k < n; ++k) {
    out += k ? ",[" : "[";
    for (size_t j = 0; j < picks.size(); ++j) {
      if (j) out += ",";
      const auto& people = log.steps[picks[j]].people;
      if (k >= people.size() || !people[k].active) {
        out += "null";
        continue;
      }
      const auto& p = people[k];
      append_numbers(out, {p.position.x(), p.position.y(), p.velocity.x(), p.velocity.y(),
                           p.heading, static_cast<double>(p.group)});
    }
    out += "]";
  }
  out += "]}";
  return out;
}

std::string map_json(const scenarios::Scenario& s) {
  std::string out = "{\"walls\":[";
  bool first = true;
  for (const auto& seg : s.map.collision_segments()) {
    out += first ? "[" : ",[";
    first = false;
    append_number(out, seg.a.x());
    out += ",";
    append_number(out, seg.a.y());
    out += ",";
    append_number(out, seg.b.x());
    out += ",";
    append_number(out, seg.b.y());
    out += "]";
  }
  out += "],\"start\":[";
  append_number(out, s.robot.start.x);
  out += ",";
  append_number(out, s.robot.start.y);
  out += "],\"goal\":[";
  append_number(out, s.robot.goal.x());
  out += ",";
  append_number(out, s.robot.goal.y());
  out += "],\"goal_radius\":";
  append_number(out, s.robot.goal_radius);
  out += "}";
  return out;
}

void prepare_output_folder(const std::string& dir) {
  if (dir.empty()) throw std::invalid_argument("--out: expected a folder, got an empty path");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError({dir, 0, 0}, "--out: exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw InputError({dir, 0, 0}, "--out: cannot create the folder: " + ec.message());
  if (access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError({dir, 0, 0}, std::string("--out: folder is not writable: ") +
                                      std::strerror(errno));
}

std::string write_results_csv(const std::string& db_path, const std::string& csv_path) {
  write_file_atomic(csv_path, eval::results_csv(read_results(db_path)));
  return csv_path;
}

SweepSummary run_sweep(const scenarios::Suite& suite, const SweepOptions& o) {
  validate(o);
  auto start = Clock::now();
  // Two episodes with one key would store one row for two runs (and which one wins would
  // depend on -j): load_suite refuses such suites; suites built in code are checked here.
  const std::string collision = scenarios::first_duplicate_key(suite);
  if (!collision.empty()) throw InputError({suite.source_file, 0, 0}, collision);
  SweepSummary summary;
  summary.suite_episodes = static_cast<long>(suite.episodes.size());
  prepare_output_folder(o.out_dir);
  summary.db_path = (fs::path(o.out_dir) / kResultsFile).string();
  summary.csv_path = (fs::path(o.out_dir) / kResultsCsv).string();

  // The shard's episodes, their scenarios (loaded once per file and variation) and hashes.
  auto prep_start = Clock::now();
  std::map<std::pair<std::string, std::string>, std::unique_ptr<ScenarioEntry>> entries;
  std::vector<Job> jobs;
  for (size_t i = 0; i < suite.episodes.size(); ++i) {
    if (static_cast<int>(i % static_cast<size_t>(o.shard_count)) != o.shard_index) continue;
    const auto& spec = suite.episodes[i];
    auto& entry = entries[{spec.scenario_file, spec.variation}];
    if (!entry) {
      entry = std::make_unique<ScenarioEntry>();
      try {
        entry->scenario = std::make_shared<const scenarios::Scenario>(scenarios::materialise(spec));
        entry->map = map_json(*entry->scenario);
      } catch (const std::exception& e) {
        entry->error = e.what();
      }
    }
    Job job{static_cast<long>(i), &spec, entry.get(), ""};
    if (entry->scenario) job.config_hash = scenarios::config_hash(spec, *entry->scenario);
    jobs.push_back(job);
  }
  summary.shard_episodes = static_cast<long>(jobs.size());
  const double prep_share_ms = jobs.empty() ? 0 : ms_since(prep_start) / jobs.size();

  // The database: new, or resumed (same settings; stored episodes unchanged).
  const std::map<std::string, std::string> meta = sweep_meta(suite, o);
  // A file a killed creation left half-made holds nothing: both a fresh run and --resume
  // create the database again (ResultsDb::create replaces it).
  const bool stored_before =
      fs::exists(summary.db_path) && !ResultsDb::half_made(summary.db_path);
  ResultsDb db = o.resume && stored_before ? ResultsDb::open_for_append(summary.db_path)
                                           : ResultsDb::create(summary.db_path, meta);
  // What decides every episode's result must match, or the resumed table mixes two setups.
  const auto& stored_meta = db.meta();
  for (const char* k : kResultSettings) {
    const std::string& want = meta.at(k);
    const std::string have = stored_meta.count(k) ? stored_meta.at(k) : "";
    if (have != want)
      throw InputError({summary.db_path, 0, 0}, std::string("cannot resume: ") + k + " is '" +
                                                    have + "' in the database but '" + want +
                                                    "' now");
  }
  auto stored = db.stored_episodes();
  std::vector<Job> pending;
  long changed = 0;
  std::string changed_example;
  for (const auto& job : jobs) {
    auto it = stored.find(job.spec->key());
    if (it == stored.end()) {
      pending.push_back(job);
      continue;
    }
    const auto& [hash, status] = it->second;
    if (!hash.empty() && !job.config_hash.empty() && hash != job.config_hash) {
      ++changed;
      if (changed_example.empty()) changed_example = job.spec->key();
      continue;
    }
    if (status == "failed" && o.retry_failed) pending.push_back(job);
    else ++summary.already_stored;
  }
  if (changed > 0) {
    throw InputError({summary.db_path, 0, 0},
                     std::to_string(changed) + " stored episode(s) were run with another "
                     "configuration (e.g. '" + changed_example + "'): the scenario or suite "
                     "changed since; sweep into a new --out");
  }

  // Workers take the next pending episode; the database is written under one lock.
  std::atomic<size_t> next{0};
  std::mutex db_mutex;
  std::exception_ptr storage_error;
  std::atomic<bool> stop{false};
  std::vector<double> setup_ms, storage_ms, metrics_ms;
  long done = 0;
  auto worker = [&] {
    while (!stop) {
      size_t i = next++;
      if (i >= pending.size()) return;
      eval::EpisodeRecord record = run_job(pending[i], o, prep_share_ms);
      std::lock_guard<std::mutex> lock(db_mutex);
      if (stop) return;
      try {
        auto t = Clock::now();
        db.insert(record, pending[i].entry->map);
        storage_ms.push_back(ms_since(t));
      } catch (...) {
        storage_error = std::current_exception();
        stop = true;
        return;
      }
      setup_ms.push_back(record.setup_ms);
      metrics_ms.push_back(record.metrics_ms);
      summary.episode_ms_total += record.wall_ms;
      summary.metrics_ms_total += record.metrics_ms;
      ++summary.ran;
      if (!record.ok()) ++summary.failed;
      if (record.plan_timeouts > 0) ++summary.plan_timeout_episodes;
      ++done;
      if (o.on_progress) o.on_progress(done, static_cast<long>(pending.size()));
    }
  };
  if (o.on_start) o.on_start(static_cast<long>(pending.size()));
  int threads = static_cast<int>(std::min<size_t>(static_cast<size_t>(o.jobs), std::max<size_t>(1, pending.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (storage_error) std::rethrow_exception(storage_error);

  write_results_csv(summary.db_path, summary.csv_path);
  summary.setup_ms_median = median(setup_ms);
  summary.storage_ms_median = median(storage_ms);
  summary.metrics_ms_median = median(metrics_ms);
  summary.setup_ms_mean = mean(setup_ms);
  summary.storage_ms_mean = mean(storage_ms);
  summary.wall_s = ms_since(start) / 1000.0;
  return summary;
}

}  // namespace socnav::sim
