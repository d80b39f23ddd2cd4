// The metric catalogue (a registry of Metric objects) and compute_metrics().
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

const Metric& find_metric(const std::string& id) {
  for (const auto& m : metric_catalogue())
    if (m->id() == id) return *m;
  std::string known;
  for (const auto& m : metric_catalogue()) known += (known.empty() ? "" : ", ") + m->id();
  throw std::invalid_argument("unknown metric '" + id + "' (known: " + known + ")");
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
