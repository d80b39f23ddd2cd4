#include "agents/crowd/reactions.h"

#include <cmath>

namespace socnav::agents {
namespace {

using sim::Vec2;

struct Named {
  const char* name;
  ReactionKind kind;
};
constexpr Named kReactions[] = {
    {"regular", ReactionKind::kRegular},   {"impassive", ReactionKind::kImpassive},
    {"surprised", ReactionKind::kSurprised}, {"scared", ReactionKind::kScared},
    {"curious", ReactionKind::kCurious},   {"threatening", ReactionKind::kThreatening},
};

Vec2 arrive(const Vec2& from, const Vec2& target, double speed) {
  Vec2 to = target - from;
  double d = to.norm();
  return d > 1e-9 ? Vec2(to / d * std::min(speed, d)) : Vec2(0, 0);
}

}  // namespace

std::vector<std::string> reaction_names() {
  std::vector<std::string> out;
  for (const auto& r : kReactions) out.push_back(r.name);
  return out;
}

ReactionKind parse_reaction(const std::string& name, const SourceLocation& where) {
  for (const auto& r : kReactions)
    if (name == r.name) return r.kind;
  std::string known;
  for (const auto& n : reaction_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(where, "unknown reaction '" + name + "' (known: " + known + ")");
}

Perception perception_from(const scenarios::Value& crowd, const scenarios::Value& overrides) {
  Perception p;
  for (const scenarios::Value* v : {&crowd, &overrides}) {
    if (!v->is_map()) continue;
    p.fov = v->number("fov", p.fov, 0.0, 2.0 * M_PI);
    p.vision_range = v->number("vision_range", p.vision_range, 0.0, 1000.0);
  }
  return p;
}

bool sees(const Vec2& self, double heading, const Vec2& target, const Perception& p,
          const sim::StaticMap& map) {
  const Vec2 to = target - self;
  const double d = to.norm();
  if (d > p.vision_range) return false;
  if (d > 1e-9) {
    const double off = sim::wrap_angle(std::atan2(to.y(), to.x()) - heading);
    if (std::abs(off) > 0.5 * p.fov) return false;
  }
  return sim::line_of_sight(self, target, map);
}

void Reaction::apply(const sim::PersonState& self, const sim::PersonAttributes& attr,
                     const sim::RobotState& robot, const sim::StaticMap& map, double t,
                     Intent& intent) {
  if (kind_ == ReactionKind::kRegular || kind_ == ReactionKind::kImpassive) return;
  if (intent.teleport || !intent.active) return;  // replayed people follow their track
  const Vec2 robot_p = robot.pose.position();
  const Vec2 to_robot = robot_p - self.position;
  const double d = to_robot.norm();
  if (sees(self.position, self.heading, robot_p, perception_, map)) aware_until_ = t + kAwarenessMemory;
  const bool aware = t < aware_until_;
  if (!aware) {
    surprise_spent_ = false;  // the encounter is over
    return;
  }
  const double look = std::atan2(to_robot.y(), to_robot.x());
  switch (kind_) {
    case ReactionKind::kSurprised:
      if (!surprise_spent_) {
        surprise_spent_ = true;
        surprised_until_ = t + kSurpriseDuration;
      }
      if (t < surprised_until_) {
        intent.velocity = Vec2(0, 0);
        intent.heading = look;
      }
      break;
    case ReactionKind::kScared:
      if (d < kScaredDistance && d > 1e-9) {
        // Flee away from the robot and off its line of travel (running ahead of it along its
        // path would not get anyone out of its way), harder the closer it is.
        const double speed = kScaredSpeedFactor * attr.preferred_speed;
        const Vec2 forward(std::cos(robot.pose.theta), std::sin(robot.pose.theta));
        const Vec2 away = -to_robot / d;
        Vec2 off_line = away - away.dot(forward) * forward;
        if (off_line.norm() < 1e-6) off_line = Vec2(-forward.y(), forward.x());
        const Vec2 flee = (away + 2.0 * off_line.normalized()).normalized();
        Vec2 v = intent.velocity + (1.0 - d / kScaredDistance) * 2.0 * speed * flee;
        if (v.norm() > speed) v *= speed / v.norm();
        intent.velocity = v;
      }
      break;
    case ReactionKind::kCurious:
      if (d > kCuriousDistance) {
        intent.velocity = arrive(self.position, robot_p - kCuriousDistance * to_robot / d,
                                 attr.preferred_speed);
      } else {
        intent.velocity = Vec2(0, 0);
      }
      intent.heading = look;
      break;
    case ReactionKind::kThreatening: {
      // Stand in front of the robot, facing it.
      const Vec2 forward(std::cos(robot.pose.theta), std::sin(robot.pose.theta));
      const Vec2 block = robot_p + (robot.radius + attr.radius + kThreatDistance) * forward;
      intent.velocity = arrive(self.position, block, 1.2 * attr.preferred_speed);
      intent.heading = look;
      break;
    }
    default:
      break;
  }
}

}  // namespace socnav::agents
