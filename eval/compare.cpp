#include "eval/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

namespace socnav::eval {
namespace {

std::string num(double v) {
  char buf[32];
  double a = std::abs(v);
  if (a != 0 && (a < 0.01 || a >= 1e5)) std::snprintf(buf, sizeof buf, "%.3g", v);
  else std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

const char* arrow(Better b) {
  switch (b) {
    case Better::kHigher: return " ↑";
    case Better::kLower: return " ↓";
    case Better::kNone: return "";
  }
  return "";
}

// Rows of cells -> one table in the chosen format. Row 0 is the header.
std::string render(const std::vector<std::vector<std::string>>& rows,
                   const std::vector<std::vector<bool>>& bold, TableFormat f) {
  std::string out;
  if (f == TableFormat::kHtml) {
    out += "<table>\n";
    for (size_t r = 0; r < rows.size(); ++r) {
      out += "<tr>";
      for (size_t c = 0; c < rows[r].size(); ++c) {
        const char* tag = r == 0 ? "th" : "td";
        std::string cell = html_escape(rows[r][c]);
        if (bold[r][c]) cell = "<b>" + cell + "</b>";
        out += std::string("<") + tag + ">" + cell + "</" + tag + ">";
      }
      out += "</tr>\n";
    }
    return out + "</table>\n";
  }
  if (f == TableFormat::kMarkdown) {
    for (size_t r = 0; r < rows.size(); ++r) {
      out += "|";
      for (size_t c = 0; c < rows[r].size(); ++c)
        out += " " + (bold[r][c] ? "**" + rows[r][c] + "**" : rows[r][c]) + " |";
      out += "\n";
      if (r == 0) {
        out += "|";
        for (size_t c = 0; c < rows[r].size(); ++c) out += c == 0 ? "---|" : "---:|";
        out += "\n";
      }
    }
    return out;
  }
  // Text: padded columns (UTF-8 aware enough for the arrows and ±), best marked with *.
  auto width = [](const std::string& s) {
    size_t w = 0;
    for (unsigned char ch : s) w += (ch & 0xC0) != 0x80;
    return w;
  };
  std::vector<size_t> widths(rows[0].size(), 0);
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < rows[r].size(); ++c)
      widths[c] = std::max(widths[c], width(rows[r][c]) + (bold[r][c] ? 1 : 0));
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < rows[r].size(); ++c) {
      std::string cell = rows[r][c] + (bold[r][c] ? "*" : "");
      std::string pad(widths[c] - width(cell), ' ');
      out += c == 0 ? cell + pad : "  " + pad + cell;
    }
    out += "\n";
  }
  return out;
}

}  // namespace

std::string format_interval(const Interval& i) {
  if (!std::isfinite(i.mean)) return "undefined";
  if (!std::isfinite(i.lo) || !std::isfinite(i.hi)) return num(i.mean) + " (n=" + std::to_string(i.n) + ")";
  return num(i.mean) + " ± " + num((i.hi - i.lo) / 2);
}

std::vector<std::string> headline_metrics(const ResultSet& results) {
  const std::vector<std::string> names = results.metric_names();
  if (results.metrics_profile() != kDefaultProfile) return names;
  static const char* kHeadline[] = {
      "success", "collision", "timeout", "time_to_goal", "path_length", "spl",
      "min_distance_to_people", "personal_space_intrusions", "psc", "jerk_avg",
      "social_force_on_people", "stalled_time"};
  std::vector<std::string> out;
  for (const char* m : kHeadline)
    if (std::find(names.begin(), names.end(), m) != names.end()) out.push_back(m);
  return out;
}

