#include "sim/results_db.h"

#include <signal.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "common/input_error.h"

namespace socnav::sim {
namespace {

namespace fs = std::filesystem;

const char* kSchema = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE episodes(
  key TEXT PRIMARY KEY, idx INTEGER NOT NULL, scenario TEXT NOT NULL, scenario_file TEXT NOT NULL,
  variation TEXT NOT NULL, seed INTEGER NOT NULL, policy TEXT NOT NULL, config_hash TEXT NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('ok', 'failed')), outcome TEXT NOT NULL,
  error TEXT NOT NULL, steps INTEGER NOT NULL, sim_time REAL NOT NULL,
  wall_ms REAL NOT NULL, setup_ms REAL NOT NULL, metrics_ms REAL NOT NULL,
  plan_timeouts INTEGER NOT NULL);
CREATE TABLE metrics(key TEXT NOT NULL, ord INTEGER NOT NULL, name TEXT NOT NULL, value REAL,
  PRIMARY KEY (key, name)) WITHOUT ROWID;
CREATE TABLE trajectories(key TEXT PRIMARY KEY, data TEXT NOT NULL);
CREATE TABLE maps(scenario TEXT NOT NULL, variation TEXT NOT NULL, data TEXT NOT NULL,
  PRIMARY KEY (scenario, variation));
)sql";

// Tables and columns a reader relies on.
const std::map<std::string, std::vector<std::string>>& required_columns() {
  static const std::map<std::string, std::vector<std::string>> columns = {
      {"meta", {"key", "value"}},
      {"episodes", {"key", "idx", "scenario", "scenario_file", "variation", "seed", "policy",
                    "config_hash", "status", "outcome", "error", "steps", "sim_time", "wall_ms",
                    "setup_ms", "metrics_ms", "plan_timeouts"}},
      {"metrics", {"key", "ord", "name", "value"}},
      {"trajectories", {"key", "data"}},
      {"maps", {"scenario", "variation", "data"}},
  };
  return columns;
}

[[noreturn]] void bad_file(const std::string& path, const std::string& what) {
  throw InputError({path, 0, 0}, what);
}

// A statement that finalises itself.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
      std::string msg = sqlite3_errmsg(db);
      bad_file(path, "not a usable socnav results database (" + msg + ")");
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  sqlite3_stmt* get() const { return stmt_; }
  bool step(sqlite3* db, const std::string& path) {
    int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    bad_file(path, std::string("cannot read the results database (") + sqlite3_errmsg(db) + ")");
  }
  std::string text(int col) const {
    const unsigned char* t = sqlite3_column_text(stmt_, col);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  double real(int col) const {
    return sqlite3_column_type(stmt_, col) == SQLITE_NULL ? NAN : sqlite3_column_double(stmt_, col);
  }
  long long integer(int col) const { return sqlite3_column_int64(stmt_, col); }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

sqlite3* open_db(const std::string& path, int flags) {
  sqlite3* db = nullptr;
  int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    bad_file(path, "cannot open results database: " + msg);
  }
  sqlite3_busy_timeout(db, 10000);
  return db;
}

// Checks the tables and the schema version; returns the meta table.
std::map<std::string, std::string> validate(sqlite3* db, const std::string& path) {
  for (const auto& [table, columns] : required_columns()) {
    Statement info(db, "PRAGMA table_info(" + table + ")", path);
    std::set<std::string> have;
    while (info.step(db, path)) have.insert(info.text(1));
    if (have.empty())
      bad_file(path, "not a socnav results database (no '" + table + "' table)");
    for (const auto& c : columns)
      if (!have.count(c))
        bad_file(path, "wrong results schema: table '" + table + "' has no column '" + c + "'");
  }
  std::map<std::string, std::string> meta;
  Statement q(db, "SELECT key, value FROM meta", path);
  while (q.step(db, path)) meta[q.text(0)] = q.text(1);
  auto v = meta.find("schema_version");
  if (v == meta.end()) bad_file(path, "not a socnav results database (no schema_version)");
  if (v->second != std::to_string(kResultsSchemaVersion)) {
    bad_file(path, "results schema version " + v->second + " is not supported (this socnav "
                   "reads version " + std::to_string(kResultsSchemaVersion) + ")");
  }
  return meta;
}

void check(int rc, sqlite3* db, const char* what) {
  if (rc != SQLITE_OK && rc != SQLITE_DONE && rc != SQLITE_ROW)
    throw std::runtime_error(std::string("results database: ") + what + ": " + sqlite3_errmsg(db));
}

void bind_text(sqlite3_stmt* s, int i, const std::string& v) {
  sqlite3_bind_text(s, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}

void bind_real(sqlite3_stmt* s, int i, double v) {
  if (std::isfinite(v)) sqlite3_bind_double(s, i, v);
  else sqlite3_bind_null(s, i);
}

}  // namespace

