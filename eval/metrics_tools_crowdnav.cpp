// CrowdNav's episode, replayed on a socnav log (vita-epfl/CrowdNav 20d6780): the terminal checks
// of crowd_sim/envs/crowd_sim.py CrowdSim.step() and the per-episode tallies and discounted
// return of crowd_nav/utils/explorer.py Explorer.run_k_episodes(). docs/metrics.md lists each
// output with what it follows and where socnav's log forces a convention.
#include <cmath>

#include "eval/catalogue.h"

namespace socnav::eval::detail {
namespace {

using C = const MetricContext&;

// crowd_nav/configs/env.config [reward] and explorer gamma (crowd_nav/test.py, policy.config).
constexpr double kSuccessReward = 1.0;
constexpr double kCollisionPenalty = -0.25;
constexpr double kDiscomfortPenaltyFactor = 0.5;
constexpr double kGamma = 0.9;
constexpr double kTimeoutMargin = 1.0;  // s: step() times out once global_time >= limit - 1

enum class End { kNone, kSuccess, kCollision, kTimeout };

struct CrowdNavEpisode {
  End end = End::kNone;
  size_t steps = 0;                // CrowdNav steps taken (log steps up to the terminal one)
  double end_time = 0;             // s: global_time after the last step
  std::vector<double> danger_min;  // dmin (m) of each Danger step
  double total_reward = 0;         // sum_t gamma^(t dt v_pref) r_t
};

// Closest surface distance of person k to the robot during log step i, as step() measures it:
// along the straight relative motion from the start-of-step state, with the person's
// start-of-step velocity and the robot's velocity over the step (point_to_segment_dist).
double closest_during_step(C c, size_t i, size_t k) {
  const auto& now = c.log.steps[i].people[k];
  const sim::PersonState* prev = nullptr;
  if (i > 0 && k < c.log.steps[i - 1].people.size() && c.log.steps[i - 1].people[k].active)
    prev = &c.log.steps[i - 1].people[k];
  // The log has no t = 0 state for people: a person's first step starts from its logged
  // position moved back along its logged velocity.
  sim::Vec2 person_p = prev ? prev->position : sim::Vec2(now.position - now.velocity * c.dt);
  sim::Vec2 person_v = prev ? prev->velocity : now.velocity;
  sim::Vec2 start = person_p - c.robot[i].p;
  sim::Vec2 end = start + (person_v - c.displacement_velocity[i]) * c.dt;
  sim::Segment seg{start, end};
  return sim::distance_to_segment(sim::Vec2(0, 0), seg) - c.info.robot_radius - c.person_radius(k);
}

bool contact_at(C c, double t) {
  for (const auto& e : c.log.events)
    if ((e.kind == sim::EventKind::kCollisionPerson || e.kind == sim::EventKind::kCollisionWall) &&
        std::abs(e.t - t) < 1e-9)
      return true;
  return false;
}

const CrowdNavEpisode& crowdnav_episode(C c) {
  return c.memo<CrowdNavEpisode>("crowdnav_episode", [&] {
    CrowdNavEpisode ep;
    const double v_pref = c.info.max_speed;
    for (size_t i = 0; i < c.steps(); ++i) {
      const double global_time = c.robot[i].t;  // start of the step
      double reward = 0;
      ep.steps = i + 1;
      ep.end_time = c.robot[i + 1].t;
      if (global_time >= c.info.time_limit - kTimeoutMargin - 1e-9) {
        ep.end = End::kTimeout;  // checked first: no collision or goal on this step
      } else {
        double dmin = kInf;
        bool collision = contact_at(c, c.log.steps[i].t);  // walls: socnav's, CrowdNav has none
        c.for_people(i, [&](size_t k, const sim::PersonState&) {
          double d = closest_during_step(c, i, k);
          if (d < 0) collision = true;
          else dmin = std::min(dmin, d);
        });
        bool goal = (c.robot[i + 1].p - c.info.goal).norm() < c.info.robot_radius;
        if (collision) {
          ep.end = End::kCollision;
          reward = kCollisionPenalty;
        } else if (goal) {
          ep.end = End::kSuccess;
          reward = kSuccessReward;
        } else if (dmin < c.params.danger_distance) {
          reward = (dmin - c.params.danger_distance) * kDiscomfortPenaltyFactor * c.dt;
          ep.danger_min.push_back(dmin);
        }
      }
      // explorer.py: pow(gamma, t * time_step * v_pref) * reward, t the step index.
      ep.total_reward += std::pow(kGamma, static_cast<double>(i) * c.dt * v_pref) * reward;
      if (ep.end != End::kNone) break;
    }
    return ep;
  });
}

}  // namespace

void add_crowdnav_metrics(CatalogueBuilder& b) {
  b.set_family("crowdnav");
  b.add("crowdnav.success", "0/1", Better::kHigher,
        "CrowdNav step(): ReachGoal, end-of-step position within r_r of the goal (strict), "
        "before a collision and before limit - 1 s",
        [](C c) { return crowdnav_episode(c).end == End::kSuccess ? 1.0 : 0.0; });
  b.add("crowdnav.collision", "0/1", Better::kLower,
        "CrowdNav step(): Collision, closest approach along the step below r_r + r_k (or a "
        "contact), before limit - 1 s",
        [](C c) { return crowdnav_episode(c).end == End::kCollision ? 1.0 : 0.0; });
  b.add("crowdnav.timeout", "0/1", Better::kLower,
        "CrowdNav step(): Timeout, a step starting at or after time_limit - 1 s",
        [](C c) { return crowdnav_episode(c).end == End::kTimeout ? 1.0 : 0.0; });
  b.add("crowdnav.navigation_time", "s", Better::kLower,
        "CrowdNav run_k_episodes success_times: global_time after the goal step; NaN otherwise",
        [](C c) {
          const auto& ep = crowdnav_episode(c);
          return ep.end == End::kSuccess ? ep.end_time : kNaN;
        });
  b.add("crowdnav.danger_frequency", "0..1", Better::kLower,
        "CrowdNav run_k_episodes too_close / num_step: Danger steps (never the terminal one) "
        "over the episode's time / dt (the time limit for timeouts)",
        [](C c) {
          if (!c.any_person) return kNaN;
          const auto& ep = crowdnav_episode(c);
          double time = ep.end == End::kTimeout ? c.info.time_limit : ep.end_time;
          double num_step = ep.end == End::kNone ? static_cast<double>(ep.steps) : time / c.dt;
          return num_step > 0 ? static_cast<double>(ep.danger_min.size()) / num_step : kNaN;
        });
  b.add("crowdnav.min_separation_in_danger", "m", Better::kHigher,
        "CrowdNav run_k_episodes average(min_dist): mean dmin over the Danger steps; NaN "
        "without danger (CrowdNav's average() gives 0)",
        [](C c) { return mean_of(crowdnav_episode(c).danger_min); });
  b.add("crowdnav.total_reward", "-", Better::kHigher,
        "CrowdNav run_k_episodes cumulative reward: sum_t 0.9^(t dt v_pref) r_t with step()'s "
        "rewards (+1 goal, -0.25 collision, (dmin - 0.2) 0.5 dt in danger)",
        [](C c) { return crowdnav_episode(c).total_reward; });
}

}  // namespace socnav::eval::detail
