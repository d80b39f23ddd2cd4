// Other tools' definitions where they differ from socnav's (see metrics_tools.cpp):
//   socnavbench.*  SocNavBench metrics/metrics_sim_utils.py and cost_functions.py (CMU-TBD/
//                  SocNavBench 2724ea8; docs/metrics.md names the function each follows)
//   sean.*         SEAN 2.0 (as described in its paper and HuNavSim's notes on it)
#include <cmath>

#include "eval/catalogue.h"

namespace socnav::eval::detail {

using C = const MetricContext&;

namespace {

// SocNavBench's robot termination_cause (agents/agent_base.py): success ends the episode (and
// wins over a collision in the same step); an obstacle collision ends it; a pedestrian
// collision does not (keep_episode_running), and _collision_in_group resets the cause to
// "Timeout" at the next step without one, so the cause is "Pedestrian Collision" only when the
// final step has a counted person collision.
enum class Termination { kSuccess, kPedestrianCollision, kObstacleCollision, kTimeout };
Termination termination_cause(C c) {
  if (c.success()) return Termination::kSuccess;
  for (const auto& x : c.collisions)
    if (x.wall) return Termination::kObstacleCollision;
  if (!c.collisions.empty() && c.steps() > 0 &&
      std::abs(c.collisions.back().t - c.log.steps.back().t) < 1e-9)
    return Termination::kPedestrianCollision;
  return Termination::kTimeout;
}

}  // namespace

void add_socnavbench_sean_metrics(CatalogueBuilder& b) {
  b.set_family("socnavbench");
  b.add("socnavbench.path_irregularity", "rad", Better::kLower,
        "SocNavBench (stated intent): mean over samples of |angle between heading and the ray "
        "to the goal|",
        [](C c) {
          std::vector<double> a;
          for (const auto& r : c.robot) {
            sim::Vec2 d = c.info.goal - r.p;
            if (d.norm() < 1e-9) continue;
            a.push_back(std::abs(sim::wrap_angle(std::atan2(d.y(), d.x()) - r.theta)));
          }
          return mean_of(a);
        });
  b.add("socnavbench.goal_traversal_ratio", "-", Better::kLower,
        "SocNavBench: |x(T) - g| / |x(0) - g|", [](C c) {
          double d0 = (c.info.start - c.info.goal).norm();
          return d0 > 1e-9 ? (c.robot.back().p - c.info.goal).norm() / d0 : kNaN;
        });
  b.add("socnavbench.motion_energy", "m^2/s^2", Better::kLower,
        "SocNavBench: sum over steps of |v|^2 (no dt)", [](C c) {
          if (c.steps() == 0) return kNaN;
          double e = 0;
          for (const auto& v : c.displacement_velocity) e += v.squaredNorm();
          return e;
        });
  b.add("socnavbench.path_length_ratio", "-", Better::kLower,
        "SocNavBench cost_functions.path_length_ratio: (l + 1e-5) / |g - x(0)|", [](C c) {
          double straight = (c.info.goal - c.info.start).norm();
          return straight > 0 ? (c.path_length() + 1e-5) / straight : kNaN;
        });
  b.add("socnavbench.path_irregularity_as_coded", "rad", Better::kLower,
        "SocNavBench cost_functions.path_irregularity as shipped: mean over samples of the "
        "angle between g' - x and x itself (g' = the last pose on success)",
        [](C c) {
          if (c.robot.empty()) return kNaN;
          const sim::Vec2 g = c.success() ? c.robot.back().p : c.info.goal;
          double sum = 0;
          for (const auto& r : c.robot) {
            sim::Vec2 to_goal = g - r.p;
            double cos_theta = to_goal.dot(r.p) / (to_goal.norm() * r.p.norm() + 1e-10);
            sum += std::abs(std::acos(cos_theta));
          }
          return sum / static_cast<double>(c.robot.size());
        });
  b.add("socnavbench.time_to_collision_min", "s", Better::kHigher,
        "SocNavBench metrics_sim_utils.time_to_collision: min over t, k of (d_c - r_r) / the "
        "closing speed along the joining line, people's velocities from position differences "
        "(first sample 0), the robot's lagged one step; positive values only",
        [](C c) {
          const size_t T = c.steps();
          if (T == 0) return kNaN;
          double m = kInf;
          std::vector<bool> seen;
          std::vector<sim::Vec2> last;  // each person's previous active position
          for (size_t i = 0; i < T; ++i) {
            const auto& people = c.log.steps[i].people;
            seen.resize(people.size(), false);
            last.resize(people.size(), sim::Vec2(0, 0));
            // robot_inst_vels[sim_step - 1] before the increment: index i - 1, and numpy's -1
            // (the episode's last displacement) at the first step.
            const sim::Vec2 robot_v = c.displacement_velocity[i == 0 ? T - 1 : i - 1];
            for (size_t k = 0; k < people.size(); ++k) {
              if (!people[k].active) continue;
              const sim::Vec2 p = people[k].position;
              const sim::Vec2 v = seen[k] ? sim::Vec2((p - last[k]) / c.dt) : sim::Vec2(0, 0);
              seen[k] = true;
              last[k] = p;
              sim::Vec2 d = c.robot[i + 1].p - p;
              double dist = d.norm();
              if (dist < 1e-12) continue;  // numpy: 0/0 -> NaN, dropped by ttc > 0
              double closing = (v - robot_v).dot(d / dist);
              double ttc = (dist - c.info.robot_radius) / closing;
              if (closing != 0 && ttc > 0) m = std::min(m, ttc);
            }
          }
          return std::isfinite(m) ? m : kNaN;
        });
  b.add("socnavbench.sim_time_budget", "s", Better::kNone,
        "SocNavBench metrics_sim_utils.sim_time_budget: the episode's time limit",
        [](C c) { return c.info.time_limit; });
  b.add("socnavbench.termination_pedestrian_collision", "0/1", Better::kLower,
        "SocNavBench termination_cause == 'Pedestrian Collision': the last step has a counted "
        "person collision and the robot did not arrive",
        [](C c) { return termination_cause(c) == Termination::kPedestrianCollision ? 1.0 : 0.0; });
  b.add("socnavbench.termination_obstacle_collision", "0/1", Better::kLower,
        "SocNavBench termination_cause == 'Obstacle Collision': a wall contact before arrival",
        [](C c) { return termination_cause(c) == Termination::kObstacleCollision ? 1.0 : 0.0; });
  b.add("socnavbench.termination_timeout", "0/1", Better::kLower,
        "SocNavBench termination_cause == 'Timeout': none of the others (its default cause)",
        [](C c) { return termination_cause(c) == Termination::kTimeout ? 1.0 : 0.0; });

  b.set_family("sean");
  b.add("sean.path_irregularity", "deg", Better::kLower,
        "SEAN 2.0: cumulative heading change in degrees",
        [](C c) { return heading_change(c) * 180.0 / M_PI; });
  b.add("sean.path_efficiency", "-", Better::kLower, "SEAN 2.0: l / l* (geodesic)", [](C c) {
    double ls = c.reference_length();
    return std::isfinite(ls) && ls > 0 ? c.path_length() / ls : kNaN;
  });
  b.add("sean.time_not_moving", "s", Better::kLower,
        "SEAN 2.0: whole still_window s windows in which the robot moved less than "
        "still_distance m, times the window",
        [](C c) {
          long n = std::lround(c.params.still_window / c.dt);
          if (n <= 0) return kNaN;
          double t = 0;
          for (size_t a = 0; a + n < c.robot.size(); a += n)
            if ((c.robot[a + n].p - c.robot[a].p).norm() < c.params.still_distance)
              t += c.params.still_window;
          return t;
        });
}

}  // namespace socnav::eval::detail
