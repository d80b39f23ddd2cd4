#include "eval/report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "eval/aggregate.h"
#include "eval/compare.h"
#include "eval/plots.h"
#include "eval/stats.h"

namespace socnav::eval {
namespace {

using nlohmann::json;

std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string img(const std::string& png, const std::string& alt) {
  return "<img alt=\"" + esc(alt) + "\" src=\"data:image/png;base64," + base64(png) + "\">\n";
}

std::vector<std::string> present(const ResultSet& r, const std::vector<std::string>& wanted,
                                 size_t fallback_count) {
  const auto names = r.metric_names();
  std::vector<std::string> out;
  for (const auto& m : wanted)
    if (std::find(names.begin(), names.end(), m) != names.end()) out.push_back(m);
  if (out.empty())
    for (size_t i = 0; i < names.size() && i < fallback_count; ++i) out.push_back(names[i]);
  return out;
}

bool any_value(const ResultSet& r, const std::string& m) {
  for (const auto& e : r.episodes)
    if (e.ok() && std::isfinite(metric(e.metrics, m))) return true;
  return false;
}

std::string unit_label(const ResultSet& r, const std::string& metric) {
  OutputInfo info = output_info(r, metric);
  return info.unit.empty() ? metric : metric + " [" + info.unit + "]";
}

std::vector<sim::Vec2> points(const json& list) {
  std::vector<sim::Vec2> out;
  if (!list.is_array()) return out;
  for (const auto& p : list)
    if (p.is_array() && p.size() >= 2) out.emplace_back(p[0].get<double>(), p[1].get<double>());
  return out;
}

// Fills the map part of a top-down plot from the stored map JSON.
void add_map(TopDown& plot, const ResultSet& r, const EpisodeRecord& e) {
  auto it = r.maps.find({e.scenario, e.variation});
  if (it == r.maps.end()) return;
  json m = json::parse(it->second, nullptr, false);
  if (m.is_discarded()) return;
  for (const auto& w : m.value("walls", json::array()))
    if (w.is_array() && w.size() == 4)
      plot.walls.push_back({{w[0].get<double>(), w[1].get<double>()},
                            {w[2].get<double>(), w[3].get<double>()}});
  auto s = points(json::array({m.value("start", json::array())}));
  auto g = points(json::array({m.value("goal", json::array())}));
  if (!s.empty()) plot.start = s[0];
  if (!g.empty()) plot.goal = g[0];
  plot.goal_radius = m.value("goal_radius", 0.3);
}

// The robot path (start first) and, when asked, the people's paths of one episode.
void add_episode(TopDown& plot, const EpisodeRecord& e, const std::string& name, bool people) {
  json t = json::parse(e.trajectory, nullptr, false);
  if (t.is_discarded() || !t.is_object()) return;
  Path robot{name, points(json::array({t.value("start", json::array())}))};
  for (const auto& p : points(t.value("robot", json::array()))) robot.points.push_back(p);
  plot.robots.push_back(robot);
  if (!people) return;
  for (const auto& person : t.value("people", json::array())) {
    Path path{"", {}};
    for (const auto& p : person)
      if (p.is_array() && p.size() >= 2) path.points.emplace_back(p[0].get<double>(), p[1].get<double>());
    if (!path.points.empty()) plot.people.push_back(path);
  }
}

std::string section_summary(const ResultSet& r) {
  std::string out = "<h2>Summary (all scenarios)</h2>\n";
  CompareOptions o;
  o.format = TableFormat::kHtml;
  out += compare_table(r, o);
  out += "<p class=note>mean ± half-width of the 95% interval (bootstrap, 2000 resamples, "
         "seeded; Wilson for 0/1 rates); bold = best by the metric's direction; paired "
         "differences over the episodes both policies ran with the same scenario, variation "
         "and seed.</p>\n";
  return out;
}

std::string section_failed(const ResultSet& r) {
  std::string rows;
  long n = 0;
  for (const auto& e : r.episodes) {
    if (e.ok()) continue;
    if (++n <= 100) rows += "<tr><td>" + esc(e.key) + "</td><td>" + esc(e.error) + "</td></tr>\n";
  }
  if (n == 0) return "";
  return "<h2>Failed episodes (" + std::to_string(n) + ")</h2>\n<table><tr><th>episode</th>"
         "<th>error</th></tr>\n" + rows + "</table>\n";
}

std::string section_bars(const ResultSet& r, const std::vector<std::string>& metrics) {
  std::string out = "<h2>Per scenario</h2>\n";
  const auto groups = summarise(r, GroupBy::kScenarioPolicy);
  const auto scenarios = r.scenarios();
  const auto policies = r.policies();
  for (const auto& m : metrics) {
    std::vector<BarSeries> series;
    for (const auto& p : policies) {
      BarSeries s{p, {}, {}, {}};
      for (const auto& sc : scenarios) {
        Interval v{NAN, NAN, NAN, 0};
        for (const auto& g : groups)
          if (g.policy == p && g.scenario == sc)
            if (const MetricSummary* ms = g.find(m)) v = ms->value;
        s.value.push_back(v.mean);
        s.lo.push_back(v.lo);
        s.hi.push_back(v.hi);
      }
      series.push_back(s);
    }
    out += img(bar_chart_png(m + " per scenario (mean, 95% interval)", unit_label(r, m),
                             scenarios, series),
               m);
  }
  return out;
}

std::string section_distributions(const ResultSet& r, const std::vector<std::string>& metrics) {
  std::string out = "<h2>Distributions over episodes</h2>\n";
  for (const auto& m : metrics) {
    std::vector<HistogramSeries> series;
    for (const auto& p : r.policies()) {
      HistogramSeries s{p, {}};
      for (const auto& e : r.episodes)
        if (e.ok() && e.policy == p) s.values.push_back(metric(e.metrics, m));
      series.push_back(s);
    }
    out += img(histogram_png(m, unit_label(r, m), series), m);
  }
  return out;
}

std::string section_heatmaps(const ResultSet& r) {
  std::map<std::string, std::set<std::string>> variations;
  for (const auto& e : r.episodes) variations[e.scenario].insert(e.variation);
  const auto groups = summarise(r, GroupBy::kVariationPolicy);
  const auto policies = r.policies();
  const auto names = r.metric_names();
  std::string out;
  for (const auto& sc : r.scenarios()) {
    if (variations[sc].size() < 2) continue;
    // Variation order: first appearance (the suite's expansion order).
    std::vector<std::string> labels;
    for (const auto& e : r.episodes)
      if (e.scenario == sc && std::find(labels.begin(), labels.end(), e.variation) == labels.end())
        labels.push_back(e.variation);
    for (const char* m : {"success", "collision"}) {
      if (std::find(names.begin(), names.end(), m) == names.end()) continue;
      std::vector<std::vector<double>> grid;
      for (const auto& v : labels) {
        std::vector<double> row;
        for (const auto& p : policies) {
          double x = NAN;
          for (const auto& g : groups)
            if (g.scenario == sc && g.variation == v && g.policy == p)
              if (const MetricSummary* ms = g.find(m)) x = ms->value.mean;
          row.push_back(x);
        }
        grid.push_back(row);
      }
      std::vector<std::string> rows;
      for (const auto& v : labels) rows.push_back(v.empty() ? "(base)" : v);
      const std::string title = sc + ": " + m + " rate over variations";
      out += img(heatmap_png(title, rows, policies, grid, 0, 1), title);
    }
  }
  if (out.empty()) return "";
  return "<h2>Success and collision over vary: parameters</h2>\n" + out;
}

// The numeric vary: axes of the sweep: parameter -> its values, ascending (at least two, every
// value a number).
std::map<std::string, std::vector<double>> numeric_axes(const ResultSet& r) {
  std::map<std::string, std::set<double>> values;
  std::set<std::string> not_numeric;
  for (const auto& e : r.episodes) {
    if (e.variation.empty()) continue;
    for (const auto& [key, text] : parse_variation(e.variation)) {
      char* end = nullptr;
      const double x = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(x))
        not_numeric.insert(key);
      else
        values[key].insert(x);
    }
  }
  std::map<std::string, std::vector<double>> out;
  for (const auto& [key, xs] : values)
    if (!not_numeric.count(key) && xs.size() >= 2) out[key] = {xs.begin(), xs.end()};
  return out;
}

// Per numeric vary: axis, each metric against the axis value, one line per policy: the mean
// over every scenario, seed and other parameter at that value (rates with Wilson intervals,
// other metrics with bootstrap intervals).
std::string section_axes(const ResultSet& r, const std::vector<std::string>& metrics) {
  std::string out;
  const auto rates = std::set<std::string>{"success", "collision", "timeout"};
  for (const auto& [axis, xs] : numeric_axes(r)) {
    // Each episode's value of this axis, parsed once (NaN: the episode does not vary it).
    std::vector<double> at(r.episodes.size(), NAN);
    for (size_t i = 0; i < r.episodes.size(); ++i)
      for (const auto& [key, text] : parse_variation(r.episodes[i].variation))
        if (key == axis) at[i] = std::strtod(text.c_str(), nullptr);
    for (const auto& m : metrics) {
      std::vector<BarSeries> series;
      for (const auto& p : r.policies()) {
        BarSeries s{p, {}, {}, {}};
        for (double x : xs) {
          std::vector<double> values;
          for (size_t i = 0; i < r.episodes.size(); ++i) {
            const EpisodeRecord& e = r.episodes[i];
            if (!e.ok() || e.policy != p || at[i] != x) continue;
            const double v = metric(e.metrics, m);
            if (std::isfinite(v)) values.push_back(v);
          }
          const Interval ci = rates.count(m) ? wilson_interval(values)
                                             : bootstrap_mean_ci(values, 0);
          s.value.push_back(ci.mean);
          s.lo.push_back(ci.lo);
          s.hi.push_back(ci.hi);
        }
        series.push_back(s);
      }
      const std::string title = m + " against " + axis + " (mean, 95% interval)";
      out += img(line_chart_png(title, axis, unit_label(r, m), xs, series), title);
    }
  }
  if (out.empty()) return "";
  return "<h2>Metrics against each vary: axis</h2>\n<p class=note>All scenarios, seeds and other "
         "parameters pooled at each value of the axis.</p>\n" + out;
}

std::string section_trajectories(const ResultSet& r, const ReportOptions& o) {
  std::string out = "<h2>Trajectories</h2>\n<p class=note>One seed per scenario (the first "
                    "stored); every policy's robot path in colour, that seed's people in grey "
                    "(from the first policy's episode); square = start, green disc = goal.</p>\n";
  int plots = 0;
  for (const auto& sc : r.scenarios()) {
    if (plots >= o.max_scenario_plots) break;
    const EpisodeRecord* first = nullptr;
    for (const auto& e : r.episodes)
      if (e.scenario == sc && e.ok() && !e.trajectory.empty() && (!first || e.index < first->index))
        first = &e;
    if (!first) continue;
    TopDown plot;
    plot.title = sc + (first->variation.empty() ? "" : " [" + first->variation + "]") +
                 ", seed " + std::to_string(first->seed);
    add_map(plot, r, *first);
    bool people = true;
    for (const auto& p : r.policies()) {
      for (const auto& e : r.episodes) {
        if (e.scenario == sc && e.variation == first->variation && e.seed == first->seed &&
            e.policy == p && e.ok()) {
          add_episode(plot, e, p + " (" + e.outcome + ")", people);
          people = false;
        }
      }
    }
    out += img(trajectory_png(plot), plot.title);
    ++plots;
  }
  for (const auto& key : o.episodes) {
    const EpisodeRecord* e = nullptr;
    for (const auto& x : r.episodes)
      if (x.key == key) e = &x;
    if (!e) throw std::invalid_argument("no episode '" + key + "' in " + r.source);
    if (e->trajectory.empty()) throw std::invalid_argument("episode '" + key + "' has no stored trajectory");
    TopDown plot;
    plot.title = key + " (" + e->outcome + ")";
    add_map(plot, r, *e);
    add_episode(plot, *e, e->policy, true);
    out += img(trajectory_png(plot), key);
  }
  return out;
}

}  // namespace