std::string results_path(const std::string& dir_or_file) {
  if (fs::is_directory(dir_or_file)) return (fs::path(dir_or_file) / kResultsFile).string();
  return dir_or_file;
}

ResultsDb::ResultsDb(ResultsDb&& o) noexcept { *this = std::move(o); }

ResultsDb& ResultsDb::operator=(ResultsDb&& o) noexcept {
  std::swap(path_, o.path_);
  std::swap(db_, o.db_);
  std::swap(meta_, o.meta_);
  std::swap(statements_, o.statements_);
  return *this;
}

ResultsDb::~ResultsDb() {
  for (auto* s : statements_) sqlite3_finalize(s);
  if (db_) sqlite3_close(db_);
}

void ResultsDb::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error("results database " + path_ + ": " + msg);
  }
}

namespace {

// The database file and the journal files SQLite may keep beside it.
void remove_db_files(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path + suffix, ec);
}

constexpr const char* kCreatingSuffix = ".creating-";

// Temporaries of creations that were killed (their process is gone): `path`.creating-PID[...].
void remove_stale_temporaries(const std::string& path) {
  const fs::path target(path);
  const std::string prefix = target.filename().string() + kCreatingSuffix;
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);
    }
  }
}

}  // namespace

bool ResultsDb::half_made(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  // Through SQLite, not by size: a 0-byte file with a -wal beside it can hold committed pages.
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return false;
  }
  std::unique_ptr<sqlite3, int (*)(sqlite3*)> guard(db, sqlite3_close);
  sqlite3_busy_timeout(db, 2000);
  auto count = [&](const char* sql) -> long long {  // -1: the query failed
    sqlite3_stmt* st = nullptr;
    long long n = -1;
    if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
      n = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return n;
  };
  const long long tables = count("SELECT COUNT(*) FROM sqlite_master");
  if (tables < 0) return false;  // not a database: refused by the caller, never replaced
  if (tables == 0) return true;
  if (count("SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'") != 1)
    return false;
  if (count("SELECT COUNT(*) FROM meta") != 0) return false;
  const long long episodes_table =
      count("SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name = 'episodes'");
  return episodes_table == 0 || count("SELECT COUNT(*) FROM episodes") == 0;
}

ResultsDb ResultsDb::create(const std::string& path,
                            const std::map<std::string, std::string>& meta) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(path, ec))) {
    if (!half_made(path))
      bad_file(path, "already exists (sweep: --resume continues it, or choose another --out)");
    remove_db_files(path);  // left by a killed creation: nothing in it to keep
  }
  remove_stale_temporaries(path);
  std::map<std::string, std::string> full_meta = meta;
  full_meta["schema_version"] = std::to_string(kResultsSchemaVersion);
  // The whole file under a temporary name (rollback journal: one file once committed), then
  // renamed into place: `path` is either absent or complete.
  const std::string tmp = path + kCreatingSuffix + std::to_string(getpid());
  remove_db_files(tmp);
  try {
    ResultsDb t;
    t.path_ = path;
    sqlite3* db = nullptr;
    int rc = sqlite3_open_v2(tmp.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
    if (rc != SQLITE_OK) {
      std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
      sqlite3_close(db);
      bad_file(path, "cannot create results database: " + msg);
    }
    t.db_ = db;
    t.exec(std::string("BEGIN;") + kSchema);
    Statement ins(t.db_, "INSERT INTO meta(key, value) VALUES(?, ?)", path);
    for (const auto& [k, v] : full_meta) {
      sqlite3_reset(ins.get());
      bind_text(ins.get(), 1, k);
      bind_text(ins.get(), 2, v);
      check(sqlite3_step(ins.get()), t.db_, "meta");
    }
    t.exec("COMMIT;");
  } catch (...) {
    remove_db_files(tmp);
    throw;
  }
  if (fs::exists(fs::symlink_status(path, ec))) {  // another process got there first
    remove_db_files(tmp);
    bad_file(path, "already exists (sweep: --resume continues it, or choose another --out)");
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    remove_db_files(tmp);
    bad_file(path, "cannot create results database: " + ec.message());
  }
  ResultsDb r;
  r.path_ = path;
  r.db_ = open_db(path, SQLITE_OPEN_READWRITE);
  // WAL: readers never block the writer; synchronous=NORMAL keeps every committed transaction
  // across a killed process (only a power loss can drop the last ones).
  r.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  r.meta_ = full_meta;
  r.prepare_statements();
  return r;
}

