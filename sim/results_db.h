#pragma once
// results.sqlite: the sweep's store (real SQLite through libsqlite3, WAL journal, one
// transaction per episode, so a killed sweep keeps every episode it committed). Schema in
// docs/sweeps.md; version kResultsSchemaVersion in the meta table. Readers reject anything else
// (not a database, other schema, newer version) with an InputError naming the file.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "eval/results.h"

struct sqlite3;
struct sqlite3_stmt;

namespace socnav::sim {

inline constexpr int kResultsSchemaVersion = 1;
inline constexpr const char* kResultsFile = "results.sqlite";
inline constexpr const char* kResultsCsv = "results.csv";

// The meta entries that decide every stored result: --resume refuses to continue, and merge to
// combine, databases whose values differ (the table would mix two setups under one label).
inline constexpr const char* kResultSettings[] = {"suite", "metrics_profile", "max_time",
                                                  "planner", "model", "endpoint", "api_model"};

// A DIR containing results.sqlite, or the .sqlite file itself.
std::string results_path(const std::string& dir_or_file);

class ResultsDb {
 public:
  // Creates a new database with `meta` (schema_version is added), or opens an existing one for
  // appending (its meta is read; the caller checks it matches). Throws InputError.
  // create() builds the whole file (schema and meta) under a temporary name and renames it into
  // place, so a kill never leaves a half-made `path`; a half-made file that an older socnav left
  // (see half_made) is replaced, anything else at `path` is refused.
  static ResultsDb create(const std::string& path, const std::map<std::string, std::string>& meta);
  static ResultsDb open_for_append(const std::string& path);
  // True when `path` is a database a killed creation left behind: an empty file, a SQLite file
  // without tables, or the schema with an empty meta table and no episodes. Nothing is lost by
  // creating it again; sweep and merge treat it as absent.
  static bool half_made(const std::string& path);
  ResultsDb(ResultsDb&&) noexcept;
  ResultsDb& operator=(ResultsDb&&) noexcept;
  ~ResultsDb();

  const std::map<std::string, std::string>& meta() const { return meta_; }
  const std::string& path() const { return path_; }
  // key -> (config_hash, status) of every stored episode.
  std::map<std::string, std::pair<std::string, std::string>> stored_episodes() const;
  // One transaction: the episode, its metrics and trajectory, and the map of its scenario
  // (stored once per scenario and variation). Replaces an earlier row with the same key.
  void insert(const eval::EpisodeRecord& episode, const std::string& map_json);

 private:
  ResultsDb() = default;
  void exec(const std::string& sql);
  void prepare_statements();

  std::string path_;
  sqlite3* db_ = nullptr;
  std::map<std::string, std::string> meta_;
  std::vector<sqlite3_stmt*> statements_;  // episode, delete metrics, metric, trajectory, map
};

// Reads a whole results database (trajectories only when asked: they are the bulk).
eval::ResultSet read_results(const std::string& dir_or_file, bool with_trajectories = false);

// Merges shard databases into `out` (created; must not exist). Every input must have the same
// schema and the same kResultSettings (as --resume requires); an episode stored twice must have
// the same config hash (an ok row wins over a failed one). Returns the number of episodes in
// the output.
long merge_results(const std::string& out, const std::vector<std::string>& inputs);

}  // namespace socnav::sim
