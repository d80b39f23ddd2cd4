#pragma once
// Internal to eval/: how the metric families add themselves to the catalogue. Each family file
// (metrics_outcome.cpp, metrics_motion.cpp, ...) defines one add_* function; metric_catalogue()
// calls them in order, so the catalogue order is the order of these calls and of the add()s.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "eval/metric_context.h"

namespace socnav::eval::detail {

using MetricFn = std::function<double(const MetricContext&)>;

class CatalogueBuilder {
 public:
  explicit CatalogueBuilder(std::vector<std::unique_ptr<Metric>>& out) : out_(out) {}
  void add(std::string id, std::string unit, Better better, std::string summary, MetricFn fn);
  void set_family(std::string family) { family_ = std::move(family); }

 private:
  std::vector<std::unique_ptr<Metric>>& out_;
  std::string family_;
};

void add_outcome_metrics(CatalogueBuilder& b);
void add_motion_metrics(CatalogueBuilder& b);
void add_safety_metrics(CatalogueBuilder& b);
void add_proxemics_metrics(CatalogueBuilder& b);
void add_impact_metrics(CatalogueBuilder& b);
void add_decision_metrics(CatalogueBuilder& b);  // metrics_outcome.cpp, last in the catalogue
// Shared by families.
double heading_change(const MetricContext& c);  // rad, sum of |wrap(dtheta)|

// Social-force sums of an episode (HuNavSim terms), each step weighted by w.
struct ForceSums {
  double on_people = 0;          // sum_k |F(robot -> k)|
  double on_robot = 0;           // sum_k |F(k -> robot)|
  double obstacle_on_robot = 0;  // |F_obstacle(robot)|
  double work = 0;               // |sum_k F(k -> robot)| + |F_obstacle| + sum_k |F(robot -> k)|
};
ForceSums force_sums(const MetricContext& c, double w);

// Other tools' definitions that differ from socnav's (ids prefixed with the tool's name).
void add_hunav_metrics(CatalogueBuilder& b);             // metrics_tools.cpp
void add_socnavbench_sean_metrics(CatalogueBuilder& b);  // metrics_tools_socnavbench.cpp
void add_crowdnav_metrics(CatalogueBuilder& b);          // metrics_tools_crowdnav.cpp

}  // namespace socnav::eval::detail
