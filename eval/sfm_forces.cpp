#include "eval/sfm_forces.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace socnav::eval {
namespace {

sim::Vec2 closest_point(const sim::Vec2& p, const sim::Segment& s) {
  sim::Vec2 ab = s.b - s.a;
  double len2 = ab.squaredNorm();
  double t = len2 > 0 ? std::clamp((p - s.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return s.a + t * ab;
}

}  // namespace

sim::Vec2 social_force(const SfmAgent& from, const SfmAgent& on, const SfmParams& p) {
  sim::Vec2 diff = from.position - on.position;
  double dist = diff.norm();
  if (dist < 1e-9 && !p.hunav_angle) return {0, 0};  // sfm.py divides by zero (NaN) there
  sim::Vec2 diff_dir = diff / dist;
  sim::Vec2 interaction = p.lambda * (on.velocity - from.velocity) + diff_dir;
  double length = interaction.norm();
  if (length < 1e-12 && !p.hunav_angle) return {0, 0};
  sim::Vec2 inter_dir = interaction / length;
  // theta is the angle from d to i (lightsfm); sfm.py's is the opposite sign with i's
  // coordinates swapped, wrapped once, and it negates the angular term to match.
  double theta, sign;
  if (p.hunav_angle) {
    theta = std::atan2(diff_dir.y(), diff_dir.x()) - std::atan2(inter_dir.x(), inter_dir.y());
    if (theta > M_PI) theta -= 2 * M_PI;
    else if (theta < -M_PI) theta += 2 * M_PI;
    sign = theta > 0 ? -1.0 : (theta < 0 ? 1.0 : 0.0);
  } else {
    theta = sim::wrap_angle(std::atan2(inter_dir.y(), inter_dir.x()) -
                            std::atan2(diff_dir.y(), diff_dir.x()));
    sign = theta > 0 ? 1.0 : (theta < 0 ? -1.0 : 0.0);
  }
  double B = p.gamma * length;
  double velocity_amount = -std::exp(-dist / B - std::pow(p.n_prime * B * theta, 2));
  double angle_amount = sign * std::exp(-dist / B - std::pow(p.n * B * theta, 2));
  sim::Vec2 left_normal(-inter_dir.y(), inter_dir.x());
  return p.factor_social * (velocity_amount * inter_dir + angle_amount * left_normal);
}

std::optional<sim::Vec2> nearest_wall_point(const sim::Vec2& p,
                                            const std::vector<sim::Segment>& colliders) {
  double best = std::numeric_limits<double>::infinity();
  std::optional<sim::Vec2> nearest;
  for (const auto& s : colliders) {
    sim::Vec2 q = closest_point(p, s);
    double d = (p - q).norm();
    if (d < best) {
      best = d;
      nearest = q;
    }
  }
  return nearest;
}

sim::Vec2 obstacle_force(const SfmAgent& agent, const std::vector<sim::Segment>& colliders,
                         const SfmParams& p) {
  std::optional<sim::Vec2> q = nearest_wall_point(agent.position, colliders);
  if (!q) return {0, 0};
  double best = (agent.position - *q).norm();
  if (best < 1e-9) return {0, 0};
  sim::Vec2 dir = (agent.position - *q) / best;
  return p.factor_obstacle * std::exp(-(best - agent.radius) / p.sigma_obstacle) * dir;
}

}  // namespace socnav::eval
