#include "scenarios/suite.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "scenarios/vary.h"
#include "sim/core/rng.h"

namespace socnav::scenarios {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> expand_scenario_paths(const Value& list, const fs::path& dir) {
  if (!list.is_list()) list.fail("expected a list of scenario files or folders");
  std::vector<std::string> out;
  for (const auto& item : list.list) {
    fs::path p = dir / item.as_string();
    if (fs::is_directory(p)) {
      std::vector<std::string> files;
      for (const auto& e : fs::directory_iterator(p))
        if (e.path().extension() == ".yaml") files.push_back(e.path().string());
      std::sort(files.begin(), files.end());  // directory order is not deterministic
      out.insert(out.end(), files.begin(), files.end());
    } else if (fs::exists(p)) {
      out.push_back(p.string());
    } else {
      item.fail("no such scenario file or folder '" + p.string() + "'");
    }
  }
  return out;
}

std::vector<std::uint64_t> parse_seeds(const Value* v) {
  std::vector<std::uint64_t> seeds;
  if (!v) return {0};
  if (v->is_scalar()) {
    long long n = v->as_int(1, 1000000);
    for (long long i = 0; i < n; ++i) seeds.push_back(static_cast<std::uint64_t>(i));
  } else {
    for (const auto& s : v->list)
      seeds.push_back(static_cast<std::uint64_t>(s.as_int(0, 1LL << 53)));
    if (seeds.empty()) v->fail("expected at least one seed");
  }
  return seeds;
}

}  // namespace

std::string EpisodeSpec::key() const {
  return scenario_name + "|" + variation + "|" + std::to_string(seed) + "|" + policy;
}

Suite load_suite(const std::string& path) {
  Value doc = parse_yaml_file(path);
  if (!doc.is_map()) doc.fail("expected a suite document (a YAML map)");
  doc.check_keys({"format", "name", "description", "scenarios", "seeds", "policies", "vary"});
  const Value& format = doc.required("format");
  if (format.as_string() != "socnav/suite@1") {
    format.fail("unsupported format '" + format.scalar + "' (expected socnav/suite@1)");
  }
  Suite suite;
  suite.source_file = path;
  suite.name = doc.required("name").as_string();
  suite.description = doc.string("description", "");
  auto files = expand_scenario_paths(doc.required("scenarios"), fs::path(path).parent_path());
  auto seeds = parse_seeds(doc.find("seeds"));
  std::vector<std::string> policies;
  const Value& pol = doc.required("policies");
  if (!pol.is_list() || pol.list.empty()) pol.fail("expected a list of policy names");
  for (const auto& p : pol.list) policies.push_back(p.as_string());
  const Value suite_vary = doc.find("vary") ? *doc.find("vary") : Value{};
  // Order: file, variation, policy, seed — deterministic, so shards and resumes agree.
  for (const auto& file : files) {
    Scenario s = load_scenario(file);  // validates every scenario before anything runs
    for (const auto& variation : expand_vary(s.vary, suite_vary)) {
      // Validate every variation once (bad key paths, out-of-range values) before running.
      if (!variation.overrides.map.empty())
        scenario_from_value(apply_overrides(s.resolved, variation.overrides));
      for (const auto& policy : policies) {
        for (auto seed : seeds) {
          EpisodeSpec e;
          e.scenario_file = file;
          e.scenario_name = s.name;
          e.variation = variation.label;
          e.overrides = variation.overrides;
          e.seed = seed;
          e.policy = policy;
          suite.episodes.push_back(std::move(e));
        }
      }
    }
  }
  return suite;
}

Scenario materialise(const EpisodeSpec& episode) {
  Scenario s = load_scenario(episode.scenario_file);
  if (episode.overrides.is_map() && !episode.overrides.map.empty()) {
    s = scenario_from_value(apply_overrides(s.resolved, episode.overrides));
  }
  return s;
}

std::string config_hash(const EpisodeSpec& episode, const Scenario& scenario) {
  std::string text = to_yaml(scenario.resolved) + "\n" + to_yaml(episode.overrides) + "\n" +
                     std::to_string(episode.seed) + "\n" + episode.policy;
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(sim::mix64(h)));
  return buf;
}

}  // namespace socnav::scenarios