ResultsDb ResultsDb::open_for_append(const std::string& path) {
  if (!fs::exists(path)) bad_file(path, "no such results database");
  ResultsDb r;
  r.path_ = path;
  r.db_ = open_db(path, SQLITE_OPEN_READWRITE);
  r.meta_ = validate(r.db_, path);
  r.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  r.prepare_statements();
  return r;
}

void ResultsDb::prepare_statements() {
  const char* sql[] = {
      "INSERT OR REPLACE INTO episodes(key, idx, scenario, scenario_file, variation, seed, policy,"
      " config_hash, status, outcome, error, steps, sim_time, wall_ms, setup_ms, metrics_ms,"
      " plan_timeouts) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
      "DELETE FROM metrics WHERE key = ?",
      "INSERT INTO metrics(key, ord, name, value) VALUES(?, ?, ?, ?)",
      "INSERT OR REPLACE INTO trajectories(key, data) VALUES(?, ?)",
      "INSERT OR IGNORE INTO maps(scenario, variation, data) VALUES(?, ?, ?)",
      "DELETE FROM trajectories WHERE key = ?",
  };
  for (const char* s : sql) {
    sqlite3_stmt* stmt = nullptr;
    check(sqlite3_prepare_v2(db_, s, -1, &stmt, nullptr), db_, "prepare");
    statements_.push_back(stmt);
  }
}

std::map<std::string, std::pair<std::string, std::string>> ResultsDb::stored_episodes() const {
  std::map<std::string, std::pair<std::string, std::string>> out;
  Statement q(db_, "SELECT key, config_hash, status FROM episodes", path_);
  while (q.step(db_, path_)) out[q.text(0)] = {q.text(1), q.text(2)};
  return out;
}

void ResultsDb::insert(const eval::EpisodeRecord& e, const std::string& map_json) {
  for (auto* s : statements_) {
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
  }
  exec("BEGIN IMMEDIATE;");
  try {
    sqlite3_stmt* s = statements_[0];
    bind_text(s, 1, e.key);
    sqlite3_bind_int64(s, 2, e.index);
    bind_text(s, 3, e.scenario);
    bind_text(s, 4, e.scenario_file);
    bind_text(s, 5, e.variation);
    sqlite3_bind_int64(s, 6, static_cast<sqlite3_int64>(e.seed));
    bind_text(s, 7, e.policy);
    bind_text(s, 8, e.config_hash);
    bind_text(s, 9, e.status);
    bind_text(s, 10, e.outcome);
    bind_text(s, 11, e.error);
    sqlite3_bind_int64(s, 12, e.steps);
    sqlite3_bind_double(s, 13, e.sim_time);
    sqlite3_bind_double(s, 14, e.wall_ms);
    sqlite3_bind_double(s, 15, e.setup_ms);
    sqlite3_bind_double(s, 16, e.metrics_ms);
    sqlite3_bind_int64(s, 17, e.plan_timeouts);
    check(sqlite3_step(s), db_, "insert episode");
    bind_text(statements_[1], 1, e.key);
    check(sqlite3_step(statements_[1]), db_, "delete metrics");
    s = statements_[2];
    for (size_t i = 0; i < e.metrics.size(); ++i) {
      sqlite3_reset(s);
      bind_text(s, 1, e.key);
      sqlite3_bind_int64(s, 2, static_cast<sqlite3_int64>(i));
      bind_text(s, 3, e.metrics[i].first);
      bind_real(s, 4, e.metrics[i].second);
      check(sqlite3_step(s), db_, "insert metric");
    }
    if (!e.trajectory.empty()) {
      bind_text(statements_[3], 1, e.key);
      bind_text(statements_[3], 2, e.trajectory);
      check(sqlite3_step(statements_[3]), db_, "insert trajectory");
    } else {
      bind_text(statements_[5], 1, e.key);
      check(sqlite3_step(statements_[5]), db_, "delete trajectory");
    }
    if (!map_json.empty()) {
      bind_text(statements_[4], 1, e.scenario);
      bind_text(statements_[4], 2, e.variation);
      bind_text(statements_[4], 3, map_json);
      check(sqlite3_step(statements_[4]), db_, "insert map");
    }
    exec("COMMIT;");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK;", nullptr, nullptr, nullptr);
    throw;
  }
}

