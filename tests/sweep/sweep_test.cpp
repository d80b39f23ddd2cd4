// Sweeps end to end on a small inline suite: storage of every episode (failures included),
// -j 1 == -j 2, shards + merge == one run, a sweep killed with SIGKILL and resumed == an
// uninterrupted one, stale configurations refused, broken databases and baselines rejected
// with exit 2, regress catching an injected regression, and the HTML report.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "eval/regress.h"
#include "eval/report.h"
#include "common/input_error.h"
#include "sim/results_db.h"
#include "sim/sweep.h"

namespace socnav {
namespace {

namespace fs = std::filesystem;

const char* kScenario = R"yaml(format: socnav/scenario@1
name: short_corridor
description: A person walks past the robot in a 7 m corridor (sweep tests).
map:
  walls:
    - [[0, -1.5], [7, -1.5]]
    - [[0, 1.5], [7, 1.5]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [6.0, 0.0]
  goal_radius: 0.3
  radius: 0.3
  max_speed: 1.0
crowd:
  model: simple
  people:
    - start: [6.5, 0.9]
      behaviour:
        type: waypoints
        waypoints: [[0.5, 0.9]]
time_limit: 12
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
)yaml";

// A fresh folder per test with the scenario and a suite of `seeds` x 2 policies.
struct Workspace {
  fs::path dir;
  explicit Workspace(int seeds = 3) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          ("socnav_sweep_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    write("short_corridor.yaml", kScenario);
    write("suite.yaml", "format: socnav/suite@1\nname: sweep_test\nscenarios: "
                        "[short_corridor.yaml]\nseeds: " + std::to_string(seeds) +
                        "\npolicies: [goal-straight, stop]\n");
  }
  ~Workspace() { fs::remove_all(dir); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
  }
  std::string path(const std::string& name) const { return (dir / name).string(); }
  // The suite plus one episode whose policy does not exist: it throws when it runs.
  scenarios::Suite suite(bool with_failure = true) const {
    scenarios::Suite s = scenarios::load_suite(path("suite.yaml"));
    if (with_failure) {
      scenarios::EpisodeSpec bad = s.episodes.front();
      bad.policy = "no-such-policy";
      s.episodes.push_back(bad);
    }
    return s;
  }
};

// The straight planner: these tests are about the sweep machinery, and the OMPL planner's
// wall-clock budget could turn a plan into a safe stop on a loaded machine.
sim::SweepOptions options(const std::string& out, int jobs) {
  sim::SweepOptions o;
  o.out_dir = out;
  o.jobs = jobs;
  o.planner = "straight";
  return o;
}

// Everything deterministic in a results database, in index order (no wall-clock columns).
std::string dump(const std::string& dir) {
  eval::ResultSet r = sim::read_results(dir, true);
  std::ostringstream out;
  out.precision(17);
  for (const auto& e : r.episodes) {
    out << e.index << "|" << e.key << "|" << e.config_hash << "|" << e.status << "|" << e.outcome
        << "|" << e.error << "|" << e.steps << "|" << e.sim_time << "|" << e.trajectory << "\n";
    for (const auto& [n, v] : e.metrics) out << "  " << n << "=" << v << "\n";
  }
  for (const auto& [k, m] : r.maps) out << k.first << "|" << k.second << "|" << m << "\n";
  return out.str();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

long count_rows(const std::string& db_path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return -1;
  }
  sqlite3_busy_timeout(db, 2000);
  long n = -1;
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM episodes", -1, &s, nullptr) == SQLITE_OK &&
      sqlite3_step(s) == SQLITE_ROW)
    n = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  sqlite3_close(db);
  return n;
}

void sql(const std::string& db_path, const std::string& statement) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, statement.c_str(), nullptr, nullptr, &err), SQLITE_OK)
      << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

