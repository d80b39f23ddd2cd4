// HuNavSim's evaluator, reproduced output for output: hunav_evaluator/hunav_metrics.py and
// sfm.py of robotics-upo/hunav_sim, branch humble, commit afa9743 (2023-10-10), quirks included
// (docs/metrics.md, "HuNavSim", lists each). scripts/hunav-crosscheck runs that code on socnav
// episodes and compares.
//   hunav.*        this file
//   socnavbench.*, sean.*   metrics_tools_socnavbench.cpp
#include <algorithm>
#include <cmath>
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

const HunavRecording& recording(C c) {
  return c.memo<HunavRecording>("hunav_recording", [&] {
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
        s.agents.push_back({q.position, q.velocity, q.heading, c.person_radius(k),
                            q.velocity.norm(), q.group});
      });
      out.push_back(std::move(s));
    }
    return out;
  });
}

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
double group_intrusions(C c, double lo, double hi) {
  const HunavRecording& r = recording(c);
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
Collisions collisions(C c) {
  Collisions out;
  for (const auto& s : recording(c)) {
    for (const auto& a : s.agents) {
      if (surface(c, s, a) >= 0.02) continue;
      double rx = s.p.x() - a.p.x(), ry = s.p.y() - a.p.y();
      double alpha = std::abs(std::atan2(-rx * std::sin(a.yaw) + ry * std::cos(a.yaw),
                                         rx * std::cos(a.yaw) + ry * std::sin(a.yaw)));
      double alpha2 = std::abs(std::atan2(-rx * std::cos(s.yaw) - ry * std::sin(s.yaw),
                                          rx * std::sin(s.yaw) - ry * std::cos(s.yaw)));
      double rv = s.linear_vel, av = a.linear_vel;
      if (alpha < alpha2 && rv != av) out.robot += 1;
      else if (alpha > alpha2 && rv != av) out.person += 1;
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
double acceleration(C c, int power) {
  const HunavRecording& r = recording(c);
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
SfmAgent sfm_agent(const sim::Vec2& p, const sim::Vec2& v, double radius) { return {p, v, radius}; }
SfmAgent sfm_agent(C c, const HunavSample& s) {
  return sfm_agent(s.p, s.velocity, c.info.robot_radius);
}
SfmAgent sfm_agent(const HunavAgent& a) { return sfm_agent(a.p, a.velocity, a.radius); }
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
    f.add(hunav_sfm().factor_obstacle * std::exp(-(dist - agent.radius) / hunav_sfm().sigma_obstacle) *
          (d / dist));
  }
  return f.norm();
}
double pair_modulus(const SfmAgent& from, const SfmAgent& on) {
  return social_force(from, on, hunav_sfm()).norm();
}

struct HunavForces {
  double on_agents = 0, on_robot = 0, work = 0, obstacle_on_robot = 0;
};
const HunavForces& forces(C c) {
  return c.memo<HunavForces>("hunav_forces", [&] {
    HunavForces out;
    for (const auto& s : recording(c)) {
      SfmAgent robot = sfm_agent(c, s);
      double on_agents = 0, on_robot = 0;
      Float2 sum_on_robot;
      for (const auto& a : s.agents) {
        SfmAgent agent = sfm_agent(a);
        sim::Vec2 f = social_force(agent, robot, hunav_sfm());
        on_robot += f.norm();
        sum_on_robot.add(f);
        on_agents += pair_modulus(robot, agent);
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
  b.add("hunav.time_to_reach_goal", "s", Better::kLower,
        "HuNavSim: last minus first sample time, whatever the outcome",
        [](C c) { return total_time(recording(c)); });
  b.add("hunav.path_length", "m", Better::kLower, "HuNavSim: sum of steps between samples",
        [](C c) {
          const HunavRecording& r = recording(c);
          double l = 0;
          for (size_t i = 0; i + 1 < r.size(); ++i) l += distance(r[i + 1].p, r[i].p);
          return l;
        });
  b.add("hunav.cumulative_heading_changes", "rad", Better::kLower,
        "HuNavSim: sum of |normalize(yaw_i - yaw_i+1)| between samples", [](C c) {
          const HunavRecording& r = recording(c);
          double sum = 0;
          for (size_t i = 0; i + 1 < r.size(); ++i)
            sum += std::abs(normalize_angle(r[i].yaw - r[i + 1].yaw));
          return sum;
        });
  b.add("hunav.avg_distance_to_closest_person", "m", Better::kHigher,
        "HuNavSim: sum over samples with people of max(0, min d_s), divided by all samples",
        [](C c) {
          const HunavRecording& r = recording(c);
          if (r.empty()) return kNaN;
          double sum = 0;
          for (const auto& s : r)
            if (!s.agents.empty()) sum += closest_surface(c, s);
          return sum / static_cast<double>(r.size());
        });
  b.add("hunav.minimum_distance_to_people", "m", Better::kHigher,
        "HuNavSim: min over samples and people of max(0, d_s)", [](C c) {
          double m = kInf;
          for (const auto& s : recording(c))
            for (const auto& a : s.agents) m = std::min(m, std::max(0.0, surface(c, s, a)));
          return std::isfinite(m) ? m : kNaN;
        });
  b.add("hunav.maximum_distance_to_people", "m", Better::kNone,
        "HuNavSim: max over samples and people of d_c - r_r", [](C c) {
          double m = -kInf;
          for (const auto& s : recording(c))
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
  for (const Zone& z : {Zone{"intimate", "[0, intimate)", Better::kLower, nullptr,
                             &MetricParams::intimate},
                        Zone{"personal", "[intimate, personal)", Better::kLower, &MetricParams::intimate,
                             &MetricParams::personal},
                        Zone{"social", "[personal, social)", Better::kNone, &MetricParams::personal,
                             &MetricParams::social}}) {
    auto lo = [z](C c) { return z.lo ? c.params.*z.lo : -kInf; };
    auto hi = [z](C c) { return c.params.*z.hi; };
    b.add(std::string("hunav.") + z.id + "_space_intrusions", "%", z.better,
          std::string("HuNavSim: percent of samples whose clamped closest d_s is in ") + z.summary +
              " (no people: public)",
          [lo, hi](C c) {
            return percent_in(recording(c), lo(c), hi(c),
                              [&](const HunavSample& s) -> std::optional<double> {
                                return closest_surface(c, s);
                              });
          });
    b.add(std::string("hunav.group_") + z.id + "_space_intrusions", "%", z.better,
          std::string("HuNavSim: percent of samples whose nearest o-space centre - r_r is in ") +
              z.summary + " (0 without groups)",
          [lo, hi](C c) { return group_intrusions(c, lo(c), hi(c)); });
  }
  b.add("hunav.completed", "0/1", Better::kHigher,
        "HuNavSim/SEAN: final distance to the goal below the profile's goal radius", [](C c) {
          const HunavRecording& r = recording(c);
          if (r.empty()) return kNaN;
          return distance(r.back().p, c.info.goal) - c.goal_radius() < 0 ? 1.0 : 0.0;
        });
  b.add("hunav.minimum_distance_to_target", "m", Better::kLower,
        "HuNavSim: min over samples of the distance to the goal", [](C c) {
          double m = 10000;
          for (const auto& s : recording(c)) m = std::min(m, distance(s.p, c.info.goal));
          return m;
        });
  b.add("hunav.final_distance_to_target", "m", Better::kLower,
        "HuNavSim: distance from the last sample to the goal", [](C c) {
          const HunavRecording& r = recording(c);
          return r.empty() ? kNaN : distance(r.back().p, c.info.goal);
        });
  b.add("hunav.robot_on_person_collision", "samples", Better::kLower,
        "HuNavSim: samples x people with d_s < 0.02 m blamed on the robot by its angle rule",
        [](C c) { return collisions(c).robot; });
  b.add("hunav.person_on_robot_collision", "samples", Better::kLower,
        "HuNavSim: ... blamed on the person", [](C c) { return collisions(c).person; });
  b.add("hunav.time_not_moving", "s", Better::kLower,
        "HuNavSim: samples with v < 0.01 m/s and w < 0.02 rad/s (signed w, as written) times "
        "total time / samples",
        [](C c) {
          const HunavRecording& r = recording(c);
          if (r.empty()) return kNaN;
          double count = 0;
          for (const auto& s : r)
            if (s.linear_vel < 0.01 && s.angular_vel < 0.02) count += 1;
          return total_time(r) / static_cast<double>(r.size()) * count;
        });
  b.add("hunav.avg_robot_linear_speed", "m/s", Better::kHigher, "HuNavSim: mean v over samples",
        [](C c) {
          std::vector<double> v;
          for (const auto& s : recording(c)) v.push_back(s.linear_vel);
          return mean_of(v);
        });
  b.add("hunav.avg_robot_angular_speed", "rad/s", Better::kNone,
        "HuNavSim: mean |w| over samples", [](C c) {
          std::vector<double> w;
          for (const auto& s : recording(c)) w.push_back(std::abs(s.angular_vel));
          return mean_of(w);
        });
  b.add("hunav.avg_acceleration", "m/s^2", Better::kNone,
        "HuNavSim: sum of |dv/dt| between samples / number of samples",
        [](C c) { return acceleration(c, 1); });
  b.add("hunav.avg_overacceleration", "m/s^3", Better::kNone,
        "HuNavSim: sum of |dv/dt / dt| between samples / number of samples (its 'jerk')",
        [](C c) { return acceleration(c, 2); });
  b.add("hunav.avg_pedestrian_velocity", "m/s", Better::kNone,
        "HuNavSim: sum of people's speeds / (samples x people in the first sample); NaN where "
        "HuNavSim divides by zero (a sample without people)",
        [](C c) {
          const HunavRecording& r = recording(c);
          if (r.empty()) return kNaN;
          double sum = 0;
          for (const auto& s : r) {
            if (s.agents.empty()) return kNaN;
            for (const auto& a : s.agents) sum += a.linear_vel;
          }
          return sum / static_cast<double>(r.size() * r.front().agents.size());
        });
  b.add("hunav.avg_closest_pedestrian_velocity", "m/s", Better::kNone,
        "HuNavSim: mean over samples of the speed of the person with the smallest d_c (0 with "
        "nobody)",
        [](C c) {
          const HunavRecording& r = recording(c);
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
  b.add("hunav.social_force_on_agents", "m/s^2", Better::kLower,
        "HuNavSim: sum over samples of sum_k |F(robot -> k)| (sfm.py's interaction angle)",
        [](C c) { return forces(c).on_agents; });
  b.add("hunav.social_force_on_robot", "m/s^2", Better::kLower,
        "HuNavSim: sum over samples of sum_k |F(k -> robot)|",
        [](C c) { return forces(c).on_robot; });
  b.add("hunav.social_work", "m/s^2", Better::kLower,
        "HuNavSim: sum over samples of |sum_k F(k -> robot)| + |F_obstacle| + sum_k |F(robot -> k)|",
        [](C c) { return forces(c).work; });
  b.add("hunav.obstacle_force_on_robot", "m/s^2", Better::kLower,
        "HuNavSim: sum over samples of |F_obstacle(robot)| from the nearest wall point",
        [](C c) { return forces(c).obstacle_on_robot; });
  b.add("hunav.obstacle_force_on_agents", "m/s^2", Better::kNone,
        "HuNavSim: sum over samples of the mean over people of |F_obstacle(k)|; NaN where "
        "HuNavSim divides by zero (a sample without people)",
        [](C c) {
          const HunavRecording& r = recording(c);
          double sum = 0;
          for (const auto& s : r) {
            if (s.agents.empty()) return kNaN;
            double avg = 0;
            for (const auto& a : s.agents) avg += obstacle_modulus(c, sfm_agent(a));
            sum += avg / static_cast<double>(s.agents.size());
          }
          return r.empty() ? kNaN : sum;
        });
}

}  // namespace socnav::eval::detail
