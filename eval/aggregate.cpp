#include "eval/aggregate.h"

#include <cmath>
#include <map>
#include <tuple>

namespace socnav::eval {

const MetricSummary* GroupSummary::find(const std::string& metric) const {
  for (const auto& m : metrics)
    if (m.name == metric) return &m;
  return nullptr;
}

std::string GroupSummary::label() const {
  std::string s = scenario;
  if (!variation.empty()) s += " [" + variation + "]";
  return s.empty() ? policy : s + " / " + policy;
}

OutputInfo output_info(const ResultSet& results, const std::string& metric) {
  try {
    for (const auto& o : profile_outputs(results.metrics_profile()))
      if (o.name == metric) return o;
  } catch (const std::invalid_argument&) {
    // A profile this build does not know: no directions.
  }
  return {metric, "", Better::kNone, false};
}

std::vector<GroupSummary> summarise(const ResultSet& results, GroupBy by) {
  using Key = std::tuple<std::string, std::string, std::string>;
  std::map<Key, size_t> index;
  std::vector<GroupSummary> groups;
  std::vector<std::vector<const EpisodeRecord*>> members;
  for (const auto& e : results.episodes) {
    Key k{by == GroupBy::kPolicy ? "" : e.scenario,
          by == GroupBy::kVariationPolicy ? e.variation : "", e.policy};
    auto [it, fresh] = index.emplace(k, groups.size());
    if (fresh) {
      groups.push_back({std::get<0>(k), std::get<1>(k), std::get<2>(k), 0, 0, {}});
      members.emplace_back();
    }
    GroupSummary& g = groups[it->second];
    if (e.ok()) {
      ++g.episodes;
      members[it->second].push_back(&e);
    } else {
      ++g.failed;
    }
  }
  const std::vector<std::string> names = results.metric_names();
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    GroupSummary& g = groups[gi];
    for (const auto& name : names) {
      std::vector<double> xs;
      long undefined = 0;
      for (const auto* e : members[gi]) {
        double x = metric(e->metrics, name);
        if (std::isfinite(x)) xs.push_back(x);
        else ++undefined;
      }
      OutputInfo info = output_info(results, name);
      MetricSummary s;
      s.name = name;
      s.is_rate = info.is_rate;
      s.undefined = undefined;
      s.value = info.is_rate ? wilson_interval(xs)
                             : bootstrap_mean_ci(xs, stats_seed(g.label() + "|" + name));
      g.metrics.push_back(s);
    }
  }
  return groups;
}

std::vector<PairedDifference> paired_differences(const ResultSet& results,
                                                 const std::string& reference,
                                                 const std::string& candidate, bool per_scenario) {
  using PairKey = std::tuple<std::string, std::string, std::uint64_t>;  // scenario, var, seed
  std::map<PairKey, const EpisodeRecord*> ref, cand;
  for (const auto& e : results.episodes) {
    if (!e.ok()) continue;
    PairKey k{e.scenario, e.variation, e.seed};
    if (e.policy == reference) ref[k] = &e;
    if (e.policy == candidate) cand[k] = &e;
  }
  std::vector<std::string> scopes = per_scenario ? results.scenarios() : std::vector<std::string>{""};
  std::vector<PairedDifference> out;
  for (const auto& scope : scopes) {
    for (const auto& name : results.metric_names()) {
      std::vector<double> diffs;
      for (const auto& [k, a] : ref) {
        if (!scope.empty() && std::get<0>(k) != scope) continue;
        auto b = cand.find(k);
        if (b == cand.end()) continue;
        double xa = metric(a->metrics, name), xb = metric(b->second->metrics, name);
        if (std::isfinite(xa) && std::isfinite(xb)) diffs.push_back(xb - xa);
      }
      PairedDifference d;
      d.scenario = scope;
      d.metric = name;
      d.reference = reference;
      d.candidate = candidate;
      d.difference = bootstrap_mean_ci(
          diffs, stats_seed(scope + "|" + reference + "|" + candidate + "|" + name));
      out.push_back(d);
    }
  }
  return out;
}

}  // namespace socnav::eval
