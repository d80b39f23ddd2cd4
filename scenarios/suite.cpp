#include "scenarios/suite.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include "scenarios/vary.h"
#include "common/rng.h"

namespace socnav::scenarios {
namespace {

namespace fs = std::filesystem;

// One scenario file of a suite and the `scenarios:` item it came from (a file or a folder).
struct ScenarioSource {
  std::string file;
  const Value* item = nullptr;
};

// "the scenarios: item 'x' at FILE:LINE:COL" (a folder item: "'dir/' (folder) at ...").
std::string describe_item(const ScenarioSource& s) {
  return "scenarios: item '" + s.item->scalar + "' at " + s.item->where.str();
}

std::vector<ScenarioSource> expand_scenario_paths(const Value& list, const fs::path& dir) {
  if (!list.is_list()) list.fail("expected a list of scenario files or folders");
  std::vector<ScenarioSource> out;
  // The same file named twice (twice directly, or directly and through its folder) would run
  // its episodes twice under one key: refused, naming both items.
  std::map<std::string, size_t> by_canonical;
  for (const auto& item : list.list) {
    fs::path p = dir / item.as_string();
    std::vector<std::string> files;
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      for (fs::directory_iterator e(p, ec), end; !ec && e != end; e.increment(ec))
        if (e->path().extension() == ".yaml") files.push_back(e->path().string());
      if (ec) item.fail("cannot list the folder '" + p.string() + "': " + ec.message());
      std::sort(files.begin(), files.end());  // directory order is not deterministic
    } else if (fs::exists(p, ec)) {
      files.push_back(p.string());
    } else {
      item.fail("no such scenario file or folder '" + p.string() + "'");
    }
    for (const auto& f : files) {
      std::string canonical = fs::weakly_canonical(f, ec).string();
      if (ec) canonical = fs::absolute(f).lexically_normal().string();
      auto [it, fresh] = by_canonical.emplace(canonical, out.size());
      if (!fresh) {
        const ScenarioSource& first = out[it->second];
        std::string how = first.item == &item ? "" : " (also by " + describe_item(first) + ")";
        item.fail("scenario file '" + f + "' is listed twice" + how +
                  ": its episodes would run twice under one key; list it once");
      }
      out.push_back({f, &item});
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
    if (!v->is_list()) v->fail("expected a seed count or a list of seeds");
    std::map<std::uint64_t, const Value*> seen;
    for (const auto& s : v->list) {
      auto seed = static_cast<std::uint64_t>(s.as_int(0, 1LL << 53));
      auto [it, fresh] = seen.emplace(seed, &s);
      if (!fresh)
        s.fail("seed " + std::to_string(seed) + " is listed twice (also at " +
               it->second->where.str() + "): episodes would share a key");
      seeds.push_back(seed);
    }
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
  std::map<std::string, const Value*> policy_at;
  for (const auto& p : pol.list) {
    auto [it, fresh] = policy_at.emplace(p.as_string(), &p);
    if (!fresh)
      p.fail("policy '" + p.scalar + "' is listed twice (also at " + it->second->where.str() +
             "): episodes would share a key");
    policies.push_back(p.as_string());
  }
  const Value suite_vary = doc.find("vary") ? *doc.find("vary") : Value{};
  // Episode keys name the scenario by its `name:`, so two files of one name would store each
  // other's episodes under one key (and which one wins would depend on -j).
  std::map<std::string, size_t> file_of_name;
  // Order: file, variation, policy, seed — deterministic, so shards and resumes agree.
  for (size_t f = 0; f < files.size(); ++f) {
    const std::string& file = files[f].file;
    Scenario s = load_scenario(file);  // validates every scenario before anything runs
    auto [named, fresh] = file_of_name.emplace(s.name, f);
    if (!fresh) {
      const Value* name = s.resolved.is_map() ? s.resolved.find("name") : nullptr;
      SourceLocation at = name ? name->where : SourceLocation{file, 0, 0};
      const ScenarioSource& first = files[named->second];
      throw InputError(at, "scenario name '" + s.name + "' is also the name of '" + first.file +
                               "' (both listed by suite " + path + ", " +
                               describe_item(files[f]) + " and " + describe_item(first) +
                               "): episode keys use the name; rename one");
    }
    std::map<std::string, size_t> variation_of_label;
    auto variations = expand_vary(s.vary, suite_vary);
    // Counted before anything is stored (each factor is at most 1,000,000, so no overflow).
    const double more = static_cast<double>(variations.size()) *
                        static_cast<double>(policies.size()) * static_cast<double>(seeds.size());
    if (static_cast<double>(suite.episodes.size()) + more > static_cast<double>(kMaxSuiteEpisodes)) {
      const Value* seeds_at = doc.find("seeds");
      throw InputError(seeds_at ? seeds_at->where : SourceLocation{path, 0, 0},
                       "the suite expands to more than " + std::to_string(kMaxSuiteEpisodes) +
                           " episodes (" + std::to_string(suite.episodes.size()) + " before " +
                           file + ", which adds " + std::to_string(variations.size()) +
                           " variation(s) x " + std::to_string(policies.size()) +
                           " policies x " + std::to_string(seeds.size()) +
                           " seeds); split it into smaller suites");
    }
    for (size_t vi = 0; vi < variations.size(); ++vi) {
      const auto& variation = variations[vi];
      const auto shared_overrides = std::make_shared<const Value>(variation.overrides);
      // Two variations with one label (a value listed twice on an axis) would share keys.
      auto [seen, new_label] = variation_of_label.emplace(variation.label, vi);
      if (!new_label) {
        const Variation& other = variations[seen->second];
        SourceLocation here = variation.overrides.where, there = other.overrides.where;
        for (size_t k = 0; k < variation.overrides.map.size() && k < other.overrides.map.size();
             ++k) {
          const SourceLocation& a = variation.overrides.map[k].second.where;
          const SourceLocation& b = other.overrides.map[k].second.where;
          if (a.str() != b.str()) {
            here = a;
            there = b;
            break;
          }
        }
        if (here.file.empty()) here = SourceLocation{file, 0, 0};
        throw InputError(here, "variation '" + variation.label + "' of " + file +
                                   " comes twice (also from the value at " + there.str() +
                                   "): a value is listed twice on a vary axis; episodes would "
                                   "share a key");
      }
      // Validate every variation once (bad key paths, out-of-range values) before running.
      if (!variation.overrides.map.empty())
        scenario_from_value(apply_overrides(s.resolved, variation.overrides));
      for (const auto& policy : policies) {
        for (auto seed : seeds) {
          EpisodeSpec e;
          e.scenario_file = file;
          e.scenario_name = s.name;
          e.variation = variation.label;
          e.overrides = shared_overrides;
          e.seed = seed;
          e.policy = policy;
          suite.episodes.push_back(std::move(e));
        }
      }
    }
  }
  // Whatever the cause, no two episodes may share a key (the store keeps one row per key).
  std::string collision = first_duplicate_key(suite);
  if (!collision.empty()) throw InputError({path, 0, 0}, collision);
  return suite;
}

std::string first_duplicate_key(const Suite& suite) {
  std::map<std::string, size_t> at;
  for (size_t i = 0; i < suite.episodes.size(); ++i) {
    const EpisodeSpec& e = suite.episodes[i];
    auto [it, fresh] = at.emplace(e.key(), i);
    if (!fresh) {
      const EpisodeSpec& o = suite.episodes[it->second];
      return "episodes " + std::to_string(it->second) + " (" + o.scenario_file + ") and " +
             std::to_string(i) + " (" + e.scenario_file + ") have the same key '" + e.key() +
             "': one would overwrite the other";
    }
  }
  return "";
}

const Value& EpisodeSpec::override_values() const {
  static const Value kNone;
  return overrides ? *overrides : kNone;
}

Scenario materialise(const EpisodeSpec& episode) {
  Scenario s = load_scenario(episode.scenario_file);
  const Value& overrides = episode.override_values();
  if (overrides.is_map() && !overrides.map.empty())
    s = scenario_from_value(apply_overrides(s.resolved, overrides));
  return s;
}

std::string config_hash(const EpisodeSpec& episode, const Scenario& scenario) {
  std::string text = to_yaml(scenario.resolved) + "\n" + to_yaml(episode.override_values()) +
                     "\n" + std::to_string(episode.seed) + "\n" + episode.policy;
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(mix64(h)));
  return buf;
}

}  // namespace socnav::scenarios
