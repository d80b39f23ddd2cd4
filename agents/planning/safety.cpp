#include "agents/planning/safety.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace socnav::agents {
namespace {

constexpr double kRolloutStep = 0.1;   // s between predicted states
constexpr double kWallContact = 0.02;  // m, a wall gap below this is touching it
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Gaps {
  double people = kInf;
  double wall = kInf;
};

Gaps gaps_at(const SafetyScene& scene, const sim::Vec2& robot, double dt) {
  Gaps g;
  for (const auto& p : *scene.people)
    g.people = std::min(g.people, (robot - p.at(dt)).norm() - scene.robot.radius - p.radius);
  for (const auto& s : *scene.walls)
    g.wall = std::min(g.wall, sim::distance_to_segment(robot, s) - scene.robot.radius);
  return g;
}

int rollout_steps(const SafetyConfig& config) {
  return std::max(1, static_cast<int>(std::ceil(config.horizon / kRolloutStep)));
}

// Smallest people gap over the robot's predicted positions (k * kRolloutStep s from now, k from
// 1); -inf when one of them touches a wall (a wall already touching only forbids coming closer).
// `now`: the gaps where the robot is.
template <class PositionAt>
double clearance(const SafetyConfig& config, const SafetyScene& scene, const Gaps& now,
                 PositionAt position_at) {
  const double wall_floor = std::min(kWallContact, now.wall - 0.005);
  double people = kInf;
  for (int k = 1; k <= rollout_steps(config); ++k) {
    const Gaps g = gaps_at(scene, position_at(k), k * kRolloutStep);
    if (g.wall < wall_floor) return -kInf;
    people = std::min(people, g.people);
  }
  return people;
}

double clearance_of_command(const SafetyConfig& config, const SafetyScene& scene, const Gaps& now,
                            const VelocityCommand& command) {
  sim::RobotState state = scene.robot;
  // Called with k = 1, 2, ... in order: each call advances the robot one rollout step.
  return clearance(config, scene, now, [&](int) {
    VelocityCommand c = limit_command(command, state, scene.limits, kRolloutStep);
    state.pose = integrate_unicycle(state.pose, c.v, c.w, kRolloutStep);
    state.v = c.v;
    state.w = c.w;
    return state.pose.position();
  });
}

double clearance_of_plan(const SafetyConfig& config, const SafetyScene& scene, const Gaps& now) {
  return clearance(config, scene, now, [&](int k) {
    return scene.plan->at(scene.t + k * kRolloutStep).pose.position();
  });
}

Gaps gaps_now(const SafetyScene& scene) { return gaps_at(scene, scene.robot.pose.position(), 0); }

}  // namespace

double predicted_clearance(const SafetyConfig& config, const SafetyScene& scene,
                           const VelocityCommand& command) {
  return clearance_of_command(config, scene, gaps_now(scene), command);
}

double predicted_clearance_of_plan(const SafetyConfig& config, const SafetyScene& scene) {
  return clearance_of_plan(config, scene, gaps_now(scene));
}

std::optional<VelocityCommand> evasive_command(const SafetyConfig& config, const SafetyScene& scene,
                                               const VelocityCommand& wanted) {
  if (scene.people->empty()) return std::nullopt;
  // The gaps where the robot is, computed once for the wanted path and every candidate.
  const Gaps now = gaps_now(scene);
  const double kept = scene.plan && !scene.plan->empty()
                          ? clearance_of_plan(config, scene, now)
                          : clearance_of_command(config, scene, now, wanted);
  // Safe: no contact ahead, or only with someone already this close and moving off.
  if (kept >= config.margin || kept >= now.people) return std::nullopt;

  const RobotLimits& l = scene.limits;
  std::optional<VelocityCommand> best;
  double best_room = -kInf, best_change = 0;
  for (double v : {-0.5, -0.25, 0.0, 0.25, 0.5, 0.75, 1.0}) {
    for (double w : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
      const VelocityCommand c{v * l.max_speed, w * l.max_angular_speed};
      // Room beyond `room` does not matter; among equals, stay closest to the wanted command.
      const double room = std::min(clearance_of_command(config, scene, now, c), config.room);
      const double change = std::abs(c.v - wanted.v) + 0.3 * std::abs(c.w - wanted.w);
      if (!best || room > best_room + 1e-9 || (room > best_room - 1e-9 && change < best_change)) {
        best = c;
        best_room = room;
        best_change = change;
      }
    }
  }
  // Nothing better than the wanted path (every candidate touches a wall, or keeps less room).
  if (!best || best_room <= std::min(kept, config.room)) return std::nullopt;
  return best;
}

}  // namespace socnav::agents
