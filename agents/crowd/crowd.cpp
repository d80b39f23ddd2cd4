#include "agents/crowd/crowd.h"

#include <cmath>

namespace socnav::agents {

Crowd::Crowd(const scenarios::Scenario& scenario, std::uint64_t seed)
    : scenario_(scenario), rng_(sim::derive_seed(seed, "crowd")) {
  sim::Rng attribute_rng(sim::derive_seed(seed, "attributes"));
  const auto& people = scenario.crowd.people;
  for (size_t i = 0; i < people.size(); ++i) {
    const auto& spec = people[i];
    attributes_.push_back(sample_attributes(scenario.crowd.attributes, spec.attributes,
                                            attribute_rng));
    behaviours_.push_back(make_behaviour(spec));
    sim::PersonState p;
    p.id = static_cast<int>(i);
    p.position = spec.start;
    p.heading = spec.heading;
    if (!spec.heading_given) {
      // Face the first waypoint when one is given, else the robot.
      sim::Vec2 look = scenario.robot.start.position();
      if (const auto* w = spec.behaviour.params.find("waypoints"); w && !w->list.empty()) {
        look = w->list.front().as_point();
      }
      sim::Vec2 d = look - spec.start;
      if (d.norm() > 1e-9) p.heading = std::atan2(d.y(), d.x());
    }
    p.group = spec.group;
    initial_.push_back(p);
  }
  model_ = make_crowd_model(scenario.crowd.model, scenario.map);
}

Crowd::~Crowd() = default;

bool Crowd::kinematic() const { return model_->kinematic(); }

CrowdCommand Crowd::step(const sim::Snapshot& snapshot, double dt) {
  const size_t n = snapshot.people.size();
  BehaviourContext ctx{snapshot, scenario_.map, dt, rng_};
  std::vector<CrowdAgent> agents(n + 1);
  for (size_t i = 0; i < n; ++i) {
    const auto& p = snapshot.people[i];
    CrowdAgent& a = agents[i];
    a.position = p.position;
    a.velocity = p.velocity;
    a.radius = attributes_[i].radius;
    a.max_speed = std::max(0.1, 1.5 * attributes_[i].preferred_speed);
    a.group = p.group;
    a.active = p.active;
    a.preferred_velocity =
        p.active ? behaviours_[i]->preferred_velocity(p, attributes_[i], ctx) : sim::Vec2(0, 0);
  }
  CrowdAgent& robot = agents[n];  // others avoid the robot; it is never moved by the crowd
  robot.is_robot = true;
  robot.position = snapshot.robot.pose.position();
  robot.velocity = snapshot.robot.v * sim::Vec2(std::cos(snapshot.robot.pose.theta),
                                                std::sin(snapshot.robot.pose.theta));
  robot.radius = snapshot.robot.radius;

  std::vector<sim::Vec2> velocities;
  model_->compute(agents, dt, velocities);

  CrowdCommand cmd;
  cmd.velocity.assign(velocities.begin(), velocities.begin() + n);
  cmd.active.resize(n);
  cmd.teleport.resize(n);
  for (size_t i = 0; i < n; ++i) {
    cmd.active[i] = snapshot.people[i].active;
    if (model_->kinematic()) cmd.teleport[i] = snapshot.people[i].position + dt * cmd.velocity[i];
  }
  return cmd;
}

}  // namespace socnav::agents
