// The foundation's basic metrics, now a subset of the socnav profile (same names and values).
#include <cmath>
#include <limits>

#include "eval/metric_context.h"

namespace socnav::eval {

double metric(const MetricValues& values, const std::string& name) {
  for (const auto& [n, v] : values)
    if (n == name) return v;
  return std::numeric_limits<double>::quiet_NaN();
}

MetricValues compute_basic_metrics(const sim::EpisodeLog& log, const EpisodeInfo& info) {
  static const char* kBasic[] = {"success",          "collision",       "timeout",
                                 "collisions_person", "collisions_wall", "time_to_goal",
                                 "duration",         "path_length",     "min_distance_to_people"};
  MetricContext context(log, info, metric_profile(kDefaultProfile).params);
  MetricValues out;
  for (const char* name : kBasic) out.emplace_back(name, find_metric(name).compute(context));
  return out;
}

}  // namespace socnav::eval