// Runs the socnav binary; returns its exit code and fills `output` (stdout + stderr).
int socnav_cli(const std::string& args, std::string* output) {
  std::string bin = std::string(SOCNAV_BINARY_DIR) + "/socnav";
  if (!fs::exists(bin)) {
    ADD_FAILURE() << bin << " not built: build the socnav target before test_sweep";
    return -1;
  }
  std::string log = (fs::temp_directory_path() / ("socnav_cli_" + std::to_string(getpid()))).string();
  int rc = std::system((bin + " " + args + " > " + log + " 2>&1").c_str());
  *output = read_file(log);
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(Sweep, StoresEveryEpisodeAndRecordsFailures) {
  Workspace w;
  sim::SweepSummary s = sim::run_sweep(w.suite(), options(w.path("out"), 2));
  EXPECT_EQ(s.ran, 7);
  EXPECT_EQ(s.failed, 1);
  eval::ResultSet r = sim::read_results(w.path("out"));
  ASSERT_EQ(r.episodes.size(), 7u);
  for (size_t i = 0; i < r.episodes.size(); ++i) EXPECT_EQ(r.episodes[i].index, static_cast<long>(i));
  const auto& failed = r.episodes.back();
  EXPECT_EQ(failed.status, "failed");
  EXPECT_NE(failed.error.find("no-such-policy"), std::string::npos) << failed.error;
  EXPECT_TRUE(failed.metrics.empty());
  for (size_t i = 0; i + 1 < r.episodes.size(); ++i) {
    const auto& e = r.episodes[i];
    EXPECT_TRUE(e.ok()) << e.error;
    EXPECT_FALSE(e.config_hash.empty());
    EXPECT_GT(e.steps, 0);
    EXPECT_EQ(e.metrics.size(), eval::metric_profile("socnav").outputs.size());
    EXPECT_FALSE(std::isnan(eval::metric(e.metrics, "shortest_path_length")));
  }
  EXPECT_EQ(r.meta.at("metrics_profile"), "socnav");
  // results.csv: a header and one row per episode, the failure included.
  std::string csv = read_file(s.csv_path);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 8);
  EXPECT_NE(csv.find("no-such-policy"), std::string::npos);
  // WAL journal.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(s.db_path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(db);
  // A second sweep into the same folder without --resume is refused.
  EXPECT_THROW(sim::run_sweep(w.suite(), options(w.path("out"), 1)), InputError);
}

TEST(Sweep, OneAndTwoWorkersGiveIdenticalResults) {
  Workspace w;
  sim::run_sweep(w.suite(), options(w.path("j1"), 1));
  sim::run_sweep(w.suite(), options(w.path("j2"), 2));
  EXPECT_EQ(dump(w.path("j1")), dump(w.path("j2")));
  EXPECT_EQ(read_file(w.path("j1/results.csv")), read_file(w.path("j2/results.csv")));
}

// Issue 18's settings (a noisy detector, latency, the safety layer) draw nothing from
// scheduling: one and two workers store the same bytes.
TEST(Sweep, RealismSettingsGiveIdenticalResultsOnAnyWorkerCount) {
  Workspace w;
  std::string noisy = kScenario;
  noisy.replace(noisy.find("name: short_corridor"), 20, "name: noisy_corridor");
  noisy.insert(noisy.find("  max_speed: 1.0"),
               "  perception: {position_noise: 0.1, velocity_noise: 0.1, miss_rate: 0.2, "
               "id_switch_rate: 0.1}\n");
  w.write("noisy_corridor.yaml", noisy);
  w.write("realism.yaml",
          "format: socnav/suite@1\nname: realism\nscenarios: [short_corridor.yaml, "
          "noisy_corridor.yaml]\nseeds: 2\npolicies: [oracle, goal-straight]\n"
          "vary:\n  policy.latency: [0, 0.3]\n  robot.safety: [none, evade]\n");
  scenarios::Suite suite = scenarios::load_suite(w.path("realism.yaml"));
  ASSERT_EQ(suite.episodes.size(), 2u * 2 * 2 * 2 * 2);
  sim::run_sweep(suite, options(w.path("j1"), 1));
  sim::run_sweep(suite, options(w.path("j2"), 2));
  EXPECT_EQ(dump(w.path("j1")), dump(w.path("j2")));
  EXPECT_EQ(read_file(w.path("j1/results.csv")), read_file(w.path("j2/results.csv")));
}

