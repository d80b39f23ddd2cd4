#include "eval/results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace socnav::eval {
namespace {

template <class F>
std::vector<std::string> unique_in_order(const ResultSet& r, F field) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const auto& e : r.episodes)
    for (const std::string& v : field(e))
      if (seen.insert(v).second) out.push_back(v);
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

std::string ResultSet::metrics_profile() const {
  auto it = meta.find("metrics_profile");
  return it == meta.end() ? kDefaultProfile : it->second;
}

std::vector<std::string> ResultSet::policies() const {
  return unique_in_order(*this, [](const EpisodeRecord& e) { return std::vector{e.policy}; });
}

std::vector<std::string> ResultSet::scenarios() const {
  return unique_in_order(*this, [](const EpisodeRecord& e) { return std::vector{e.scenario}; });
}

std::vector<std::string> ResultSet::metric_names() const {
  return unique_in_order(*this, [](const EpisodeRecord& e) {
    std::vector<std::string> names;
    for (const auto& [n, v] : e.metrics) names.push_back(n);
    return names;
  });
}

std::string results_csv(const ResultSet& results) {
  std::vector<std::string> names = results.metric_names();
  std::string out =
      "index,key,scenario,variation,seed,policy,config_hash,status,outcome,error,steps,sim_time";
  for (const auto& n : names) out += "," + csv_field(n);
  out += "\n";
  for (const auto& e : results.episodes) {
    out += std::to_string(e.index) + "," + csv_field(e.key) + "," + csv_field(e.scenario) + "," +
           csv_field(e.variation) + "," + std::to_string(e.seed) + "," + csv_field(e.policy) +
           "," + e.config_hash + "," + e.status + "," + e.outcome + "," + csv_field(e.error) +
           "," + std::to_string(e.steps) + "," + number(e.sim_time);
    for (const auto& n : names) out += "," + number(metric(e.metrics, n));
    out += "\n";
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> parse_variation(const std::string& label) {
  std::vector<std::pair<std::string, std::string>> out;
  if (label.empty()) return out;
  size_t start = 0;
  while (start <= label.size()) {
    size_t comma = label.find(',', start);
    std::string item = label.substr(start, comma == std::string::npos ? std::string::npos
                                                                       : comma - start);
    size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) return {{"variation", label}};
    out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace socnav::eval
