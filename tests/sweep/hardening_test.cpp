// Issue 14, the sweep side: suites whose episodes would share a key are refused naming both
// sources (repeated seeds, policies, vary values, a file listed twice, two files of one name);
// a half-made results.sqlite (0 bytes, or the schema without meta) is created again by a fresh
// run and by --resume; merge refuses shards run with other settings; every numeric CLI option
// is range-checked (exit 2, one line); --out naming a file or an impossible place is exit 2
// before any work; a huge list index in a vary path is an InputError at FILE:LINE:COL.
// The CLI cases run as real socnav processes, all at once, under a time limit.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "scenarios/suite.h"
#include "sim/cli/option_ranges.h"
#include "common/input_error.h"
#include "sim/results_db.h"
#include "sim/sweep.h"

namespace socnav {
namespace {

namespace fs = std::filesystem;

std::string scenario_yaml(const std::string& name, double time_limit = 12) {
  return "format: socnav/scenario@1\nname: " + name +
         "\nmap:\n  walls:\n    - [[0, -1.5], [7, -1.5]]\n    - [[0, 1.5], [7, 1.5]]\n"
         "robot:\n  start: [1.0, 0.0, 0.0]\n  goal: [6.0, 0.0]\n  goal_radius: 0.3\n"
         "  radius: 0.3\n  max_speed: 1.0\ncrowd:\n  model: simple\n  people:\n"
         "    - start: [6.5, 0.9]\n      behaviour:\n        type: waypoints\n"
         "        waypoints: [[0.5, 0.9]]\ntime_limit: " +
         std::to_string(time_limit) +
         "\nphysics_dt: 0.05\ndecision_period: 0.5\npolicy:\n  name: goal-straight\n";
}

struct Dir {
  fs::path dir;
  Dir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          ("socnav_hardening_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Dir() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    fs::create_directories((dir / name).parent_path());
    std::ofstream(dir / name) << text;
    return path(name);
  }
  std::string path(const std::string& name) const { return (dir / name).string(); }
};

// The InputError load_suite throws (fails the test when it does not throw).
std::string suite_error(const std::string& suite_path) {
  try {
    scenarios::load_suite(suite_path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << suite_path << " was accepted";
  return "";
}

// "FILE:LINE:COL: " at the start of `message`; returns LINE.
int located_line(const std::string& message, const std::string& file) {
  std::smatch m;
  std::regex re("^" + std::regex_replace(file, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                ":([0-9]+):([0-9]+): ");
  if (!std::regex_search(message, m, re)) {
    ADD_FAILURE() << "not located at " << file << ":LINE:COL: " << message;
    return 0;
  }
  return std::stoi(m[1]);
}

sim::SweepOptions quick(const std::string& out) {
  sim::SweepOptions o;
  o.out_dir = out;
  o.planner = "straight";
  o.max_time = 2;
  return o;
}

TEST(Hardening, SuitesWhoseEpisodesWouldShareAKeyAreRefused) {
  Dir d;
  d.write("a.yaml", scenario_yaml("corridor"));
  d.write("more/b.yaml", scenario_yaml("corridor"));  // the same name in another file
  d.write("more/c.yaml", scenario_yaml("other"));
  auto suite = [&](const std::string& name, const std::string& body) {
    return d.write(name, "format: socnav/suite@1\nname: s\n" + body);
  };
  // A repeated seed: located at the second one, naming the first.
  std::string p = suite("seeds.yaml", "scenarios: [a.yaml]\nseeds: [4, 7, 4]\npolicies: [stop]\n");
  std::string e = suite_error(p);
  EXPECT_EQ(located_line(e, p), 4) << e;
  EXPECT_NE(e.find("seed 4 is listed twice (also at " + p + ":4:"), std::string::npos) << e;
  // The same seed written differently is the same seed.
  p = suite("seeds2.yaml", "scenarios: [a.yaml]\nseeds: [1, 1.0]\npolicies: [stop]\n");
  EXPECT_NE(suite_error(p).find("seed 1 is listed twice"), std::string::npos);
  // A repeated policy.
  p = suite("policies.yaml", "scenarios: [a.yaml]\npolicies:\n  - stop\n  - goal-straight\n"
                             "  - stop\n");
  e = suite_error(p);
  EXPECT_EQ(located_line(e, p), 7) << e;
  EXPECT_NE(e.find("policy 'stop' is listed twice (also at " + p + ":5:"), std::string::npos)
      << e;
  // A file listed twice, directly.
  p = suite("twice.yaml", "scenarios: [more/c.yaml, more/c.yaml]\npolicies: [stop]\n");
  e = suite_error(p);
  EXPECT_EQ(located_line(e, p), 3) << e;
  EXPECT_NE(e.find("is listed twice"), std::string::npos) << e;
  // A file and its folder (what docs/scenario-format.md's example used to do): both items named.
  p = suite("folder.yaml", "scenarios:\n  - more/c.yaml\n  - more\npolicies: [stop]\n");
  e = suite_error(p);
  EXPECT_EQ(located_line(e, p), 5) << e;
  EXPECT_NE(e.find("also by scenarios: item 'more/c.yaml' at " + p + ":4:"), std::string::npos)
      << e;
  // Two files with one name: located at the second file's name, naming the first file.
  p = suite("names.yaml", "scenarios: [a.yaml, more/b.yaml]\npolicies: [stop]\n");
  e = suite_error(p);
  EXPECT_EQ(located_line(e, d.path("more/b.yaml")), 2) << e;
  EXPECT_NE(e.find("also the name of '" + d.path("a.yaml") + "'"), std::string::npos) << e;
  EXPECT_NE(e.find(p), std::string::npos) << e;
  // A value listed twice on a vary axis: located at the second value.
  p = suite("vary.yaml", "scenarios: [a.yaml]\npolicies: [stop]\nvary:\n"
                         "  robot.max_speed: [0.5, 0.8, 0.5]\n");
  e = suite_error(p);
  EXPECT_EQ(located_line(e, p), 6) << e;
  EXPECT_NE(e.find("robot.max_speed=0.5"), std::string::npos) << e;
  EXPECT_NE(e.find("(also from the value at " + p + ":6:"), std::string::npos) << e;
  // Values that could read as label structure are quoted: no two values print alike.
  p = suite("labels.yaml", "scenarios: [a.yaml]\npolicies: [stop]\nvary:\n"
                           "  description: ['a,b', '[1,2]', plain]\n");
  scenarios::Suite labels = scenarios::load_suite(p);
  ASSERT_EQ(labels.episodes.size(), 3u);
  EXPECT_EQ(labels.episodes[0].variation, "description=\"a,b\"");
  EXPECT_EQ(labels.episodes[1].variation, "description=\"[1,2]\"");
  EXPECT_EQ(labels.episodes[2].variation, "description=plain");
  // A valid suite still loads, and a suite built in code with a repeated key is refused by the
  // sweep before anything is stored.
  p = suite("ok.yaml", "scenarios: [a.yaml, more/c.yaml]\nseeds: 2\npolicies: [stop]\n");
  scenarios::Suite ok = scenarios::load_suite(p);
  ASSERT_EQ(ok.episodes.size(), 4u);
  EXPECT_EQ(scenarios::first_duplicate_key(ok), "");
  ok.episodes.push_back(ok.episodes.front());
  EXPECT_THROW(sim::run_sweep(ok, quick(d.path("out"))), InputError);
  EXPECT_FALSE(fs::exists(d.path("out/results.sqlite")));
}

TEST(Hardening, AnOutOfRangeListIndexInAVaryPathIsLocated) {
  Dir d;
  d.write("a.yaml", scenario_yaml("corridor"));
  std::string p = d.write("s.yaml", "format: socnav/suite@1\nname: s\nscenarios: [a.yaml]\n"
                                    "policies: [stop]\nvary:\n"
                                    "  crowd.people[99999999999999999999].radius: [0.3]\n");
  std::string e = suite_error(p);
  EXPECT_EQ(located_line(e, p), 6) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
}

// Fills DIR/results.sqlite with what a killed creation can leave: 0 bytes (kind 0), two tables
// and no rows (1), the whole schema with the meta rows gone (2).
void half_made(const std::string& dir, int kind) {
  fs::create_directories(dir);
  const std::string db_path = dir + "/results.sqlite";
  if (kind == 2) {
    sim::ResultsDb::create(db_path, {{"suite", "s"}});
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "DELETE FROM meta", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
    return;
  }
  std::ofstream(db_path).close();  // 0 bytes
  if (kind == 0) return;
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db,
                         "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
                         "CREATE TABLE episodes(key TEXT PRIMARY KEY, idx INTEGER NOT NULL);",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
}

TEST(Hardening, HalfMadeDatabasesAreCreatedAgainByAFreshRunAndByResume) {
  Dir d;
  d.write("a.yaml", scenario_yaml("corridor"));
  std::string p = d.write("s.yaml", "format: socnav/suite@1\nname: s\nscenarios: [a.yaml]\n"
                                    "seeds: 2\npolicies: [stop]\n");
  scenarios::Suite suite = scenarios::load_suite(p);
  for (int kind : {0, 1, 2}) {
    for (bool resume : {false, true}) {
      SCOPED_TRACE("half-made kind " + std::to_string(kind) + (resume ? ", --resume" : ", fresh"));
      const std::string out =
          d.path("out_" + std::to_string(kind) + (resume ? "r" : "f"));
      half_made(out, kind);
      EXPECT_TRUE(sim::ResultsDb::half_made(out + "/results.sqlite"));
      sim::SweepOptions o = quick(out);
      o.resume = resume;
      sim::SweepSummary s = sim::run_sweep(suite, o);
      EXPECT_EQ(s.ran, 2);
      EXPECT_EQ(sim::read_results(out).episodes.size(), 2u);
      EXPECT_FALSE(sim::ResultsDb::half_made(out + "/results.sqlite"));
      // No temporary is left beside it.
      for (const auto& entry : fs::directory_iterator(out))
        EXPECT_EQ(entry.path().filename().string().find(".creating-"), std::string::npos)
            << entry.path();
    }
  }
  // A complete database is never taken for a half-made one, nor is a file that is not SQLite.
  const std::string full = d.path("out_0f/results.sqlite");
  EXPECT_FALSE(sim::ResultsDb::half_made(full));
  EXPECT_THROW(sim::run_sweep(suite, quick(d.path("out_0f"))), InputError);
  d.write("junk/results.sqlite", "not a database at all, but some bytes of text\n");
  EXPECT_FALSE(sim::ResultsDb::half_made(d.path("junk/results.sqlite")));
  EXPECT_THROW(sim::run_sweep(suite, quick(d.path("junk"))), InputError);
  // A temporary of a creation killed earlier (its process is gone) is cleared away.
  pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  const std::string stale = d.write("fresh/results.sqlite.creating-" + std::to_string(child), "");
  sim::run_sweep(suite, quick(d.path("fresh")));
  EXPECT_FALSE(fs::exists(stale));
}

// kill -9 at many moments of ResultsDb::create: results.sqlite is then absent or complete, never
// half-made, and a --resume sweep completes every folder.
TEST(Hardening, AKillDuringCreationLeavesNoHalfMadeDatabase) {
  Dir d;
  d.write("a.yaml", scenario_yaml("corridor"));
  scenarios::Suite suite = scenarios::load_suite(d.write(
      "s.yaml", "format: socnav/suite@1\nname: s\nscenarios: [a.yaml]\npolicies: [stop]\n"));
  sim::SweepOptions o = quick("");
  const std::map<std::string, std::string> meta = {
      {"suite", "s"}, {"metrics_profile", o.metrics_profile}, {"max_time", std::to_string(2.0)},
      {"planner", o.planner}, {"model", ""}, {"endpoint", ""}, {"api_model", ""}};
  // Kill moments spread over 1.5x the time one creation takes here.
  auto t0 = std::chrono::steady_clock::now();
  sim::ResultsDb::create(d.path("timed.sqlite"), meta);
  const double create_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  long absent = 0, complete = 0;
  for (int k = 0; k < 12; ++k) {
    const std::string dir = d.path("k" + std::to_string(k));
    fs::create_directories(dir);
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    pid_t child = fork();
    if (child == 0) {
      close(ready[0]);
      char c = 1;
      if (write(ready[1], &c, 1) != 1) _exit(1);
      sim::ResultsDb::create(dir + "/results.sqlite", meta);
      _exit(0);
    }
    close(ready[1]);
    char c = 0;
    ASSERT_EQ(read(ready[0], &c, 1), 1);
    close(ready[0]);
    usleep(static_cast<useconds_t>(create_us * 1.5 * k / 11));
    kill(child, SIGKILL);
    waitpid(child, nullptr, 0);
    const std::string db = dir + "/results.sqlite";
    if (!fs::exists(db)) {
      ++absent;
    } else {
      EXPECT_FALSE(sim::ResultsDb::half_made(db)) << dir;
      EXPECT_NO_THROW(sim::read_results(dir)) << dir;
      ++complete;
    }
    o.out_dir = dir;
    o.resume = true;
    EXPECT_EQ(sim::run_sweep(suite, o).ran, 1) << dir;
  }
  std::printf("kill during creation (%.1f ms): %ld without results.sqlite, %ld complete\n",
              create_us / 1000, absent, complete);
}

TEST(Hardening, MergeRefusesShardsRunWithOtherSettings) {
  Dir d;
  d.write("a.yaml", scenario_yaml("corridor"));
  std::string p = d.write("s.yaml", "format: socnav/suite@1\nname: s\nscenarios: [a.yaml]\n"
                                    "seeds: 2\npolicies: [stop]\n");
  scenarios::Suite suite = scenarios::load_suite(p);
  auto shard = [&](const std::string& name, int index, double max_time, const char* planner) {
    sim::SweepOptions o = quick(d.path(name));
    o.shard_index = index;
    o.shard_count = 2;
    o.max_time = max_time;
    o.planner = planner;
    sim::run_sweep(suite, o);
    return d.path(name + "/results.sqlite");
  };
  const std::string a = shard("a", 0, 2, "straight"), b = shard("b", 1, 3, "straight"),
                    c = shard("c", 1, 2, "ompl"), ok = shard("ok", 1, 2, "straight");
  for (const auto& [other, setting] : {std::pair{b, "max_time"}, std::pair{c, "planner"}}) {
    try {
      sim::merge_results(d.path("merged_" + std::string(setting) + ".sqlite"), {a, other});
      ADD_FAILURE() << "merged shards with another " << setting;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(other + ": cannot merge: setting " + setting, 0), 0u) << m;
      EXPECT_NE(m.find(a), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }
  EXPECT_EQ(sim::merge_results(d.path("merged.sqlite"), {a, ok}), 2);
}

// The option validators on their own: every kind of bad text is refused, good text is
// normalised so that CLI11's conversion cannot reinterpret it.
TEST(Hardening, OptionValidatorsRefuseWhatCli11WouldChange) {
  CLI::App app;
  std::uint64_t seed = 0;
  int port = 0;
  double max_time = 0;
  app.add_option("--seed", seed)->transform(cli::SeedRange());
  app.add_option("--port", port)->transform(cli::IntRange(0, 65535));
  app.add_option("--max-time", max_time)->check(cli::RealRange(0, 36000));
  auto parse = [&](std::vector<std::string> args) {
    std::reverse(args.begin(), args.end());
    try {
      app.parse(args);
      return std::string();
    } catch (const CLI::ParseError& e) {
      return std::string(e.what());
    }
  };
  for (const char* bad : {"-1", "18446744073709551616", "18446744073709551615", "9007199254740993",
                          "1e3", "0x10", "", "12abc", " 5"})
    EXPECT_NE(parse({"--seed", bad}), "") << bad;
  for (const char* bad : {"70000", "-1", "65536", "4464.5"})
    EXPECT_NE(parse({"--port", bad}), "") << bad;
  for (const char* bad : {"-5", "nan", "inf", "-inf", "1e9", "36000.5", "1e400", "abc"})
    EXPECT_NE(parse({"--max-time", bad}), "") << bad;
  EXPECT_EQ(parse({"--seed", "010", "--port", "+80", "--max-time", "1.5e1"}), "");
  EXPECT_EQ(seed, 10u);  // decimal, not octal
  EXPECT_EQ(port, 80);
  EXPECT_EQ(max_time, 15.0);
  EXPECT_EQ(parse({"--seed", "9007199254740992", "--max-time", "0"}), "");
  EXPECT_EQ(seed, 9007199254740992u);
  EXPECT_EQ(parse({"--port", "70000"}), "--port: Value '70000' is not a whole number in [0, 65535]");
}

struct CliResult {
  int rc = -1;
  std::string out, err;
  double seconds = 0;
};

// Runs every `socnav ARGS` (each under `timeout`), three at a time, so the ~1 s start of each
// process overlaps others without the machine thrashing.
std::vector<CliResult> socnav_all(const std::vector<std::string>& args, const Dir& d) {
  const std::string bin = std::string(SOCNAV_BINARY_DIR) + "/socnav";
  std::vector<CliResult> results(args.size());
  if (!fs::exists(bin)) {
    ADD_FAILURE() << bin << " not built: build the socnav target before test_sweep";
    return results;
  }
  using Clock = std::chrono::steady_clock;
  std::map<pid_t, std::pair<size_t, Clock::time_point>> running;
  size_t next = 0;
  auto file = [&](size_t i, const char* ext) { return d.path("cli" + std::to_string(i) + ext); };
  while (next < args.size() || !running.empty()) {
    while (next < args.size() && running.size() < 3) {
      const std::string cmd = "cd " + d.path("") + " && exec timeout -s KILL 20 " + bin + " " +
                              args[next] + " >" + file(next, ".out") + " 2>" + file(next, ".err");
      pid_t pid = fork();
      if (pid == 0) {
        execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
        _exit(127);
      }
      running[pid] = {next++, Clock::now()};
    }
    int status = 0;
    pid_t pid = waitpid(-1, &status, 0);
    auto it = running.find(pid);
    if (it == running.end()) continue;
    CliResult& r = results[it->second.first];
    r.seconds = std::chrono::duration<double>(Clock::now() - it->second.second).count();
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    auto slurp = [](const std::string& path) {
      std::ifstream in(path);
      std::stringstream ss;
      ss << in.rdbuf();
      return ss.str();
    };
    r.out = slurp(file(it->second.first, ".out"));
    r.err = slurp(file(it->second.first, ".err"));
    running.erase(it);
  }
  return results;
}

TEST(Hardening, OutNamingAFileOrAnImpossiblePlaceIsRefusedFirst) {
  Dir d;
  d.write("a.yaml", scenario_yaml("corridor"));
  scenarios::Suite suite = scenarios::load_suite(d.write(
      "s.yaml", "format: socnav/suite@1\nname: s\nscenarios: [a.yaml]\npolicies: [stop]\n"));
  const std::string file = d.write("a_file", "x\n");
  for (const std::string& out : {file, file + "/sub"}) {
    try {
      sim::run_sweep(suite, quick(out));
      ADD_FAILURE() << "swept into " << out;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(out + ": --out: ", 0), 0u) << e.what();
    }
  }
}

TEST(Hardening, CliBadValuesAndBadOutAreExit2WithOneLine) {
  Dir d;
  // A scenario that never ends early (stop policy, the longest time limit): a check that came
  // after the episode would hit the test's time limit.
  const std::string endless = d.write("endless.yaml", scenario_yaml("endless", 36000));
  d.write("a.yaml", scenario_yaml("corridor"));
  const std::string dup = d.write("bad/dup.yaml", "format: socnav/suite@1\nname: s\n"
                                                  "scenarios: [../a.yaml]\nseeds: [3, 3]\n"
                                                  "policies: [stop]\n");
  const std::string vary = d.write("bad/vary.yaml",
                                   "format: socnav/suite@1\nname: s\nscenarios: [../a.yaml]\n"
                                   "policies: [stop]\nvary:\n"
                                   "  crowd.people[99999999999999999999].radius: [1]\n");
  const std::string ok = d.write("ok.yaml", "format: socnav/suite@1\nname: s\n"
                                            "scenarios: [a.yaml]\npolicies: [stop]\n");
  const std::string file = d.write("a_file", "x\n");
  // Two shards of `ok` with different --max-time, for merge.
  scenarios::Suite suite = scenarios::load_suite(ok);
  sim::SweepOptions o = quick(d.path("s0"));
  o.shard_count = 2;
  sim::run_sweep(suite, o);
  o = quick(d.path("s1"));
  o.shard_count = 2;
  o.shard_index = 1;
  o.max_time = 3;
  sim::run_sweep(suite, o);

  const std::string run = "run " + endless + " --policy stop";
  struct Case {
    std::string args;
    std::vector<std::string> expect;  // the lines start with these (stderr: "socnav: error: ")
    bool on_stdout = false;
  };
  // Bad values of every kind are checked in-process above; here each kind of wiring once.
  const std::vector<Case> cases = {
      {"serve --port 70000 --answerer image-rule", {"--port: Value '70000'"}},
      {run + " --max-time 1e9", {"--max-time: Value '1e9'"}},
      {"sweep " + ok + " --shard 0/99999999999999", {"--shard: expected I/N"}},
      {run + " --out " + file, {file + ": --out: exists and is not a folder"}},
      {"merge --out " + file + " s0", {file + ": --out: exists and is not a folder"}},
      {"sweep " + dup + " --out dup_out", {dup + ":4:"}},
      {"scenarios validate bad", {"bad/dup.yaml:4:", "bad/vary.yaml:6:"}, true},
      {"merge --out merged s0 s1", {"s1/results.sqlite: cannot merge: setting max_time"}},
  };
  std::vector<std::string> args;
  for (const auto& c : cases) args.push_back(c.args);
  auto results = socnav_all(args, d);
  for (size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const CliResult& r = results[i];
    SCOPED_TRACE(c.args);
    EXPECT_EQ(r.rc, 2) << r.out << r.err;
    EXPECT_LT(r.seconds, 15.0);
    std::vector<std::string> lines;
    std::istringstream text(c.on_stdout ? r.out : r.err);
    for (std::string line; std::getline(text, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), c.expect.size()) << r.out << r.err;
    for (size_t k = 0; k < lines.size(); ++k) {
      const std::string prefix = (c.on_stdout ? "" : "socnav: error: ") + c.expect[k];
      EXPECT_EQ(lines[k].rfind(prefix, 0), 0u) << lines[k];
    }
  }
  EXPECT_FALSE(fs::exists(d.path("dup_out/results.sqlite")));
  EXPECT_FALSE(fs::exists(d.path("merged/results.sqlite")));
}

}  // namespace
}  // namespace socnav