TEST(Sweep, ShardsMergeToTheSameResults) {
  Workspace w;
  sim::run_sweep(w.suite(), options(w.path("whole"), 1));
  for (int i = 0; i < 3; ++i) {
    sim::SweepOptions o = options(w.path("shard" + std::to_string(i)), 1);
    o.shard_index = i;
    o.shard_count = 3;
    sim::run_sweep(w.suite(), o);
  }
  fs::create_directories(w.path("merged"));
  long n = sim::merge_results(w.path("merged/results.sqlite"),
                              {w.path("shard0/results.sqlite"), w.path("shard1/results.sqlite"),
                               w.path("shard2/results.sqlite")});
  EXPECT_EQ(n, 7);
  EXPECT_EQ(dump(w.path("whole")), dump(w.path("merged")));
  // Merging a shard with another suite's results is refused.
  Workspace other;
  other.write("suite.yaml", "format: socnav/suite@1\nname: another\nscenarios: "
                            "[short_corridor.yaml]\nseeds: 1\npolicies: [stop]\n");
  sim::run_sweep(other.suite(false), options(other.path("out"), 1));
  EXPECT_THROW(sim::merge_results(w.path("bad.sqlite"), {w.path("shard0/results.sqlite"),
                                                         other.path("out/results.sqlite")}),
               InputError);
}

