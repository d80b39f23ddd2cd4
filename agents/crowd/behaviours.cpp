// Behaviours of the foundation: follow waypoints (once or cyclic) and stand still.
#include <cmath>

#include "agents/crowd/behaviour.h"

namespace socnav::agents {
namespace {

class StandBehaviour : public Behaviour {
 public:
  sim::Vec2 preferred_velocity(const sim::PersonState&, const sim::PersonAttributes&,
                               const BehaviourContext&) override {
    return {0, 0};
  }
};

// Walks through the waypoints at the person's preferred speed, slowing into the last one; with
// `loop: true` it starts over, so the route never ends.
class WaypointBehaviour : public Behaviour {
 public:
  WaypointBehaviour(std::vector<sim::Vec2> waypoints, bool loop, double tolerance)
      : waypoints_(std::move(waypoints)), loop_(loop), tolerance_(tolerance) {}

  sim::Vec2 preferred_velocity(const sim::PersonState& self, const sim::PersonAttributes& attr,
                               const BehaviourContext&) override {
    while (next_ < waypoints_.size() &&
           (waypoints_[next_] - self.position).norm() < tolerance_) {
      ++next_;
      if (next_ == waypoints_.size() && loop_) next_ = 0;
    }
    if (next_ >= waypoints_.size()) return {0, 0};
    sim::Vec2 to = waypoints_[next_] - self.position;
    double d = to.norm();
    bool last = !loop_ && next_ + 1 == waypoints_.size();
    double speed = attr.preferred_speed;
    if (last) speed = std::min(speed, d);  // arrive, don't overshoot
    return d > 1e-9 ? sim::Vec2(to / d * speed) : sim::Vec2(0, 0);
  }

 private:
  std::vector<sim::Vec2> waypoints_;
  bool loop_;
  double tolerance_;
  size_t next_ = 0;
};

}  // namespace

std::vector<std::string> behaviour_names() { return {"stand", "waypoints"}; }

std::unique_ptr<Behaviour> make_behaviour(const scenarios::PersonSpec& person) {
  const scenarios::Component& b = person.behaviour;
  if (b.type == "stand") {
    b.params.check_keys({});
    return std::make_unique<StandBehaviour>();
  }
  if (b.type == "waypoints") {
    b.params.check_keys({"waypoints", "loop", "tolerance"});
    auto points = b.params.required("waypoints").as_points();
    if (points.empty()) b.params.required("waypoints").fail("expected at least one waypoint");
    return std::make_unique<WaypointBehaviour>(points, b.params.boolean("loop", false),
                                               b.params.number("tolerance", 0.3, 0.01, 10));
  }
  std::string known;
  for (const auto& n : behaviour_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(b.where, "unknown behaviour '" + b.type + "' (known: " + known + ")");
}

}  // namespace socnav::agents
