// Other tools' definitions where they differ from socnav's (see metrics_tools.cpp):
//   socnavbench.*  SocNavBench metrics/metrics_sim_utils.py and cost_functions.py
//   sean.*         SEAN 2.0 (as described in its paper and HuNavSim's notes on it)
#include <cmath>

#include "eval/catalogue.h"

namespace socnav::eval::detail {

using C = const MetricContext&;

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
  b.add("socnavbench.time_to_collision_min", "s", Better::kHigher,
        "SocNavBench: min over t, k of (d_c - r_r) / closing speed along the joining line, "
        "positive values only",
        [](C c) {
          double m = kInf;
          for (size_t i = 0; i < c.steps(); ++i)
            c.for_people(i, [&](size_t, const sim::PersonState& p) {
              sim::Vec2 d = c.robot[i + 1].p - p.position;
              double dist = d.norm();
              if (dist < 1e-9) return;
              double closing = (p.velocity - c.displacement_velocity[i]).dot(d / dist);
              double ttc = (dist - c.info.robot_radius) / closing;
              if (closing != 0 && ttc > 0) m = std::min(m, ttc);
            });
          return std::isfinite(m) ? m : kNaN;
        });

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