std::string report_html(const ResultSet& r, const ReportOptions& o) {
  auto meta = [&](const char* k) {
    auto it = r.meta.find(k);
    return it == r.meta.end() ? std::string() : it->second;
  };
  long ok = 0, failed = 0;
  for (const auto& e : r.episodes) (e.ok() ? ok : failed) += 1;
  std::string policies;
  for (size_t i = 0; i < r.policies().size(); ++i)
    policies += std::string(i ? ", " : "") + "<span style=\"color:" + series_colour_hex(i) +
                "\">&#9632;</span> " + esc(r.policies()[i]);

  std::vector<std::string> bars = present(
      r, o.bar_metrics.empty() ? std::vector<std::string>{"success", "collision", "time_to_goal",
                                                            "spl", "min_distance_to_people",
                                                            "personal_space_intrusions"}
                               : o.bar_metrics,
      6);
  std::vector<std::string> dists = present(
      r, o.distribution_metrics.empty()
             ? std::vector<std::string>{"time_to_goal", "path_length", "min_distance_to_people",
                                        "jerk_avg"}
             : o.distribution_metrics,
      4);

  std::string html =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">\n<title>socnav report: " +
      esc(meta("suite")) +
      "</title>\n<style>body{font-family:DejaVu Sans,Arial,sans-serif;margin:24px;color:#222}"
      "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px 8px;"
      "font-size:13px;text-align:right}td:first-child,th:first-child{text-align:left}"
      "img{margin:6px;border:1px solid #eee}.note{color:#666;font-size:12px}</style>\n"
      "</head><body>\n<h1>socnav sweep report: " + esc(meta("suite")) + "</h1>\n<p>" +
      std::to_string(ok) + " episodes ok, " + std::to_string(failed) + " failed; " +
      std::to_string(r.scenarios().size()) + " scenarios; metrics profile <b>" +
      esc(r.metrics_profile()) + "</b>; policies: " + policies + "</p>\n<p class=note>source: " +
      esc(r.source) + "; socnav " + esc(meta("socnav_version")) + "</p>\n";
  html += section_summary(r);
  html += section_failed(r);
  html += section_bars(r, bars);
  html += section_distributions(r, dists);
  std::vector<std::string> axis_metrics =
      present(r, {"success", "collision", "timeout", "spl", "min_distance_to_people"}, 5);
  // Metrics only some scenarios have (replayed crowds) join when any episode has a value.
  for (const auto& m : present(r, {"replay_drift_mean", "replay_switched"}, 0))
    if (any_value(r, m)) axis_metrics.push_back(m);
  html += section_axes(r, axis_metrics);
  html += section_heatmaps(r);
  html += section_trajectories(r, o);
  html += "</body></html>\n";
  return html;
}

}  // namespace socnav::eval