TEST(Sweep, KilledMidRunAndResumedEqualsUninterrupted) {
  Workspace w(6);  // 12 episodes + the failing one
  sim::run_sweep(w.suite(), options(w.path("whole"), 1));
  const std::string db = w.path("killed/results.sqlite");
  pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child sweeps slowly (a pause after each commit) so the kill lands mid-run.
    sim::SweepOptions o = options(w.path("killed"), 2);
    o.on_progress = [](long, long) { std::this_thread::sleep_for(std::chrono::milliseconds(150)); };
    try {
      sim::run_sweep(w.suite(), o);
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }
  long stored = 0;
  for (int i = 0; i < 400 && stored < 4; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (fs::exists(db)) stored = count_rows(db);
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child finished before it was killed";
  long after_kill = count_rows(db);
  EXPECT_GE(after_kill, 4);
  EXPECT_LT(after_kill, 13);
  EXPECT_FALSE(fs::exists(w.path("killed/results.csv")));  // written only at the end

  sim::SweepOptions o = options(w.path("killed"), 2);
  o.resume = true;
  sim::SweepSummary s = sim::run_sweep(w.suite(), o);
  EXPECT_EQ(s.already_stored, after_kill);
  EXPECT_EQ(s.ran, 13 - after_kill);
  EXPECT_EQ(dump(w.path("whole")), dump(w.path("killed")));
  EXPECT_EQ(read_file(w.path("whole/results.csv")), read_file(w.path("killed/results.csv")));
  // Resuming a complete sweep runs nothing; --retry-failed reruns the failure only.
  EXPECT_EQ(sim::run_sweep(w.suite(), o).ran, 0);
  o.retry_failed = true;
  EXPECT_EQ(sim::run_sweep(w.suite(), o).ran, 1);
}

TEST(Sweep, ResumeRefusesAChangedScenario) {
  Workspace w;
  sim::run_sweep(w.suite(false), options(w.path("out"), 1));
  std::string changed = kScenario;
  changed.replace(changed.find("time_limit: 12"), 14, "time_limit: 13");
  w.write("short_corridor.yaml", changed);
  sim::SweepOptions o = options(w.path("out"), 1);
  o.resume = true;
  try {
    sim::run_sweep(w.suite(false), o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another configuration"), std::string::npos) << e.what();
  }
  // Another metrics profile cannot be mixed into the same database either.
  w.write("short_corridor.yaml", kScenario);
  o.metrics_profile = "hunav";
  EXPECT_THROW(sim::run_sweep(w.suite(false), o), InputError);
  // Nor another model or endpoint for the model-backed policies.
  o = options(w.path("out"), 1);
  o.resume = true;
  o.model.model_dir = w.path("other-model");
  try {
    sim::run_sweep(w.suite(false), o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot resume: model"), std::string::npos) << e.what();
  }
  o.model.model_dir.clear();
  o.model.endpoint = "http://127.0.0.1:1/v1/chat/completions";
  EXPECT_THROW(sim::run_sweep(w.suite(false), o), InputError);
  o.model.endpoint.clear();
  o.max_time = 5;
  EXPECT_THROW(sim::run_sweep(w.suite(false), o), InputError);
  o.max_time = options(w.path("out"), 1).max_time;
  // The same options resume fine.
  o.model.endpoint.clear();
  EXPECT_NO_THROW(sim::run_sweep(w.suite(false), o));
}

TEST(Sweep, BadOptionsAreRejectedBeforeAnythingRuns) {
  Workspace w;
  sim::SweepOptions o = options(w.path("out"), 1);
  o.metrics_profile = "nope";
  EXPECT_THROW(sim::run_sweep(w.suite(), o), std::invalid_argument);
  o = options(w.path("out"), 0);
  EXPECT_THROW(sim::run_sweep(w.suite(), o), std::invalid_argument);
  o = options(w.path("out"), 1);
  o.shard_index = 2;
  o.shard_count = 2;
  EXPECT_THROW(sim::run_sweep(w.suite(), o), std::invalid_argument);
  EXPECT_FALSE(fs::exists(w.path("out")));
}

TEST(ResultsDb, BrokenDatabasesAreInputErrors) {
  Workspace w;
  w.write("garbage.sqlite", std::string(4096, 'x'));
  try {
    sim::read_results(w.path("garbage.sqlite"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.sqlite"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not a"), std::string::npos) << e.what();
  }
  sql(w.path("other.sqlite"), "CREATE TABLE episodes(x INTEGER);");
  EXPECT_THROW(sim::read_results(w.path("other.sqlite")), InputError);
  // Our tables, a future schema version.
  sim::run_sweep(w.suite(false), options(w.path("out"), 1));
  sql(w.path("out/results.sqlite"), "UPDATE meta SET value = '99' WHERE key = 'schema_version';");
  try {
    sim::read_results(w.path("out"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version 99"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sim::read_results(w.path("missing")), InputError);
}

TEST(Regress, PassesUnchangedAndCatchesAnInjectedRegression) {
  Workspace w;
  sim::run_sweep(w.suite(false), options(w.path("a"), 2));
  sim::run_sweep(w.suite(false), options(w.path("b"), 1));
  eval::Baseline baseline = eval::make_baseline(sim::read_results(w.path("a")),
                                                eval::GroupBy::kScenarioPolicy);
  // Round trip through JSON.
  baseline = eval::baseline_from_json_text(eval::baseline_to_json(baseline).dump(), "b.json");
  eval::RegressReport same = eval::regress(sim::read_results(w.path("b")), baseline, {});
  EXPECT_EQ(same.regressions(), 0) << eval::format_regress(same);
  EXPECT_GT(same.checks, 20);
  // Injected: goal-straight's paths three times longer.
  sql(w.path("b/results.sqlite"),
      "UPDATE metrics SET value = value * 3 WHERE name = 'path_length' AND key IN "
      "(SELECT key FROM episodes WHERE policy = 'goal-straight');");
  eval::RegressReport worse = eval::regress(sim::read_results(w.path("b")), baseline, {});
  ASSERT_EQ(worse.regressions(), 1) << eval::format_regress(worse);
  EXPECT_EQ(worse.findings[0].metric, "path_length");
  EXPECT_NE(worse.findings[0].group.find("goal-straight"), std::string::npos);
  // A tolerance wide enough lets it pass; one that ignores the metric too.
  w.write("tol.yaml", "format: socnav/tolerance@1\nmetrics:\n  path_length: {rel: 3.0}\n");
  EXPECT_EQ(eval::regress(sim::read_results(w.path("b")), baseline,
                          eval::read_tolerances(w.path("tol.yaml")))
                .regressions(),
            0);
  w.write("bad_tol.yaml", "format: socnav/tolerance@1\nmetrics:\n  path_length: {rell: 3}\n");
  EXPECT_THROW(eval::read_tolerances(w.path("bad_tol.yaml")), InputError);
}

TEST(Regress, BadBaselineJsonNamesWhere) {
  try {
    eval::baseline_from_json_text("{\n  \"format\": \"socnav/baseline@1\",\n  oops\n}", "b.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "b.json");
    EXPECT_EQ(e.where().line, 3);
  }
  try {
    eval::baseline_from_json_text(
        R"({"format": "socnav/baseline@1", "metrics_profile": "socnav", "group_by": "scenario",
            "groups": [{"scenario": "s", "variation": "", "policy": "p", "episodes": 3,
                        "metrics": {"success": {"mean": "high"}}}]})",
        "b.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("groups[0].metrics.success.mean"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(eval::baseline_from_json_text(R"({"format": "other"})", "b.json"), InputError);
}

TEST(Report, RendersEveryPolicyWithEmbeddedPlots) {
  Workspace w;
  sim::run_sweep(w.suite(), options(w.path("out"), 2));
  eval::ResultSet r = sim::read_results(w.path("out"), true);
  std::string html = eval::report_html(r, {});
  for (const char* p : {"goal-straight", "stop", "no-such-policy"})
    EXPECT_NE(html.find(p), std::string::npos) << p;
  EXPECT_NE(html.find("Failed episodes (1)"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,iVBORw0KGgo"), std::string::npos);  // PNG magic
  EXPECT_GE(std::count(html.begin(), html.end(), '<') , 50);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);  // self-contained
  eval::ReportOptions o;
  o.episodes = {r.episodes.front().key};
  EXPECT_NO_THROW(eval::report_html(r, o));
  o.episodes = {"no|such|episode"};
  EXPECT_THROW(eval::report_html(r, o), std::invalid_argument);
  // With a vary: axis the report has success / collision heatmaps over the variations.
  w.write("vary.yaml", "format: socnav/suite@1\nname: vary_test\nscenarios: "
                       "[short_corridor.yaml]\nseeds: 1\npolicies: [goal-straight, stop]\n"
                       "vary: {robot.max_speed: [0.6, 1.0]}\n");
  sim::run_sweep(scenarios::load_suite(w.path("vary.yaml")), options(w.path("vary"), 2));
  eval::ResultSet rv = sim::read_results(w.path("vary"), true);
  ASSERT_EQ(rv.episodes.size(), 4u);
  std::string vhtml = eval::report_html(rv, {});
  EXPECT_NE(vhtml.find("success rate over variations"), std::string::npos);
  EXPECT_NE(vhtml.find("collision rate over variations"), std::string::npos);
  // ... and, the axis being numeric, each metric drawn against it; none without an axis.
  EXPECT_NE(vhtml.find("success against robot.max_speed"), std::string::npos);
  EXPECT_NE(vhtml.find("spl against robot.max_speed"), std::string::npos);
  EXPECT_EQ(html.find("Metrics against each vary: axis"), std::string::npos);
}

TEST(Cli, SweepCompareRegressReportAndBadInput) {
  Workspace w(2);
  std::string out;
  ASSERT_EQ(socnav_cli("sweep " + w.path("suite.yaml") + " -j 2 --planner straight --out " +
                           w.path("out"),
                       &out),
            0)
      << out;
  EXPECT_EQ(socnav_cli("compare " + w.path("out") + " --format md", &out), 0) << out;
  EXPECT_NE(out.find("| success ↑ |"), std::string::npos) << out;
  EXPECT_NE(out.find("**"), std::string::npos);
  EXPECT_EQ(socnav_cli("baseline " + w.path("out") + " -o " + w.path("base.json"), &out), 0) << out;
  sql(w.path("out/results.sqlite"),
      "UPDATE metrics SET value = value * 3 + 1 WHERE name = 'path_length';");
  EXPECT_EQ(socnav_cli("regress " + w.path("out") + " --baseline " + w.path("base.json"), &out), 1)
      << out;
  EXPECT_NE(out.find("REGRESSED"), std::string::npos) << out;
  EXPECT_EQ(socnav_cli("report " + w.path("out") + " -o " + w.path("r.html"), &out), 0) << out;
  EXPECT_TRUE(fs::exists(w.path("r.html")));
  // Bad input: exit 2 with one clear line.
  w.write("junk.sqlite", "this is not sqlite");
  EXPECT_EQ(socnav_cli("compare " + w.path("junk.sqlite"), &out), 2) << out;
  EXPECT_NE(out.find("socnav: error: "), std::string::npos) << out;
  w.write("bad.json", "{\"format\": ");
  EXPECT_EQ(socnav_cli("regress " + w.path("out") + " --baseline " + w.path("bad.json"), &out), 2)
      << out;
  EXPECT_NE(out.find("bad.json:1:"), std::string::npos) << out;
}

}  // namespace
}  // namespace socnav