eval::ResultSet read_results(const std::string& dir_or_file, bool with_trajectories) {
  const std::string path = results_path(dir_or_file);
  if (!fs::exists(path)) bad_file(path, "no such results database");
  if (fs::is_directory(path)) bad_file(path, "is a folder without results.sqlite");
  sqlite3* db = open_db(path, SQLITE_OPEN_READONLY);
  std::unique_ptr<sqlite3, int (*)(sqlite3*)> guard(db, sqlite3_close);
  eval::ResultSet r;
  r.source = path;
  r.meta = validate(db, path);
  std::map<std::string, size_t> by_key;
  {
    Statement q(db,
                "SELECT key, idx, scenario, scenario_file, variation, seed, policy, config_hash,"
                " status, outcome, error, steps, sim_time, wall_ms, setup_ms, metrics_ms,"
                " plan_timeouts FROM episodes ORDER BY idx, key",
                path);
    while (q.step(db, path)) {
      eval::EpisodeRecord e;
      e.key = q.text(0);
      e.index = static_cast<long>(q.integer(1));
      e.scenario = q.text(2);
      e.scenario_file = q.text(3);
      e.variation = q.text(4);
      e.seed = static_cast<std::uint64_t>(q.integer(5));
      e.policy = q.text(6);
      e.config_hash = q.text(7);
      e.status = q.text(8);
      e.outcome = q.text(9);
      e.error = q.text(10);
      e.steps = static_cast<long>(q.integer(11));
      e.sim_time = q.real(12);
      e.wall_ms = q.real(13);
      e.setup_ms = q.real(14);
      e.metrics_ms = q.real(15);
      e.plan_timeouts = static_cast<long>(q.integer(16));
      by_key[e.key] = r.episodes.size();
      r.episodes.push_back(std::move(e));
    }
  }
  {
    Statement q(db, "SELECT key, name, value FROM metrics ORDER BY key, ord", path);
    while (q.step(db, path)) {
      auto it = by_key.find(q.text(0));
      if (it == by_key.end()) continue;
      r.episodes[it->second].metrics.emplace_back(q.text(1), q.real(2));
    }
  }
  if (with_trajectories) {
    Statement q(db, "SELECT key, data FROM trajectories", path);
    while (q.step(db, path)) {
      auto it = by_key.find(q.text(0));
      if (it != by_key.end()) r.episodes[it->second].trajectory = q.text(1);
    }
  }
  {
    Statement q(db, "SELECT scenario, variation, data FROM maps", path);
    while (q.step(db, path)) r.maps[{q.text(0), q.text(1)}] = q.text(2);
  }
  return r;
}

long merge_results(const std::string& out, const std::vector<std::string>& inputs) {
  if (inputs.empty()) throw std::invalid_argument("merge needs at least one input database");
  std::vector<eval::ResultSet> sets;
  for (const auto& in : inputs) sets.push_back(read_results(in, true));
  const auto& first = sets.front();
  // The settings --resume insists on: shards run with another --max-time, planner, model or
  // profile would otherwise be stored under the first shard's setting.
  for (const auto& s : sets) {
    for (const char* k : kResultSettings) {
      auto a = first.meta.find(k), b = s.meta.find(k);
      std::string va = a == first.meta.end() ? "" : a->second;
      std::string vb = b == s.meta.end() ? "" : b->second;
      if (va != vb)
        bad_file(s.source, std::string("cannot merge: setting ") + k + " is '" + vb +
                               "' here but '" + va + "' in " + first.source +
                               " (run every shard with the same settings)");
    }
  }
  std::map<std::string, eval::EpisodeRecord> merged;
  std::map<std::string, std::string> origin;
  for (const auto& s : sets) {
    for (const auto& e : s.episodes) {
      auto [it, fresh] = merged.emplace(e.key, e);
      if (fresh) {
        origin[e.key] = s.source;
        continue;
      }
      if (it->second.config_hash != e.config_hash && !it->second.config_hash.empty() &&
          !e.config_hash.empty()) {
        bad_file(s.source, "cannot merge: episode '" + e.key + "' has config hash " +
                               e.config_hash + " here but " + it->second.config_hash + " in " +
                               origin[e.key]);
      }
      if (!it->second.ok() && e.ok()) it->second = e;
    }
  }
  std::vector<const eval::EpisodeRecord*> ordered;
  for (const auto& [k, e] : merged) ordered.push_back(&e);
  std::stable_sort(ordered.begin(), ordered.end(),
                   [](const auto* a, const auto* b) { return a->index < b->index; });
  std::map<std::string, std::string> meta = first.meta;
  meta.erase("schema_version");
  meta["shard"] = "merged from " + std::to_string(inputs.size());
  ResultsDb db = ResultsDb::create(out, meta);
  std::map<std::pair<std::string, std::string>, std::string> maps;
  for (const auto& s : sets) maps.insert(s.maps.begin(), s.maps.end());
  for (const auto* e : ordered) {
    auto m = maps.find({e->scenario, e->variation});
    db.insert(*e, m == maps.end() ? "" : m->second);
  }
  return static_cast<long>(ordered.size());
}

}  // namespace socnav::sim
