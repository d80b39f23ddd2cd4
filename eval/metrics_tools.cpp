// Other tools' definitions where they differ from socnav's, reproduced so their profiles give
// numbers comparable with published ones — quirks included, each named in docs/metrics.md.
//   hunav.*        HuNavSim hunav_evaluator/hunav_metrics.py (ROS 2 evaluator), this file
//   socnavbench.*, sean.*   metrics_tools_socnavbench.cpp
#include <cmath>
#include <map>
#include <set>

#include "eval/catalogue.h"
#include "eval/sfm_forces.h"

namespace socnav::eval::detail {
namespace {

using C = const MetricContext&;

// HuNavSim measures people from the robot's disc to the person's centre: d_c - r_r.
double hunav_distance(C c, size_t i, size_t k) { return c.centre_distance(i, k) - c.info.robot_radius; }

// HuNavSim's percent of all recorded steps whose closest (d_c - r_r) person is in the zone;
// steps without people count as public space.
double hunav_intrusions(C c, double lo, double hi) {
  if (!c.any_person || c.steps() == 0) return kNaN;
  double in = 0;
  for (size_t i = 0; i < c.steps(); ++i) {
    double m = 10000;
    c.for_people(i, [&](size_t k, const sim::PersonState&) { m = std::min(m, hunav_distance(c, i, k)); });
    if (m >= lo && m < hi) in += 1;
  }
  return 100.0 * in / static_cast<double>(c.steps());
}

// Groups are those present at the first step (detect_groups); centre = mean of members' points
// 1.5 m ahead. NaN without groups (HuNavSim returns 0.0 there: socnav never reports a silent 0).
double hunav_group_intrusions(C c, double lo, double hi) {
  if (c.steps() == 0) return kNaN;
  std::set<int> groups;
  c.for_people(0, [&](size_t, const sim::PersonState& p) {
    if (p.group >= 0) groups.insert(p.group);
  });
  if (groups.empty()) return kNaN;
  double in = 0;
  for (size_t i = 0; i < c.steps(); ++i) {
    double m = 10000;
    for (int g : groups) {
      sim::Vec2 sum(0, 0);
      int n = 0;
      c.for_people(i, [&](size_t, const sim::PersonState& p) {
        if (p.group != g) return;
        sum += p.position + c.params.group_ahead * sim::Vec2(std::cos(p.heading), std::sin(p.heading));
        ++n;
      });
      if (n == 0) continue;
      m = std::min(m, (c.robot[i + 1].p - sum / n).norm() - c.info.robot_radius);
    }
    if (m >= lo && m < hi) in += 1;
  }
  return 100.0 * in / static_cast<double>(c.steps());
}

// HuNavSim's per-step contact count (d_s < 0.02 m) with its angle rule for who hit whom,
// transcribed as written (including atan2(x, y) for the second angle).
struct HunavCollisions {
  double robot = 0, person = 0;
};
HunavCollisions hunav_collisions(C c) {
  HunavCollisions out;
  for (size_t i = 0; i < c.steps(); ++i) {
    const RobotSample& r = c.robot[i + 1];
    c.for_people(i, [&](size_t k, const sim::PersonState& a) {
      if (c.surface_distance(i, k) >= 0.02) return;
      sim::Vec2 ra = r.p - a.position;
      double nrx = ra.x() * std::cos(a.heading) + ra.y() * std::sin(a.heading);
      double nry = -ra.x() * std::sin(a.heading) + ra.y() * std::cos(a.heading);
      double alpha = std::abs(std::atan2(nry, nrx));
      sim::Vec2 ar = a.position - r.p;
      double mx = ar.x() * std::cos(r.theta) + ar.y() * std::sin(r.theta);
      double my = -ar.x() * std::sin(r.theta) + ar.y() * std::cos(r.theta);
      double alpha2 = std::abs(std::atan2(mx, my));
      double rv = r.v, av = a.velocity.norm();
      if (alpha < alpha2 && rv != av) out.robot += 1;
      else if (alpha > alpha2 && rv != av) out.person += 1;
      else if (alpha == alpha2 && rv == av) {
        out.robot += 1;
        out.person += 1;
      }
    });
  }
  return out;
}

std::vector<double> logged_speeds(C c) {
  std::vector<double> v;
  for (size_t i = 1; i < c.robot.size(); ++i) v.push_back(c.robot[i].v);
  return v;
}

// HuNavSim's avg_acceleration / avg_overacceleration: sum of dv/dt (or dv/dt^2) over
// consecutive logged speeds, divided by the number of samples (signed, as written).
double hunav_acceleration_sum(C c, int dt_power) {
  std::vector<double> v = logged_speeds(c);
  if (v.empty()) return kNaN;
  double sum = 0;
  for (size_t i = 1; i < v.size(); ++i) sum += (v[i] - v[i - 1]) / std::pow(c.dt, dt_power);
  return sum / static_cast<double>(v.size());
}

}  // namespace

void add_hunav_metrics(CatalogueBuilder& b) {
  b.set_family("hunav");
  b.add("hunav.time_to_reach_goal", "s", Better::kLower,
        "HuNavSim: total recorded time, whatever the outcome", [](C c) { return c.duration(); });
  b.add("hunav.avg_distance_to_closest_person", "m", Better::kHigher,
        "HuNavSim: sum over steps of min_k d_s, divided by all steps", [](C c) {
          if (!c.any_person || c.steps() == 0) return kNaN;
          double sum = 0;
          for (size_t i = 0; i < c.steps(); ++i)
            if (c.closest[i] >= 0) sum += c.closest_ds[i];
          return sum / static_cast<double>(c.steps());
        });
  b.add("hunav.minimum_distance_to_people", "m", Better::kHigher,
        "HuNavSim: min over t, k of d_c - r_r (not clamped)", [](C c) {
          double m = kInf;
          for (size_t i = 0; i < c.steps(); ++i)
            c.for_people(i, [&](size_t k, const sim::PersonState&) { m = std::min(m, hunav_distance(c, i, k)); });
          return c.any_person ? m : kNaN;
        });
  b.add("hunav.maximum_distance_to_people", "m", Better::kNone,
        "HuNavSim: max over t, k of d_c - r_r", [](C c) {
          double m = -kInf;
          for (size_t i = 0; i < c.steps(); ++i)
            c.for_people(i, [&](size_t k, const sim::PersonState&) { m = std::max(m, hunav_distance(c, i, k)); });
          return c.any_person ? m : kNaN;
        });
  b.add("hunav.intimate_space_intrusions", "%", Better::kLower,
        "HuNavSim: percent of all steps with closest d_c - r_r < 0.45 m",
        [](C c) { return hunav_intrusions(c, -kInf, c.params.intimate); });
  b.add("hunav.personal_space_intrusions", "%", Better::kLower, "HuNavSim: ... in [0.45, 1.2)",
        [](C c) { return hunav_intrusions(c, c.params.intimate, c.params.personal); });
  b.add("hunav.social_space_intrusions", "%", Better::kNone, "HuNavSim: ... in [1.2, 3.6)",
        [](C c) { return hunav_intrusions(c, c.params.personal, c.params.social); });
  b.add("hunav.group_intimate_space_intrusions", "%", Better::kLower,
        "HuNavSim: percent of all steps with nearest o-space centre - r_r < 0.45 m",
        [](C c) { return hunav_group_intrusions(c, -kInf, c.params.intimate); });
  b.add("hunav.group_personal_space_intrusions", "%", Better::kLower, "HuNavSim: ... [0.45, 1.2)",
        [](C c) { return hunav_group_intrusions(c, c.params.intimate, c.params.personal); });
  b.add("hunav.group_social_space_intrusions", "%", Better::kNone, "HuNavSim: ... [1.2, 3.6)",
        [](C c) { return hunav_group_intrusions(c, c.params.personal, c.params.social); });
  b.add("hunav.robot_on_person_collision", "steps", Better::kLower,
        "HuNavSim: steps x people with d_s < 0.02 m blamed on the robot by its angle rule",
        [](C c) { return hunav_collisions(c).robot; });
  b.add("hunav.person_on_robot_collision", "steps", Better::kLower,
        "HuNavSim: ... blamed on the person", [](C c) { return hunav_collisions(c).person; });
  b.add("hunav.time_not_moving", "s", Better::kLower,
        "HuNavSim: time with logged v < 0.001 m/s and w < 0.01 rad/s (signed w, as written)",
        [](C c) {
          double t = 0;
          for (size_t i = 1; i < c.robot.size(); ++i)
            if (c.robot[i].v < 0.001 && c.robot[i].w < 0.01) t += c.dt;
          return t;
        });
  b.add("hunav.avg_robot_linear_speed", "m/s", Better::kHigher, "HuNavSim: mean logged v",
        [](C c) { return mean_of(logged_speeds(c)); });
  b.add("hunav.avg_robot_angular_speed", "rad/s", Better::kNone,
        "HuNavSim: mean logged w (signed)", [](C c) {
          std::vector<double> w;
          for (size_t i = 1; i < c.robot.size(); ++i) w.push_back(c.robot[i].w);
          return mean_of(w);
        });
  b.add("hunav.avg_acceleration", "m/s^2", Better::kNone,
        "HuNavSim: sum of dv/dt over consecutive samples / number of samples (signed)",
        [](C c) { return hunav_acceleration_sum(c, 1); });
  b.add("hunav.avg_overacceleration", "m/s^3", Better::kNone,
        "HuNavSim: sum of (dv/dt)/dt / number of samples (its 'jerk', a known slip)",
        [](C c) { return hunav_acceleration_sum(c, 2); });
  b.add("hunav.completed", "0/1", Better::kHigher,
        "HuNavSim/SEAN: final position within the goal radius", [](C c) {
          return (c.robot.back().p - c.info.goal).norm() < c.goal_radius() ? 1.0 : 0.0;
        });
  b.add("hunav.social_force_on_agents", "m/s^2", Better::kLower,
        "HuNavSim: sum over recorded steps of sum_k |F(robot -> k)| (no dt)",
        [](C c) { return c.any_person ? force_sums(c, 1.0).on_people : kNaN; });
  b.add("hunav.social_force_on_robot", "m/s^2", Better::kLower,
        "HuNavSim: sum over recorded steps of sum_k |F(k -> robot)|",
        [](C c) { return c.any_person ? force_sums(c, 1.0).on_robot : kNaN; });
  b.add("hunav.social_work", "m/s^2", Better::kLower, "HuNavSim: sum over steps of social work",
        [](C c) { return force_sums(c, 1.0).work; });
  b.add("hunav.obstacle_force_on_robot", "m/s^2", Better::kLower,
        "HuNavSim: sum over steps of |F_obstacle(robot)|",
        [](C c) { return force_sums(c, 1.0).obstacle_on_robot; });
  b.add("hunav.obstacle_force_on_agents", "m/s^2", Better::kNone,
        "HuNavSim: sum over steps of the mean over people of |F_obstacle(k)|", [](C c) {
          if (!c.any_person) return kNaN;
          double sum = 0;
          for (size_t i = 0; i < c.steps(); ++i) {
            double s = 0;
            int n = 0;
            c.for_people(i, [&](size_t k, const sim::PersonState& p) {
              s += obstacle_force({p.position, p.velocity, c.person_radius(k)}, c.colliders).norm();
              ++n;
            });
            if (n > 0) sum += s / n;
          }
          return sum;
        });
}

}  // namespace socnav::eval::detail