std::string compare_table(const ResultSet& results, const CompareOptions& o) {
  std::vector<std::string> policies = o.policies.empty() ? results.policies() : o.policies;
  std::vector<std::string> metrics = o.metrics.empty() ? headline_metrics(results) : o.metrics;
  const auto known_policies = results.policies();
  for (const auto& p : policies)
    if (std::find(known_policies.begin(), known_policies.end(), p) == known_policies.end())
      throw std::invalid_argument("no policy '" + p + "' in " + results.source);
  const auto known_metrics = results.metric_names();
  for (const auto& m : metrics)
    if (std::find(known_metrics.begin(), known_metrics.end(), m) == known_metrics.end())
      throw std::invalid_argument("no metric '" + m + "' in " + results.source);

  auto groups = summarise(results, o.per_scenario ? GroupBy::kScenarioPolicy : GroupBy::kPolicy);
  std::vector<std::string> scopes =
      o.per_scenario ? results.scenarios() : std::vector<std::string>{""};
  std::string out;
  for (const auto& scope : scopes) {
    if (o.per_scenario) {
      if (o.format == TableFormat::kMarkdown) out += "\n### " + scope + "\n\n";
      else if (o.format == TableFormat::kHtml) out += "<h3>" + html_escape(scope) + "</h3>\n";
      else out += "\n" + scope + "\n";
    }
    std::vector<const GroupSummary*> cols;
    for (const auto& p : policies) {
      const GroupSummary* found = nullptr;
      for (const auto& g : groups)
        if (g.policy == p && g.scenario == scope) found = &g;
      cols.push_back(found);
    }
    std::vector<std::vector<std::string>> rows;
    std::vector<std::vector<bool>> bold;
    rows.push_back({"metric"});
    for (size_t c = 0; c < policies.size(); ++c) {
      const GroupSummary* g = cols[c];
      std::string head = policies[c] + " (n=" + std::to_string(g ? g->episodes : 0);
      if (g && g->failed) head += ", " + std::to_string(g->failed) + " failed";
      rows[0].push_back(head + ")");
    }
    bold.emplace_back(rows[0].size(), false);
    for (const auto& m : metrics) {
      OutputInfo info = output_info(results, m);
      std::vector<std::string> row{m + arrow(info.better)};
      std::vector<double> means;
      for (const auto* g : cols) {
        const MetricSummary* s = g ? g->find(m) : nullptr;
        row.push_back(s ? format_interval(s->value) : "—");
        means.push_back(s ? s->value.mean : NAN);
      }
      std::vector<bool> b(row.size(), false);
      if (info.better != Better::kNone && cols.size() > 1) {
        double best = NAN;
        for (double x : means)
          if (std::isfinite(x) && (std::isnan(best) || (info.better == Better::kHigher ? x > best : x < best)))
            best = x;
        for (size_t c = 0; c < means.size(); ++c) b[c + 1] = std::isfinite(best) && means[c] == best;
      }
      rows.push_back(row);
      bold.push_back(b);
    }
    out += render(rows, bold, o.format);
    if (o.paired && policies.size() > 1) {
      std::vector<std::vector<std::string>> prow{{"paired difference (B - A)"}};
      for (size_t c = 1; c < policies.size(); ++c)
        prow[0].push_back(policies[c] + " - " + policies[0]);
      std::vector<std::vector<bool>> pbold{std::vector<bool>(prow[0].size(), false)};
      std::vector<std::vector<PairedDifference>> diffs;
      for (size_t c = 1; c < policies.size(); ++c)
        diffs.push_back(paired_differences(results, policies[0], policies[c], o.per_scenario));
      for (const auto& m : metrics) {
        std::vector<std::string> row{m};
        for (const auto& list : diffs) {
          std::string cell = "—";
          for (const auto& d : list)
            if (d.metric == m && d.scenario == scope) {
              cell = format_interval(d.difference);
              if (std::isfinite(d.difference.mean)) cell += " (" + std::to_string(d.difference.n) + " pairs)";
            }
          row.push_back(cell);
        }
        prow.push_back(row);
        pbold.emplace_back(row.size(), false);
      }
      out += o.format == TableFormat::kText ? "\n" : "\n";
      out += render(prow, pbold, o.format);
    }
  }
  return out;
}

}  // namespace socnav::eval
