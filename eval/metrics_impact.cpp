// Human impact and interaction: social forces between robot and people (HuNavSim's SFM terms),
// social work, pedestrian speeds, yield / backup ratios, being looked at; how far replayed people
// drifted from their recording.
#include <algorithm>
#include <cmath>

#include "eval/catalogue.h"
#include "eval/sfm_forces.h"

namespace socnav::eval::detail {
namespace {

using C = const MetricContext&;

SfmAgent robot_agent(C c, size_t i) {
  return {c.robot[i + 1].p, c.robot[i + 1].velocity(), c.info.robot_radius};
}
SfmAgent person_agent(C c, size_t i, size_t k) {
  const auto& p = c.log.steps[i].people[k];
  return {p.position, p.velocity, c.person_radius(k)};
}

// Ratio over steps with someone within yield_radius (centre distance) of those where `pred`.
template <class F>
double near_ratio(C c, F pred) {
  double n = 0, yes = 0;
  for (size_t i = 0; i < c.steps(); ++i) {
    if (c.closest[i] < 0) continue;
    bool near = false;
    c.for_people(i, [&](size_t k, const sim::PersonState&) {
      if (c.centre_distance(i, k) < c.params.yield_radius) near = true;
    });
    if (!near) continue;
    n += 1;
    if (pred(i)) yes += 1;
  }
  return n > 0 ? yes / n : kNaN;
}

// Distance between each replayed person and where its recording puts them, over the steps where
// the person is present and the recording covers t (StepRecord::recorded).
struct Drift {
  double sum = 0, max = 0;
  size_t samples = 0;
  std::vector<int> switched;  // person ids that switched to the crowd model
};

const Drift& drift(C c) {
  return c.memo<Drift>("replay_drift", [&] {
    Drift d;
    for (const auto& step : c.log.steps) {
      for (const auto& r : step.recorded) {
        if (r.person < 0 || static_cast<size_t>(r.person) >= step.people.size()) continue;
        const sim::PersonState& p = step.people[r.person];
        if (!r.replaying &&
            std::find(d.switched.begin(), d.switched.end(), r.person) == d.switched.end())
          d.switched.push_back(r.person);
        if (!p.active) continue;
        const double e = (p.position - r.position).norm();
        d.sum += e;
        d.max = std::max(d.max, e);
        d.samples += 1;
      }
    }
    return d;
  });
}

}  // namespace

// Per-step force terms, summed over the episode with weight w per step (dt, or 1 for HuNavSim).
ForceSums force_sums(C c, double w) {
  return c.memo<ForceSums>("force_sums:" + std::to_string(w), [&] {
    ForceSums s;
    for (size_t i = 0; i < c.steps(); ++i) {
      SfmAgent robot = robot_agent(c, i);
      sim::Vec2 on_robot(0, 0);
      double by_robot = 0, on_robot_moduli = 0;
      c.for_people(i, [&](size_t k, const sim::PersonState&) {
        SfmAgent person = person_agent(c, i, k);
        sim::Vec2 f = social_force(person, robot);
        on_robot += f;
        on_robot_moduli += f.norm();
        by_robot += social_force(robot, person).norm();
      });
      double obstacle = obstacle_force(robot, c.colliders).norm();
      s.on_people += w * by_robot;
      s.on_robot += w * on_robot_moduli;
      s.obstacle_on_robot += w * obstacle;
      s.work += w * (on_robot.norm() + obstacle + by_robot);
    }
    return s;
  });
}

void add_impact_metrics(CatalogueBuilder& b) {
  b.set_family("impact");
  b.add("social_force_on_people", "m/s", Better::kLower,
        "integral over t of sum_k |F_sfm(robot -> k)| (HuNavSim term, times dt)",
        [](C c) { return c.any_person ? force_sums(c, c.dt).on_people : kNaN; });
  b.add("social_force_on_robot", "m/s", Better::kLower,
        "integral over t of sum_k |F_sfm(k -> robot)|",
        [](C c) { return c.any_person ? force_sums(c, c.dt).on_robot : kNaN; });
  b.add("obstacle_force_on_robot", "m/s", Better::kLower,
        "integral over t of |F_obstacle(robot)| from the nearest wall point",
        [](C c) { return force_sums(c, c.dt).obstacle_on_robot; });
  b.add("social_work", "m/s", Better::kLower,
        "integral of |sum_k F(k -> robot)| + |F_obstacle(robot)| + sum_k |F(robot -> k)| "
        "(HuNavSim)",
        [](C c) { return force_sums(c, c.dt).work; });
  b.add("pedestrian_speed_avg", "m/s", Better::kNone, "mean |v_k| over steps and active people",
        [](C c) {
          std::vector<double> v;
          for (size_t i = 0; i < c.steps(); ++i)
            c.for_people(
                i, [&](size_t, const sim::PersonState& p) { v.push_back(p.velocity.norm()); });
          return mean_of(v);
        });
  b.add("closest_pedestrian_speed_avg", "m/s", Better::kNone,
        "mean over steps of the closest person's speed", [](C c) {
          std::vector<double> v;
          for (size_t i = 0; i < c.steps(); ++i)
            if (c.closest[i] >= 0)
              v.push_back(c.log.steps[i].people[static_cast<size_t>(c.closest[i])].velocity.norm());
          return mean_of(v);
        });
  b.add("yield_ratio", "0..1", Better::kNone,
        "share of steps with someone within yield_radius (d_c) where |v| < yield_speed "
        "(Habitat 3.0)",
        [](C c) {
          return near_ratio(
              c, [&](size_t i) { return std::abs(c.robot[i + 1].v) < c.params.yield_speed; });
        });
  b.add("backup_ratio", "0..1", Better::kNone,
        "share of those steps where the robot reverses (v < 0)",
        [](C c) { return near_ratio(c, [&](size_t i) { return c.robot[i + 1].v < -1e-3; }); });
  b.add("time_looked_at", "s", Better::kNone,
        "time the robot is within +-5 degrees of some person's heading, with line of sight "
        "(Arena)",
        [](C c) {
          if (!c.any_person) return kNaN;
          double t = 0;
          for (size_t i = 0; i < c.steps(); ++i) {
            bool looked = false;
            c.for_people(i, [&](size_t, const sim::PersonState& p) {
              sim::Vec2 d = c.robot[i + 1].p - p.position;
              if (d.norm() < 1e-9) return;
              if (std::abs(sim::wrap_angle(std::atan2(d.y(), d.x()) - p.heading)) >
                  c.params.gaze_half_angle)
                return;
              if (c.line_of_sight(p.position, c.robot[i + 1].p)) looked = true;
            });
            if (looked) t += c.dt;
          }
          return t;
        });
  b.add("replay_drift_mean", "m", Better::kLower,
        "mean |x_k(t) - x_rec_k(t)| over replayed people's present samples; NaN without replay",
        [](C c) {
          const Drift& d = drift(c);
          return d.samples > 0 ? d.sum / static_cast<double>(d.samples) : kNaN;
        });
  b.add("replay_drift_max", "m", Better::kLower,
        "max |x_k(t) - x_rec_k(t)| over replayed people's present samples; NaN without replay",
        [](C c) { return drift(c).samples > 0 ? drift(c).max : kNaN; });
  b.add("replay_switched", "count", Better::kLower,
        "replayed people handed over to the crowd model (switch_distance / switch_ttc); NaN "
        "without replay",
        [](C c) {
          const Drift& d = drift(c);
          return d.samples > 0 ? static_cast<double>(d.switched.size()) : kNaN;
        });
}

}  // namespace socnav::eval::detail
