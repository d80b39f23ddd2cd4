// The metric catalogue (a registry of Metric objects) and compute_metrics().
#include <algorithm>
#include <stdexcept>

#include "eval/catalogue.h"

namespace socnav::eval {
namespace detail {
namespace {

class FunctionMetric : public Metric {
 public:
  FunctionMetric(std::string id, std::string unit, Better better, std::string family,
                 std::string summary, MetricFn fn)
      : id_(std::move(id)), unit_(std::move(unit)), better_(better), family_(std::move(family)),
        summary_(std::move(summary)), fn_(std::move(fn)) {}
  const std::string& id() const override { return id_; }
  const std::string& unit() const override { return unit_; }
  Better better() const override { return better_; }
  const std::string& family() const override { return family_; }
  const std::string& summary() const override { return summary_; }
  double compute(const MetricContext& c) const override { return fn_(c); }

 private:
  std::string id_, unit_;
  Better better_;
  std::string family_, summary_;
  MetricFn fn_;
};

}  // namespace

void CatalogueBuilder::add(std::string id, std::string unit, Better better, std::string summary,
                           MetricFn fn) {
  out_.push_back(std::make_unique<FunctionMetric>(std::move(id), std::move(unit), better, family_,
                                                  std::move(summary), std::move(fn)));
}

}  // namespace detail

const char* to_string(Better better) {
  switch (better) {
    case Better::kHigher: return "higher";
    case Better::kLower: return "lower";
    case Better::kNone: return "none";
  }
  return "none";
}

const std::vector<std::unique_ptr<Metric>>& metric_catalogue() {
  static const std::vector<std::unique_ptr<Metric>> catalogue = [] {
    std::vector<std::unique_ptr<Metric>> out;
    detail::CatalogueBuilder b(out);
    detail::add_outcome_metrics(b);
    detail::add_motion_metrics(b);
    detail::add_safety_metrics(b);
    detail::add_proxemics_metrics(b);
    detail::add_impact_metrics(b);
    detail::add_hunav_metrics(b);
    detail::add_socnavbench_sean_metrics(b);
    detail::add_crowdnav_metrics(b);
    detail::add_decision_metrics(b);
    return out;
  }();
  return catalogue;
}

namespace {

// Levenshtein distance, for suggesting the metric a user probably meant.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

const Metric& find_metric(const std::string& id) {
  for (const auto& m : metric_catalogue())
    if (m->id() == id) return *m;
  // The catalogue has hundreds of ids: name the five closest, not all of them.
  std::vector<std::pair<size_t, std::string>> ranked;
  for (const auto& m : metric_catalogue()) ranked.emplace_back(edit_distance(id, m->id()), m->id());
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::string closest;
  for (size_t i = 0; i < ranked.size() && i < 5; ++i)
    closest += (closest.empty() ? "" : ", ") + ranked[i].second;
  throw std::invalid_argument("unknown metric '" + id + "' (closest of " +
                              std::to_string(ranked.size()) + ": " + closest +
                              "; docs/metrics.md lists them all)");
}

std::vector<OutputInfo> profile_outputs(const std::string& profile) {
  std::vector<OutputInfo> out;
  for (const auto& o : metric_profile(profile).outputs) {
    const Metric& m = find_metric(o.metric_id);
    out.push_back({o.name, m.unit(), m.better(), m.unit() == "0/1"});
  }
  return out;
}

MetricValues compute_metrics(const sim::EpisodeLog& log, const EpisodeInfo& info,
                             const std::string& profile_name) {
  const MetricProfile& profile = metric_profile(profile_name);
  MetricContext context(log, info, profile.params);
  MetricValues values;
  values.reserve(profile.outputs.size());
  for (const auto& o : profile.outputs)
    values.emplace_back(o.name, find_metric(o.metric_id).compute(context));
  return values;
}

}  // namespace socnav::eval
