// Classical baselines of the foundation: `goal-straight` (drive at the goal, stop when blocked)
// and `stop` (never moves; the lower bound every metric report should include).
#include <cmath>

#include "agents/policies/baselines.h"

namespace socnav::agents {
namespace {

class StopPolicy : public Policy {
 public:
  std::string name() const override { return "stop"; }
  Decision decide(const Observation&) override {
    Decision d;
    d.action = {Maneuver::kStop, Speed::kNone, ""};
    d.text = format_action(d.action);
    return d;
  }
};

// Drives toward the goal at moderate speed; stops when a person is within `stop_distance` ahead
// inside a corridor of the robot's width.
class GoalStraightPolicy : public Policy {
 public:
  explicit GoalStraightPolicy(const scenarios::PolicySpec& spec) {
    spec.params.check_keys({"stop_distance", "speed"});
    stop_distance_ = spec.params.number("stop_distance", 1.5, 0.0, 20.0);
    std::string speed = spec.params.string("speed", "moderate");
    if (speed == "slow") speed_ = Speed::kSlow;
    else if (speed == "moderate") speed_ = Speed::kModerate;
    else if (speed == "fast") speed_ = Speed::kFast;
    else spec.params.find("speed")->fail("expected slow, moderate or fast");
  }
  std::string name() const override { return "goal-straight"; }
  Decision decide(const Observation& obs) override {
    const auto& robot = obs.snapshot.robot;
    sim::Vec2 pos = robot.pose.position();
    sim::Vec2 to_goal = obs.scenario.robot.goal - pos;
    sim::Vec2 dir = to_goal.norm() > 1e-9 ? sim::Vec2(to_goal.normalized()) : sim::Vec2(1, 0);
    bool blocked = false;
    for (size_t i = 0; i < obs.snapshot.people.size(); ++i) {
      const auto& p = obs.snapshot.people[i];
      if (!p.active) continue;
      sim::Vec2 rel = p.position - pos;
      double ahead = rel.dot(dir);
      double side = std::abs(rel.x() * dir.y() - rel.y() * dir.x());
      double r = obs.snapshot.attributes[i].radius + robot.radius;
      if (ahead > 0 && ahead < stop_distance_ + r && side < r + 0.1) blocked = true;
    }
    Decision d;
    d.action = blocked ? Action{Maneuver::kStop, Speed::kNone, ""}
                       : Action{Maneuver::kContinueForward, speed_, ""};
    d.text = format_action(d.action);
    return d;
  }

 private:
  double stop_distance_ = 1.5;
  Speed speed_ = Speed::kModerate;
};

}  // namespace

std::unique_ptr<Policy> make_stop_policy() { return std::make_unique<StopPolicy>(); }

std::unique_ptr<Policy> make_goal_straight_policy(const scenarios::PolicySpec& spec) {
  return std::make_unique<GoalStraightPolicy>(spec);
}

}  // namespace socnav::agents
