// Outcome and efficiency: success, collisions by kind and fault, timeout, time to goal, path
// length, SPL, STL, path length ratio, failure to progress, stalled time; decision age and
// dropped decisions (policy.latency); the time the safety layer drove (robot.safety).
#include <algorithm>
#include <cmath>

#include "eval/catalogue.h"

namespace socnav::eval::detail {
namespace {

using C = const MetricContext&;

double count_collisions(C c, bool wall, int fault /* -1 any, 0 person's, 1 robot's */) {
  double n = 0;
  for (const auto& x : c.collisions) {
    if (x.wall != wall) continue;
    if (fault >= 0 && x.robot_at_fault != (fault == 1)) continue;
    n += 1;
  }
  return n;
}

bool timed_out(C c) {
  for (const auto& e : c.log.events)
    if (e.kind == sim::EventKind::kTimeout) return true;
  return false;
}

double goal_distance(C c, size_t sample) { return (c.robot[sample].p - c.info.goal).norm(); }

}  // namespace

void add_outcome_metrics(CatalogueBuilder& b) {
  b.set_family("outcome");
  b.add("success", "0/1", Better::kHigher,
        "goal reached within the goal radius and time limit, before any collision that ends the "
        "episode",
        [](C c) { return c.success() ? 1.0 : 0.0; });
  b.add("collision", "0/1", Better::kLower, "any robot collision (person or wall)",
        [](C c) { return c.collisions.empty() ? 0.0 : 1.0; });
  b.add("timeout", "0/1", Better::kLower, "the time limit ended the episode",
        [](C c) { return timed_out(c) && !c.success() ? 1.0 : 0.0; });
  b.add("collisions_person", "count", Better::kLower, "robot-person collisions",
        [](C c) { return count_collisions(c, false, -1); });
  b.add("collisions_robot_at_fault", "count", Better::kLower,
        "robot-person collisions where the robot moved into the person",
        [](C c) { return count_collisions(c, false, 1); });
  b.add("collisions_person_at_fault", "count", Better::kLower,
        "robot-person collisions where the person moved into the robot",
        [](C c) { return count_collisions(c, false, 0); });
  b.add("collisions_wall", "count", Better::kLower, "robot-wall/obstacle collisions",
        [](C c) { return count_collisions(c, true, -1); });
  b.add("time_to_goal", "s", Better::kLower, "time of first arrival; NaN unless success",
        [](C c) { return c.success() ? c.reach_time() : kNaN; });
  b.add("duration", "s", Better::kNone, "episode length",
        [](C c) { return c.duration(); });
  b.add("path_length", "m", Better::kLower, "sum of |x(t+1) - x(t)|",
        [](C c) { return c.path_length(); });
  b.add("final_distance_to_goal", "m", Better::kLower, "|x(T) - g|",
        [](C c) { return goal_distance(c, c.robot.size() - 1); });
  b.add("min_distance_to_goal", "m", Better::kLower, "min over t of |x(t) - g|", [](C c) {
    double d = kInf;
    for (size_t i = 0; i < c.robot.size(); ++i) d = std::min(d, goal_distance(c, i));
    return d;
  });
  b.add("shortest_path_length", "m", Better::kNone,
        "l*: shortest collision-free path start->goal for the robot's disc on the static map",
        [](C c) {
          double l = c.reference_length();
          return std::isfinite(l) ? l : kNaN;
        });
  b.add("spl", "0..1", Better::kHigher, "success * l* / max(l, l*)", [](C c) {
    if (!c.success()) return 0.0;
    double ls = c.reference_length(), l = c.path_length();
    if (!std::isfinite(ls) || std::max(l, ls) <= 0) return kNaN;
    return ls / std::max(l, ls);
  });
  b.add("stl", "0..1", Better::kHigher,
        "success * min(1, T_ref / T), T_ref = l* / v_max, T = time to goal", [](C c) {
          if (!c.success()) return 0.0;
          double ls = c.reference_length(), t = c.reach_time();
          if (!std::isfinite(ls) || c.info.max_speed <= 0 || !(t > 0)) return kNaN;
          return std::min(1.0, ls / c.info.max_speed / t);
        });
  b.add("path_length_ratio", "-", Better::kLower, "l / |g - x(0)| (SocNavBench)", [](C c) {
    double straight = (c.info.goal - c.info.start).norm();
    return straight > 1e-9 ? c.path_length() / straight : kNaN;
  });
  b.add("failure_to_progress", "count", Better::kLower,
        "whole windows of progress_window s with less than progress_min m of progress toward "
        "the goal, before arrival (robot_sf)",
        [](C c) {
          const double window = c.params.progress_window;
          long n = std::lround(window / c.dt);
          if (n <= 0) return kNaN;
          double end_t = c.success() ? c.reach_time() : c.duration();
          double count = 0;
          for (size_t k = 0; (k + 1) * n < c.robot.size(); ++k) {
            size_t a = k * n, z = (k + 1) * n;
            if (c.robot[z].t > end_t + 1e-9) break;
            if (goal_distance(c, a) - goal_distance(c, z) < c.params.progress_min) count += 1;
          }
          return count;
        });
  b.add("stalled_time", "s", Better::kLower,
        "time with speed (from displacement) below stall_speed and |w| below stall_angular_speed",
        [](C c) {
          double t = 0;
          for (size_t i = 0; i < c.steps(); ++i) {
            if (c.displacement_velocity[i].norm() < c.params.stall_speed &&
                std::abs(c.robot[i + 1].w) < c.params.stall_angular_speed)
              t += c.dt;
          }
          return t;
        });
}

// The policy's latency on the simulation clock (scenario policy.latency): how old a decision's
// frame was when the robot acted on it, and how many decisions were dropped while one was
// pending. A decision still pending when the episode ended was never acted on: not counted.
void add_decision_metrics(CatalogueBuilder& b) {
  b.set_family("decisions");
  auto ages = [](C c) {
    std::vector<double> a;
    for (const auto& d : c.log.decisions)
      if (!d.plan_status.empty()) a.push_back(d.age);
    return a;
  };
  b.add("decision_age_avg", "s", Better::kLower,
        "mean time from a decision's frame to the robot acting on it (policy.latency)",
        [ages](C c) { return mean_of(ages(c)); });
  b.add("decision_age_max", "s", Better::kLower, "the largest such age", [ages](C c) {
    std::vector<double> a = ages(c);
    return a.empty() ? kNaN : *std::max_element(a.begin(), a.end());
  });
  b.add("dropped_decisions", "count", Better::kLower,
        "decisions due while the previous one was still pending (policy.latency)", [](C c) {
          double n = 0;
          for (const auto& d : c.log.decisions)
            if (d.status == sim::kDroppedDecision) n += 1;
          return n;
        });
  b.add("safety_override_time", "s", Better::kLower,
        "time the safety layer replaced the tracker's command (robot.safety: evade); NaN without "
        "the layer",
        [](C c) { return c.log.safety_layer ? c.log.safety_overrides * c.log.dt : kNaN; });
}

}  // namespace socnav::eval::detail
