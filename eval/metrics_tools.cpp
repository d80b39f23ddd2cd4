// HuNavSim's evaluator, reproduced output for output: hunav_evaluator/hunav_metrics.py and
// sfm.py of robotics-upo/hunav_sim, branch humble, commit afa9743 (2023-10-10), quirks included
// (docs/metrics.md, "HuNavSim", lists each). scripts/hunav-crosscheck runs that code on socnav
// episodes and compares.
//   hunav.*        this file
//   socnavbench.*, sean.*   metrics_tools_socnavbench.cpp
#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <optional>

#include "eval/catalogue.h"
#include "eval/sfm_forces.h"

namespace socnav::eval::detail {
namespace {

using C = const MetricContext&;

// What hunav_evaluator_node.py records, one sample per logged step (a trajectory.csv row; the
// start pose socnav prepends is not a sample): the robot and the people active at that step.
struct HunavAgent {
  sim::Vec2 p, velocity;
  double yaw = 0, radius = 0, linear_vel = 0;
  int group = -1;
};
struct HunavSample {
  double t = 0;
  sim::Vec2 p, velocity;  // velocity: v (cos yaw, sin yaw)
  double yaw = 0, linear_vel = 0, angular_vel = 0;
  std::vector<HunavAgent> agents;
};
using HunavRecording = std::vector<HunavSample>;

// HuNavSim's behaviour numbers (hunav_msgs/Agent.msg BEH_*), socnav's reactions by name.
constexpr const char* kBehaviours[] = {"regular", "impassive", "surprised",
                                       "scared",  "curious",   "threatening"};
constexpr int kBehaviourCount = static_cast<int>(std::size(kBehaviours));

// behaviour 0: every active person; 1..6: only people of that reaction, as
// hunav_evaluator_node.compute_metrics_behavior filters them, and none (no metrics file) when
// some sample has nobody of that behaviour.
const std::optional<HunavRecording>& recording(C c, int behaviour) {
  return c.memo<std::optional<HunavRecording>>(
      "hunav_recording:" + std::to_string(behaviour), [&]() -> std::optional<HunavRecording> {
        HunavRecording out;
        for (size_t i = 0; i < c.steps(); ++i) {
          const auto& step = c.log.steps[i];
          HunavSample s;
          s.t = step.t;
          s.p = {step.robot.pose.x, step.robot.pose.y};
          s.yaw = step.robot.pose.theta;
          s.linear_vel = step.robot.v;
          s.angular_vel = step.robot.w;
          s.velocity = s.linear_vel * sim::Vec2(std::cos(s.yaw), std::sin(s.yaw));
          c.for_people(i, [&](size_t k, const sim::PersonState& q) {
            if (behaviour > 0 && (k >= c.log.attributes.size() ||
                                  c.log.attributes[k].reaction != kBehaviours[behaviour - 1]))
              return;
            s.agents.push_back({q.position, q.velocity, q.heading, c.person_radius(k),
                                q.velocity.norm(), q.group});
          });
          if (behaviour > 0 && s.agents.empty()) return std::nullopt;
          out.push_back(std::move(s));
        }
        if (behaviour > 0 && out.empty()) return std::nullopt;
        return out;
      });
}

// One HuNavSim evaluation: the episode's context (radii, goal, walls, params) and the samples.
struct Hunav {
  C c;
  const HunavRecording& r;
  std::string key;  // memo key of this recording's shared sums
};

// hunav_metrics.euclidean_distance.
double distance(const sim::Vec2& a, const sim::Vec2& b) {
  double dx = a.x() - b.x(), dy = a.y() - b.y();
  return std::sqrt(dx * dx + dy * dy);
}
// d_c - r_r - r_a, as every HuNavSim distance metric but the maximum measures it.
double surface(C c, const HunavSample& s, const HunavAgent& a) {
  return distance(s.p, a.p) - c.info.robot_radius - a.radius;
}
// min over agents of the surface distance, clamped at 0; 10000 with nobody (its start value).
double closest_surface(C c, const HunavSample& s) {
  double m = 10000;
  for (const auto& a : s.agents) m = std::min(m, std::max(0.0, surface(c, s, a)));
  return m;
}
double normalize_angle(double a) {  // hunav_metrics.normalize_angle: (-pi, pi]
  while (a <= -M_PI) a += 2 * M_PI;
  while (a > M_PI) a -= 2 * M_PI;
  return a;
}
double total_time(const HunavRecording& r) { return r.empty() ? kNaN : r.back().t - r.front().t; }

// Share (percent) of samples whose value is in [lo, hi); HuNavSim's indicator_function.
template <class F>
double percent_in(const HunavRecording& r, double lo, double hi, F value) {
  if (r.empty()) return kNaN;
  double in = 0;
  for (const auto& s : r) {
    std::optional<double> v = value(s);
    if (!v) return kNaN;
    if (*v >= lo && *v < hi) in += 1;
  }
  return in / static_cast<double>(r.size()) * 100.0;
}

// group_space_intrusions: the groups of the first sample; per sample the nearest o-space centre
// (mean of each member's point 1.5 m ahead) minus r_r. 0 without groups (HuNavSim's return);
// NaN when a group has no member in some sample (HuNavSim divides by zero there).
double group_intrusions(const Hunav& h, double lo, double hi) {
  C c = h.c;
  const HunavRecording& r = h.r;
  if (r.empty()) return kNaN;
  std::vector<int> groups;
  for (const auto& a : r.front().agents)
    if (a.group != -1 && std::find(groups.begin(), groups.end(), a.group) == groups.end())
      groups.push_back(a.group);
  if (groups.empty()) return 0.0;
  return percent_in(r, lo, hi, [&](const HunavSample& s) -> std::optional<double> {
    double m = 10000;
    for (int g : groups) {
      double x = 0, y = 0;
      int n = 0;
      for (const auto& a : s.agents) {
        if (a.group != g) continue;
        x += a.p.x() + c.params.group_ahead * std::cos(a.yaw);
        y += a.p.y() + c.params.group_ahead * std::sin(a.yaw);
        ++n;
      }
      if (n == 0) return std::nullopt;
      m = std::min(m, distance(s.p, {x / n, y / n}) - c.info.robot_radius);
    }
    return m;
  });
}

// hunav_metrics.collisions: sample x agent pairs with surface distance < 0.02 m, blamed by
// comparing the robot's bearing from the person (atan2(y, x)) with the person's bearing from
// the robot as written (atan2(x, y)), and the speeds.
struct Collisions {
  double robot = 0, person = 0;
};
Collisions collisions(const Hunav& h) {
  C c = h.c;
  Collisions out;
  for (const auto& s : h.r) {
    for (const auto& a : s.agents) {
      if (surface(c, s, a) >= 0.02) continue;
      double rx = s.p.x() - a.p.x(), ry = s.p.y() - a.p.y();
      double alpha = std::abs(std::atan2(-rx * std::sin(a.yaw) + ry * std::cos(a.yaw),
                                         rx * std::cos(a.yaw) + ry * std::sin(a.yaw)));
      double alpha2 = std::abs(std::atan2(-rx * std::cos(s.yaw) - ry * std::sin(s.yaw),
                                          rx * std::sin(s.yaw) - ry * std::cos(s.yaw)));
      double rv = s.linear_vel, av = a.linear_vel;
      if (alpha < alpha2 && rv != av)
        out.robot += 1;
      else if (alpha > alpha2 && rv != av)
        out.person += 1;
      else if (alpha == alpha2 && rv == av) {
        out.robot += 1;
        out.person += 1;
      }
    }
  }
  return out;
}

// avg_acceleration (power 1) and avg_overacceleration (power 2): sum over consecutive samples
// of |dv / dt^power| with dt from the time stamps, divided by the number of samples.
double acceleration(const Hunav& h, int power) {
  const HunavRecording& r = h.r;
  if (r.empty()) return kNaN;
  double sum = 0;
  for (size_t i = 0; i + 1 < r.size(); ++i) {
    double dt = r[i + 1].t - r[i].t;
    if (dt == 0) continue;
    double a = (r[i + 1].linear_vel - r[i].linear_vel) / dt;
    sum += std::abs(power == 1 ? a : a / dt);
  }
  return sum / static_cast<double>(r.size());
}

// sfm.py's forces. Its accumulators are float32 numpy arrays (the pair force itself is float64),
// so sums and moduli of sums are rounded to float where numpy rounds them (NumPy 1.x rules).
SfmAgent sfm_agent(C c, const HunavSample& s) { return {s.p, s.velocity, c.info.robot_radius}; }
SfmAgent sfm_agent(const HunavAgent& a) { return {a.p, a.velocity, a.radius}; }
const SfmParams& hunav_sfm() {
  static const SfmParams p = [] {
    SfmParams q;
    q.hunav_angle = true;
    return q;
  }();
  return p;
}
struct Float2 {
  float x = 0, y = 0;
  void add(const sim::Vec2& v) {  // float32_array += float64_array
    x = static_cast<float>(static_cast<double>(x) + v.x());
    y = static_cast<float>(static_cast<double>(y) + v.y());
  }
  float norm() const { return std::sqrt(x * x + y * y); }  // np.linalg.norm of a float32 array
};
// computeObstacleForce with closest_obs = the nearest point of the map's walls (none: zero).
float obstacle_modulus(C c, const SfmAgent& agent) {
  std::optional<sim::Vec2> q = nearest_wall_point(agent.position, c.colliders);
  Float2 f;
  if (q) {
    sim::Vec2 d = agent.position - *q;
    double dist = d.norm();
    f.add(hunav_sfm().factor_obstacle *
          std::exp(-(dist - agent.radius) / hunav_sfm().sigma_obstacle) * (d / dist));
  }
  return f.norm();
}
struct HunavForces {
  double on_agents = 0, on_robot = 0, work = 0, obstacle_on_robot = 0;
};
const HunavForces& forces(const Hunav& h) {
  C c = h.c;
  return c.memo<HunavForces>("hunav_forces:" + h.key, [&] {
    HunavForces out;
    for (const auto& s : h.r) {
      SfmAgent robot = sfm_agent(c, s);
      double on_agents = 0, on_robot = 0;
      Float2 sum_on_robot;
      for (const auto& a : s.agents) {
        SfmAgent agent = sfm_agent(a);
        sim::Vec2 f = social_force(agent, robot, hunav_sfm());
        on_robot += f.norm();
        sum_on_robot.add(f);
        on_agents += social_force(robot, agent, hunav_sfm()).norm();
      }
      float obstacle = obstacle_modulus(c, robot);
      out.on_agents += on_agents;
      out.on_robot += on_robot;
      out.obstacle_on_robot += obstacle;
      float wr = sum_on_robot.norm() + obstacle;  // float32 + float32
      out.work += static_cast<double>(wr) + on_agents;
    }
    return out;
  });
}

}  // namespace

void add_hunav_metrics(CatalogueBuilder& b) {
  b.set_family("hunav");
  // Each output once over every person, then per HuNavSim behaviour (its metrics_beh_N files).
  struct Output {
    std::string name, unit;
    Better better;
    std::string summary;
    std::function<double(const Hunav&)> fn;
  };
  std::vector<Output> outputs;
  auto add = [&](std::string name, std::string unit, Better better, std::string summary,
                 std::function<double(const Hunav&)> fn) {
    outputs.push_back(
        {std::move(name), std::move(unit), better, std::move(summary), std::move(fn)});
  };
  add("time_to_reach_goal", "s", Better::kLower,
      "HuNavSim: last minus first sample time, whatever the outcome",
      [](const Hunav& h) { return total_time(h.r); });
  add("path_length", "m", Better::kLower, "HuNavSim: sum of steps between samples",
      [](const Hunav& h) {
        const HunavRecording& r = h.r;
        double l = 0;
        for (size_t i = 0; i + 1 < r.size(); ++i) l += distance(r[i + 1].p, r[i].p);
        return l;
      });
  add("cumulative_heading_changes", "rad", Better::kLower,
      "HuNavSim: sum of |normalize(yaw_i - yaw_i+1)| between samples", [](const Hunav& h) {
        const HunavRecording& r = h.r;
        double sum = 0;
        for (size_t i = 0; i + 1 < r.size(); ++i)
          sum += std::abs(normalize_angle(r[i].yaw - r[i + 1].yaw));
        return sum;
      });
  add("avg_distance_to_closest_person", "m", Better::kHigher,
      "HuNavSim: sum over samples with people of max(0, min d_s), divided by all samples",
      [](const Hunav& h) {
        C c = h.c;
        const HunavRecording& r = h.r;
        if (r.empty()) return kNaN;
        double sum = 0;
        for (const auto& s : r)
          if (!s.agents.empty()) sum += closest_surface(c, s);
        return sum / static_cast<double>(r.size());
      });
  add("minimum_distance_to_people", "m", Better::kHigher,
      "HuNavSim: min over samples and people of max(0, d_s)", [](const Hunav& h) {
        C c = h.c;
        double m = kInf;
        for (const auto& s : h.r)
          for (const auto& a : s.agents) m = std::min(m, std::max(0.0, surface(c, s, a)));
        return std::isfinite(m) ? m : kNaN;
      });
  add("maximum_distance_to_people", "m", Better::kNone,
      "HuNavSim: max over samples and people of d_c - r_r", [](const Hunav& h) {
        C c = h.c;
        double m = -kInf;
        for (const auto& s : h.r)
          for (const auto& a : s.agents) m = std::max(m, distance(s.p, a.p) - c.info.robot_radius);
        return std::isfinite(m) ? m : kNaN;
      });
  struct Zone {
    const char* id;
    const char* summary;
    Better better;
    double MetricParams::*lo;
    double MetricParams::*hi;
  };
  for (const Zone& z :
       {Zone{"intimate", "[0, intimate)", Better::kLower, nullptr, &MetricParams::intimate},
        Zone{"personal", "[intimate, personal)", Better::kLower, &MetricParams::intimate,
             &MetricParams::personal},
        Zone{"social", "[personal, social)", Better::kNone, &MetricParams::personal,
             &MetricParams::social}}) {
    auto lo = [z](C c) { return z.lo ? c.params.*z.lo : -kInf; };
    auto hi = [z](C c) { return c.params.*z.hi; };
    add(std::string(z.id) + "_space_intrusions", "%", z.better,
        std::string("HuNavSim: percent of samples whose clamped closest d_s is in ") + z.summary +
            " (no people: public)",
        [lo, hi](const Hunav& h) {
          C c = h.c;
          return percent_in(
              h.r, lo(h.c), hi(h.c),
              [&](const HunavSample& s) -> std::optional<double> { return closest_surface(c, s); });
        });
    add(std::string("group_") + z.id + "_space_intrusions", "%", z.better,
        std::string("HuNavSim: percent of samples whose nearest o-space centre - r_r is in ") +
            z.summary + " (0 without groups)",
        [lo, hi](const Hunav& h) { return group_intrusions(h, lo(h.c), hi(h.c)); });
  }
  add("completed", "0/1", Better::kHigher,
      "HuNavSim/SEAN: final distance to the goal below the profile's goal radius",
      [](const Hunav& h) {
        C c = h.c;
        const HunavRecording& r = h.r;
        if (r.empty()) return kNaN;
        return distance(r.back().p, c.info.goal) - c.goal_radius() < 0 ? 1.0 : 0.0;
      });
  add("minimum_distance_to_target", "m", Better::kLower,
      "HuNavSim: min over samples of the distance to the goal", [](const Hunav& h) {
        C c = h.c;
        double m = 10000;
        for (const auto& s : h.r) m = std::min(m, distance(s.p, c.info.goal));
        return m;
      });
  add("final_distance_to_target", "m", Better::kLower,
      "HuNavSim: distance from the last sample to the goal", [](const Hunav& h) {
        C c = h.c;
        const HunavRecording& r = h.r;
        return r.empty() ? kNaN : distance(r.back().p, c.info.goal);
      });
  add("robot_on_person_collision", "samples", Better::kLower,
      "HuNavSim: samples x people with d_s < 0.02 m blamed on the robot by its angle rule",
      [](const Hunav& h) { return collisions(h).robot; });
  add("person_on_robot_collision", "samples", Better::kLower, "HuNavSim: ... blamed on the person",
      [](const Hunav& h) { return collisions(h).person; });
  add("time_not_moving", "s", Better::kLower,
      "HuNavSim: samples with v < 0.01 m/s and w < 0.02 rad/s (signed w, as written) times "
      "total time / samples",
      [](const Hunav& h) {
        const HunavRecording& r = h.r;
        if (r.empty()) return kNaN;
        double count = 0;
        for (const auto& s : r)
          if (s.linear_vel < 0.01 && s.angular_vel < 0.02) count += 1;
        return total_time(r) / static_cast<double>(r.size()) * count;
      });
  add("avg_robot_linear_speed", "m/s", Better::kHigher, "HuNavSim: mean v over samples",
      [](const Hunav& h) {
        std::vector<double> v;
        for (const auto& s : h.r) v.push_back(s.linear_vel);
        return mean_of(v);
      });
  add("avg_robot_angular_speed", "rad/s", Better::kNone, "HuNavSim: mean |w| over samples",
      [](const Hunav& h) {
        std::vector<double> w;
        for (const auto& s : h.r) w.push_back(std::abs(s.angular_vel));
        return mean_of(w);
      });
  add("avg_acceleration", "m/s^2", Better::kNone,
      "HuNavSim: sum of |dv/dt| between samples / number of samples",
      [](const Hunav& h) { return acceleration(h, 1); });
  add("avg_overacceleration", "m/s^3", Better::kNone,
      "HuNavSim: sum of |dv/dt / dt| between samples / number of samples (its 'jerk')",
      [](const Hunav& h) { return acceleration(h, 2); });
  add("avg_pedestrian_velocity", "m/s", Better::kNone,
      "HuNavSim: sum of people's speeds / (samples x people in the first sample); NaN where "
      "HuNavSim divides by zero (a sample without people)",
      [](const Hunav& h) {
        const HunavRecording& r = h.r;
        if (r.empty()) return kNaN;
        double sum = 0;
        for (const auto& s : r) {
          if (s.agents.empty()) return kNaN;
          for (const auto& a : s.agents) sum += a.linear_vel;
        }
        return sum / static_cast<double>(r.size() * r.front().agents.size());
      });
  add("avg_closest_pedestrian_velocity", "m/s", Better::kNone,
      "HuNavSim: mean over samples of the speed of the person with the smallest d_c (0 with "
      "nobody)",
      [](const Hunav& h) {
        const HunavRecording& r = h.r;
        if (r.empty()) return kNaN;
        double sum = 0;
        for (const auto& s : r) {
          double m = 10000, speed = 0;
          for (const auto& a : s.agents) {
            double d = distance(s.p, a.p);
            if (d < m) {
              m = d;
              speed = a.linear_vel;
            }
          }
          sum += speed;
        }
        return sum / static_cast<double>(r.size());
      });
  add("social_force_on_agents", "m/s^2", Better::kLower,
      "HuNavSim: sum over samples of sum_k |F(robot -> k)| (sfm.py's interaction angle)",
      [](const Hunav& h) { return forces(h).on_agents; });
  add("social_force_on_robot", "m/s^2", Better::kLower,
      "HuNavSim: sum over samples of sum_k |F(k -> robot)|",
      [](const Hunav& h) { return forces(h).on_robot; });
  add("social_work", "m/s^2", Better::kLower,
      "HuNavSim: sum over samples of |sum_k F(k -> robot)| + |F_obstacle| + sum_k |F(robot -> k)|",
      [](const Hunav& h) { return forces(h).work; });
  add("obstacle_force_on_robot", "m/s^2", Better::kLower,
      "HuNavSim: sum over samples of |F_obstacle(robot)| from the nearest wall point",
      [](const Hunav& h) { return forces(h).obstacle_on_robot; });
  add("obstacle_force_on_agents", "m/s^2", Better::kNone,
      "HuNavSim: sum over samples of the mean over people of |F_obstacle(k)|; NaN where "
      "HuNavSim divides by zero (a sample without people)",
      [](const Hunav& h) {
        C c = h.c;
        const HunavRecording& r = h.r;
        double sum = 0;
        for (const auto& s : r) {
          if (s.agents.empty()) return kNaN;
          double avg = 0;
          for (const auto& a : s.agents) avg += obstacle_modulus(c, sfm_agent(a));
          sum += avg / static_cast<double>(s.agents.size());
        }
        return r.empty() ? kNaN : sum;
      });
  for (const auto& o : outputs)
    b.add("hunav." + o.name, o.unit, o.better, o.summary, [fn = o.fn](C c) {
      return fn(Hunav{c, *recording(c, 0), "all"});
    });
  for (int beh = 1; beh <= kBehaviourCount; ++beh)
    for (const auto& o : outputs)
      b.add("hunav.beh_" + std::to_string(beh) + "." + o.name, o.unit, o.better,
            std::string("HuNavSim metrics_beh_") + std::to_string(beh) + " (" +
                kBehaviours[beh - 1] + " people only; NaN when a sample has none): " + o.summary,
            [fn = o.fn, beh](C c) {
              const auto& r = recording(c, beh);
              return r ? fn(Hunav{c, *r, std::to_string(beh)}) : kNaN;
            });
}

}  // namespace socnav::eval::detail
