#pragma once
// The social-force terms HuNavSim's evaluator uses to score human impact (hunav_evaluator/sfm.py,
// lightsfm parameters; Moussaid et al. 2009 interaction force). These score an episode; they are
// not the crowd model that moved the people (that is agents/, and may be ORCA or anything else).
#include <optional>
#include <vector>

#include "sim/core/map.h"
#include "sim/core/types.h"

namespace socnav::eval {

struct SfmParams {
  double factor_social = 2.1;
  double factor_obstacle = 10.0;
  double sigma_obstacle = 0.2;  // m
  double lambda = 2.0;
  double gamma = 0.35;
  double n = 2.0;
  double n_prime = 3.0;
  // HuNavSim's sfm.py form of the interaction angle, theta = atan2(d.y, d.x) - atan2(i.x, i.y)
  // (atan2's arguments swapped for the interaction direction i); false: lightsfm's (physically
  // right) angle between d and i. Only the hunav profile sets it.
  bool hunav_angle = false;
};

struct SfmAgent {
  sim::Vec2 position{0, 0};  // m
  sim::Vec2 velocity{0, 0};  // m/s
  double radius = 0.3;       // m
};

// Force (per unit mass, m/s^2) that `from` exerts on `on`; zero when they coincide.
sim::Vec2 social_force(const SfmAgent& from, const SfmAgent& on, const SfmParams& p = {});
// The nearest point of the collider edges to p; none without edges.
std::optional<sim::Vec2> nearest_wall_point(const sim::Vec2& p,
                                            const std::vector<sim::Segment>& colliders);
// Repulsion of the nearest point of the map's collider edges on `agent`; zero with none.
sim::Vec2 obstacle_force(const SfmAgent& agent, const std::vector<sim::Segment>& colliders,
                         const SfmParams& p = {});

}  // namespace socnav::eval
