#include "agents/crowd/groups.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace socnav::agents {
namespace {

using sim::Vec2;

// Shared by the members of one walking group: the route, progress along it and the direction
// of travel, updated once per step from the snapshot.
struct WalkState {
  std::vector<Vec2> waypoints;
  bool loop = false;
  double tolerance = 0.5;  // m, waypoint reached when the group's centre is this close
  double spacing = 0.75;   // m between neighbours, side by side
  std::vector<size_t> members;
  std::vector<double> lateral;  // (members) offset along the left normal, m
  size_t next = 0;
  double last_update = -1;
  Vec2 centre{0, 0}, direction{1, 0};
  double speed = 0;  // m/s, the group walks at its slowest member's pace

  void update(const sim::Snapshot& snap) {
    if (snap.t == last_update) return;
    last_update = snap.t;
    centre = Vec2(0, 0);
    speed = 1e9;
    for (size_t m : members) {
      centre += snap.people[m].position;
      speed = std::min(speed, snap.attributes[m].preferred_speed);
    }
    centre /= static_cast<double>(members.size());
    while (next < waypoints.size() && (waypoints[next] - centre).norm() < tolerance) {
      ++next;
      if (next == waypoints.size() && loop) next = 0;
    }
    if (next >= waypoints.size()) {
      speed = 0;
      return;
    }
    Vec2 to = waypoints[next] - centre;
    double d = to.norm();
    if (d > 1e-9) direction = to / d;
    if (!loop && next + 1 == waypoints.size()) speed = std::min(speed, d);
  }
};

class WalkMember : public Behaviour {
 public:
  WalkMember(std::shared_ptr<WalkState> state, size_t rank) : state_(std::move(state)), rank_(rank) {}
  Intent intent(const sim::PersonState& self, const sim::PersonAttributes& attr,
                const BehaviourContext& ctx) override {
    WalkState& s = *state_;
    s.update(ctx.snapshot);
    const Vec2 left(-s.direction.y(), s.direction.x());
    const Vec2 slot = s.centre + s.lateral[rank_] * left;
    constexpr double kGain = 1.0;  // 1/s, how fast a member closes the gap to its slot
    Vec2 v = s.speed * s.direction + kGain * (slot - self.position);
    const double limit = 1.5 * attr.preferred_speed;
    if (v.norm() > limit) v *= limit / v.norm();
    Intent i;
    i.velocity = v;
    return i;
  }

 private:
  std::shared_ptr<WalkState> state_;
  size_t rank_;
};

// Stands on its place of the F-formation circle, facing the centre.
class ConversationMember : public Behaviour {
 public:
  ConversationMember(Vec2 centre, Vec2 place) : centre_(centre), place_(place) {}
  Intent intent(const sim::PersonState& self, const sim::PersonAttributes& attr,
                const BehaviourContext&) override {
    Intent i;
    Vec2 to = place_ - self.position;
    double d = to.norm();
    if (d > 0.05) i.velocity = to / d * std::min(attr.preferred_speed, d);
    i.heading = std::atan2(centre_.y() - self.position.y(), centre_.x() - self.position.x());
    return i;
  }

 private:
  Vec2 centre_, place_;
};

}  // namespace

std::vector<std::string> formation_names() { return {"conversation", "walk"}; }

GroupPlan make_group(const scenarios::Value& g, const std::vector<size_t>& members,
                     const std::vector<Vec2>& starts) {
  if (!g.is_map()) g.fail("expected a group {formation: walk | conversation, ...}");
  const std::string formation = g.required("formation").as_string();
  GroupPlan plan;
  const size_t m = members.size();
  if (formation == "walk") {
    g.check_keys({"formation", "waypoints", "loop", "spacing", "tolerance"});
    auto state = std::make_shared<WalkState>();
    state->waypoints = g.required("waypoints").as_points();
    if (state->waypoints.empty()) g.required("waypoints").fail("expected at least one waypoint");
    state->loop = g.boolean("loop", false);
    state->spacing = g.number("spacing", state->spacing, 0.3, 10);
    state->tolerance = g.number("tolerance", state->tolerance, 0.05, 10);
    state->members = members;
    // Slots side by side across the first direction of travel, in the members' own left-right
    // order so nobody has to cross.
    Vec2 centre(0, 0);
    for (const auto& s : starts) centre += s;
    if (m > 0) centre /= static_cast<double>(m);
    Vec2 dir = state->waypoints.front() - centre;
    dir = dir.norm() > 1e-9 ? Vec2(dir.normalized()) : Vec2(1, 0);
    state->direction = dir;
    const Vec2 left(-dir.y(), dir.x());
    std::vector<size_t> order(m);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return (starts[a] - centre).dot(left) < (starts[b] - centre).dot(left);
    });
    state->lateral.assign(m, 0);
    for (size_t k = 0; k < m; ++k)
      state->lateral[order[k]] = (static_cast<double>(k) - 0.5 * static_cast<double>(m - 1)) * state->spacing;
    for (size_t k = 0; k < m; ++k) {
      plan.behaviours.push_back(std::make_unique<WalkMember>(state, k));
      plan.headings.push_back(std::atan2(dir.y(), dir.x()));
    }
    return plan;
  }
  if (formation == "conversation") {
    g.check_keys({"formation", "centre", "radius"});
    const Vec2 centre = g.required("centre").as_point();
    const double default_radius = std::max(0.7, 0.9 * static_cast<double>(m) / (2.0 * M_PI));
    const double radius = g.number("radius", default_radius, 0.3, 20);
    for (size_t k = 0; k < m; ++k) {
      // Each member keeps the bearing of their start from the centre (evenly spaced when a
      // start sits on the centre).
      Vec2 off = starts[k] - centre;
      double angle = off.norm() > 1e-6 ? std::atan2(off.y(), off.x())
                                       : 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(std::max<size_t>(m, 1));
      Vec2 place = centre + radius * Vec2(std::cos(angle), std::sin(angle));
      plan.behaviours.push_back(std::make_unique<ConversationMember>(centre, place));
      plan.headings.push_back(angle + M_PI);
    }
    plan.o_space = Disc{centre, radius};
    return plan;
  }
  std::string known;
  for (const auto& n : formation_names()) known += (known.empty() ? "" : ", ") + n;
  g.required("formation").fail("unknown formation '" + formation + "' (known: " + known + ")");
}

}  // namespace socnav::agents
