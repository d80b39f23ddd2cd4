#include "eval/metric_context.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "sim/core/shortest_path.h"

namespace socnav::eval {

sim::Vec2 RobotSample::velocity() const { return v * sim::Vec2(std::cos(theta), std::sin(theta)); }

double mean_of(const std::vector<double>& xs) {
  if (xs.empty()) return kNaN;
  double s = 0;
  for (double x : xs) s += x;
  return s / static_cast<double>(xs.size());
}

double min_of(const std::vector<double>& xs) {
  if (xs.empty()) return kNaN;
  return *std::min_element(xs.begin(), xs.end());
}

double max_of(const std::vector<double>& xs) {
  if (xs.empty()) return kNaN;
  return *std::max_element(xs.begin(), xs.end());
}

bool robot_at_fault(const sim::Vec2& robot_p, const sim::Vec2& robot_v, const sim::Vec2& person_p,
                    const sim::Vec2& person_v) {
  sim::Vec2 n = person_p - robot_p;
  if (n.norm() > 1e-9) n.normalize();
  return robot_v.dot(n) >= -person_v.dot(n);
}

namespace {

double resolved_goal_radius(const EpisodeInfo& info, const MetricParams& params) {
  if (params.goal_radius < 0) return info.goal_radius;
  if (params.goal_radius == 0) return info.robot_radius;
  return params.goal_radius;
}

// SocNavBench (agents/agent_base.py enforce_termination_conditions): the robot's trajectory is
// clipped at the first step of success (within goal_margin) or obstacle collision and the
// simulation loop ends there; the steps, events and decisions after it are dropped.
sim::EpisodeLog cut_at_termination(const sim::EpisodeLog& log, const EpisodeInfo& info,
                                   const MetricParams& params) {
  if (!params.end_at_termination) return {};
  const double r = resolved_goal_radius(info, params);
  size_t end = log.steps.size();
  for (size_t i = 0; i < log.steps.size() && end == log.steps.size(); ++i) {
    const double t = log.steps[i].t;
    if ((log.steps[i].robot.pose.position() - info.goal).norm() <= r && t <= info.time_limit + 1e-9)
      end = i + 1;
    for (const auto& e : log.events)
      if (e.kind == sim::EventKind::kCollisionWall && std::abs(e.t - t) < 1e-9) end = i + 1;
  }
  sim::EpisodeLog cut;
  cut.dt = log.dt;
  cut.outcome = log.outcome;
  cut.attributes = log.attributes;
  cut.steps.assign(log.steps.begin(), log.steps.begin() + static_cast<std::ptrdiff_t>(end));
  const double t_end = end > 0 ? log.steps[end - 1].t : 0;
  for (const auto& e : log.events)
    if (e.t <= t_end + 1e-9) cut.events.push_back(e);
  for (const auto& d : log.decisions)
    if (d.t <= t_end + 1e-9) cut.decisions.push_back(d);
  return cut;
}

}  // namespace

MetricContext::MetricContext(const sim::EpisodeLog& log_in, const EpisodeInfo& info_in,
                             const MetricParams& params_in)
    : cut_(cut_at_termination(log_in, info_in, params_in)),
      log(params_in.end_at_termination ? cut_ : log_in),
      info(info_in),
      params(params_in),
      dt(log_in.dt) {
  if (info.map) colliders = info.map->collision_segments();
  robot.reserve(log.steps.size() + 1);
  RobotSample start;
  start.p = info.start;
  start.theta = info.start_heading;
  robot.push_back(start);
  for (const auto& s : log.steps) {
    RobotSample r;
    r.t = s.t;
    r.p = s.robot.pose.position();
    r.theta = s.robot.pose.theta;
    r.v = s.robot.v;
    r.w = s.robot.w;
    robot.push_back(r);
  }
  for (size_t i = 1; i < robot.size(); ++i) {
    path_length_ += (robot[i].p - robot[i - 1].p).norm();
    displacement_velocity.push_back((robot[i].p - robot[i - 1].p) / dt);
  }
  const size_t T = steps();
  closest.assign(T, -1);
  closest_ds.assign(T, kNaN);
  closest_dc.assign(T, kNaN);
  for (size_t i = 0; i < T; ++i) {
    for_people(i, [&](size_t k, const sim::PersonState& p) {
      any_person = true;
      if (p.group >= 0) any_group = true;
      double ds = surface_distance(i, k);
      if (closest[i] < 0 || ds < closest_ds[i]) {
        closest[i] = static_cast<int>(k);
        closest_ds[i] = ds;
        closest_dc[i] = centre_distance(i, k);
      }
    });
  }
  find_collisions();
  find_success();
}

double MetricContext::person_radius(size_t k) const {
  return k < log.attributes.size() ? log.attributes[k].radius : sim::PersonAttributes{}.radius;
}

bool MetricContext::line_of_sight(const sim::Vec2& a, const sim::Vec2& b) const {
  sim::Segment ray{a, b};
  for (const auto& s : colliders)
    if (sim::segments_intersect(ray, s)) return false;
  return true;
}

double MetricContext::distance_to_walls(const sim::Vec2& p) const {
  double best = kInf;
  for (const auto& s : colliders) best = std::min(best, sim::distance_to_segment(p, s));
  return best;
}

double MetricContext::centre_distance(size_t step, size_t k) const {
  return (robot[step + 1].p - log.steps[step].people[k].position).norm();
}

double MetricContext::surface_distance(size_t step, size_t k) const {
  return centre_distance(step, k) - info.robot_radius - person_radius(k);
}

double MetricContext::goal_radius() const { return resolved_goal_radius(info, params); }

namespace {
struct Contact {
  bool in = false;
  bool robot_at_fault = false;
};
}  // namespace

void MetricContext::find_collisions() {
  const bool geometric = std::isfinite(params.collision_distance);
  // Contact events by log step (the simulator stamps events with the step's end time).
  std::map<double, std::vector<const sim::Event*>> events_at;
  // Person k touches the robot at log step i: a contact event there, or d_s below the profile's
  // collision distance; fault from the event, else by the simulator's rule.
  auto contact = [&](size_t i, size_t k, decltype(events_at)::const_iterator found) {
    const sim::PersonState& p = log.steps[i].people[k];
    const sim::Event* event = nullptr;
    if (found != events_at.end())
      for (const auto* e : found->second)
        if (e->other == static_cast<int>(k)) event = e;
    Contact c;
    c.in = event != nullptr || (p.active && surface_distance(i, k) < params.collision_distance);
    c.robot_at_fault = event ? event->robot_at_fault
                             : robot_at_fault(robot[i + 1].p, robot[i + 1].velocity(),
                                              p.position, p.velocity);
    return c;
  };
  for (const auto& e : log.events) {
    if (e.kind == sim::EventKind::kCollisionWall) {
      collisions.push_back({e.t, true, -1, true});
    } else if (e.kind == sim::EventKind::kCollisionPerson) {
      if (!geometric) collisions.push_back({e.t, false, e.other, e.robot_at_fault});
      else events_at[e.t].push_back(&e);
    }
  }
  if (geometric && params.recount_contact) {
    // SocNavBench (agents/agent_base.py _collision_in_group, recorded_human.py sense): every
    // person in contact whose own cool-down has run out starts a new window; the robot's check
    // returns at the first of them, so one collision per step at most.
    std::vector<double> window_end;
    for (size_t i = 0; i < steps(); ++i) {
      const auto& people = log.steps[i].people;
      const double t = log.steps[i].t;
      window_end.resize(people.size(), -kInf);
      const auto found = events_at.find(t);
      bool counted = false;
      for (size_t k = 0; k < people.size(); ++k) {
        const Contact c = contact(i, k, found);
        if (!c.in || t < window_end[k] - 1e-9) continue;
        window_end[k] = t + params.collision_cooldown;
        if (counted) continue;
        counted = true;
        bool fault = c.robot_at_fault;
        collisions.push_back({t, false, static_cast<int>(k), fault});
      }
    }
  } else if (geometric) {
    // A person collision starts when d_s drops below the threshold or a contact begins, after a
    // step without either: one collision per approach, never one per step.
    std::vector<bool> was_in;
    for (size_t i = 0; i < steps(); ++i) {
      const auto& people = log.steps[i].people;
      was_in.resize(people.size(), false);
      const auto found = events_at.find(log.steps[i].t);
      for (size_t k = 0; k < people.size(); ++k) {
        const Contact c = contact(i, k, found);
        if (c.in && !was_in[k])
          collisions.push_back({log.steps[i].t, false, static_cast<int>(k), c.robot_at_fault});
        was_in[k] = c.in;
      }
    }
  }
  std::stable_sort(collisions.begin(), collisions.end(),
                   [](const Collision& a, const Collision& b) { return a.t < b.t; });
  if (params.collision_cooldown > 0 && params.cooldown_per_person) {
    // One window per person and one for the walls (key -1).
    std::map<int, double> last;
    std::vector<Collision> kept;
    for (const auto& c : collisions) {
      const int key = c.wall ? -1 : c.person;
      auto it = last.find(key);
      if (it != last.end() && c.t - it->second < params.collision_cooldown - 1e-9) continue;
      last[key] = c.t;
      kept.push_back(c);
    }
    collisions = std::move(kept);
  } else if (params.collision_cooldown > 0) {
    std::vector<Collision> kept;
    for (const auto& c : collisions)
      if (kept.empty() || c.t - kept.back().t >= params.collision_cooldown - 1e-9) kept.push_back(c);
    collisions = std::move(kept);
  }
}

void MetricContext::find_success() {
  if (params.goal_radius < 0) {
    // The simulator's own verdict, with the scenario's goal radius.
    success_ = log.outcome == sim::Outcome::kSuccess;
    for (const auto& e : log.events)
      if (e.kind == sim::EventKind::kGoalReached) {
        reach_time_ = e.t;
        break;
      }
    if (!success_) reach_time_ = kNaN;
    return;
  }
  // The profile's radius on the logged path: arrival before any collision, within the limit.
  const double r = goal_radius();
  for (size_t i = 1; i < robot.size(); ++i) {
    if ((robot[i].p - info.goal).norm() <= r) {
      reach_time_ = robot[i].t;
      break;
    }
  }
  if (std::isnan(reach_time_)) return;
  success_ = reach_time_ <= info.time_limit + 1e-9;
  for (const auto& c : collisions)
    if (c.t < reach_time_ && (c.wall || params.person_collision_ends_episode)) success_ = false;
  if (!success_) reach_time_ = kNaN;
}

void MetricContext::compute_reference() const {
  if (reference_done_) return;
  reference_done_ = true;
  reference_length_ = info.reference_path_length;
  reference_path_ = info.reference_path;
  if (std::isnan(reference_length_) && info.map) {
    if (info.map->collision_segments().empty() && info.map->obstacles.empty()) {
      reference_path_ = {info.start, info.goal};  // open ground: the straight line
      reference_length_ = (info.goal - info.start).norm();
      return;
    }
    reference_path_ = sim::shortest_path(*info.map, info.start, info.goal, info.robot_radius);
    if (reference_path_.empty()) {
      reference_length_ = kInf;
    } else {
      reference_length_ = 0;
      for (size_t i = 1; i < reference_path_.size(); ++i)
        reference_length_ += (reference_path_[i] - reference_path_[i - 1]).norm();
    }
  }
}

double MetricContext::reference_length() const {
  compute_reference();
  return reference_length_;
}

const std::vector<sim::Vec2>& MetricContext::reference_path() const {
  compute_reference();
  return reference_path_;
}

}  // namespace socnav::eval
