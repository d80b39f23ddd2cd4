// `social-force` and `orca`: the robot moves like a pedestrian of the crowd engineer's models
// (agents/crowd), the classical reactive baselines of CrowdNav and HuNavSim.
#include <algorithm>
#include <cmath>

#include "agents/crowd/crowd_model.h"
#include "agents/planning/route.h"
#include "agents/policies/baselines.h"

namespace socnav::agents {
namespace {

class CrowdModelPolicy : public Policy {
 public:
  CrowdModelPolicy(std::string name, const std::string& type, const scenarios::PolicySpec& spec,
                   const scenarios::Scenario& scenario)
      : name_(std::move(name)) {
    const auto& p = spec.params;
    p.check_keys({"speed", "model"});
    std::string speed = p.string("speed", "moderate");
    Speed s = Speed::kModerate;
    if (!speed_from_string(speed, s) || s == Speed::kNone)
      p.find("speed")->fail("expected slow, moderate or fast");
    speed_ = speed_value(s, scenario.robot.max_speed);
    scenarios::Component component;
    component.type = type;
    component.params = p.has("model") ? *p.find("model") : scenarios::Value::empty_map();
    component.where = p.has("model") ? p.find("model")->where : p.where;
    if (!component.params.is_map()) p.find("model")->fail("expected a map of model parameters");
    model_ = make_crowd_model(component, scenario.map);
    route_ = std::make_unique<RouteField>(scenario.map, scenario.robot.goal,
                                          scenario.robot.radius + 0.05,
                                          std::vector<sim::Vec2>{scenario.robot.start.position()});
    period_ = scenario.decision_period;
    dt_ = scenario.physics_dt;
  }
  std::string name() const override { return name_; }

  Decision decide(const Observation& obs) override {
    const sim::Snapshot& snap = obs.snapshot;
    const auto& robot = snap.robot;
    const auto& limits = obs.scenario.robot;
    std::vector<CrowdAgent> agents;
    CrowdAgent self;
    self.position = robot.pose.position();
    self.velocity = robot.v * sim::Vec2(std::cos(robot.pose.theta), std::sin(robot.pose.theta));
    self.radius = robot.radius;
    self.max_speed = limits.max_speed;
    self.preferred_speed = speed_;
    self.is_robot = true;
    agents.push_back(self);
    for (size_t i = 0; i < snap.people.size(); ++i) {
      const auto& p = snap.people[i];
      CrowdAgent a;
      a.position = p.position;
      a.velocity = p.velocity;
      a.preferred_velocity = p.velocity;
      a.preferred_speed = std::max(0.1, p.velocity.norm());
      a.radius = i < snap.attributes.size() ? snap.attributes[i].radius : 0.25;
      a.group = p.group;
      a.active = p.active;
      agents.push_back(a);
    }
    // Roll the model forward over one decision period (people at constant velocity) and drive
    // the unicycle toward where the model would take the robot.
    const int steps = std::max(1, static_cast<int>(std::lround(period_ / dt_)));
    for (int k = 0; k < steps; ++k) {
      CrowdAgent& r = agents[0];
      sim::Vec2 to = route_->lookahead(r.position, 2.0) - r.position;
      double dist_goal = (obs.scenario.robot.goal - r.position).norm();
      double want = std::min(speed_, dist_goal / std::max(period_, 0.5));  // ease in at the goal
      r.preferred_velocity = to.norm() > 1e-6 ? sim::Vec2(want * to.normalized()) : sim::Vec2(0, 0);
      sim::Vec2 v = model_->velocity_for(agents, 0, dt_);
      if (v.norm() > limits.max_speed) v *= limits.max_speed / v.norm();
      r.velocity = v;
      r.position += dt_ * v;
      for (size_t i = 1; i < agents.size(); ++i) agents[i].position += dt_ * agents[i].velocity;
    }
    sim::Vec2 d = agents[0].position - robot.pose.position();
    Decision out;
    out.direct_velocity = true;
    if (d.norm() < 0.02) {
      out.v = 0;
      out.w = 0;
    } else {
      double err = sim::wrap_angle(std::atan2(d.y(), d.x()) - robot.pose.theta);
      out.w = std::clamp(err / (0.5 * period_), -limits.max_angular_speed, limits.max_angular_speed);
      out.v = std::clamp(d.norm() / period_ * std::max(0.0, std::cos(err)), 0.0, limits.max_speed);
    }
    out.action = action_from_velocity(out.v, out.w, period_);
    out.text = format_action(out.action);
    return out;
  }

 private:
  std::string name_;
  double speed_ = 0.6, period_ = 0.5, dt_ = 0.05;
  std::unique_ptr<CrowdModel> model_;
  std::unique_ptr<RouteField> route_;
};

}  // namespace

std::unique_ptr<Policy> make_crowd_model_policy(const std::string& policy_name,
                                                const std::string& model_type,
                                                const scenarios::PolicySpec& spec,
                                                const scenarios::Scenario& scenario) {
  return std::make_unique<CrowdModelPolicy>(policy_name, model_type, spec, scenario);
}

Action action_from_velocity(double v, double w, double period) {
  Action a;
  double turn = w * period;
  if (v < -0.02) {
    a.maneuver = Maneuver::kBackUp;
  } else if (std::abs(turn) > 0.5) {
    a.maneuver = turn > 0 ? Maneuver::kTurnLeft : Maneuver::kTurnRight;
  } else if (v < 0.05) {
    a.maneuver = Maneuver::kStop;
    return a;
  } else if (std::abs(turn) > 0.15) {
    a.maneuver = turn > 0 ? Maneuver::kVeerLeft : Maneuver::kVeerRight;
  } else {
    a.maneuver = Maneuver::kContinueForward;
  }
  double speed = std::abs(v);
  a.speed = speed < 0.45 ? Speed::kSlow : speed < 0.8 ? Speed::kModerate : Speed::kFast;
  return a;
}

}  // namespace socnav::agents
