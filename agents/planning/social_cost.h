#pragma once
// Social costs shared by the planner's objective and the oracle's scoring.
#include "sim/core/types.h"

namespace socnav::agents {

// SocNavBench's asymmetric Gaussian personal-space cost (metrics/cost_functions.py, after
// Kirby 2010) of a point relative to a person moving with velocity v:
//   sigma_front = max(2 |v|, 0.5) m, sigma_side = sigma_front / 4, sigma_rear = sigma_front / 3,
//   cost = exp(-(a dx^2 + 2 b dx dy + c dy^2)) in (0, 1], 1 at the person's centre,
// with the front sigma on the half-plane ahead of the person. Heading is the velocity
// direction; a person standing still (|v| < 0.05 m/s) faces `fallback_heading` (rad).
// SocNavBench computes the speed from the position by a slip; we use the velocity, as its
// docstring intends. Coefficients are precomputed: cost() is a few multiplies and one exp, and
// returns exactly 0 where the Gaussian is below exp(-16) (1e-7).
class PersonalSpace {
 public:
  PersonalSpace(const sim::Vec2& velocity, double fallback_heading = 0.0);
  // `offset` = point - person centre (m).
  double cost(const sim::Vec2& offset) const;

 private:
  double cos_ = 1, sin_ = 0;
  double front_[3] = {0, 0, 0};  // a, b, c ahead of the person
  double rear_[3] = {0, 0, 0};   // a, b, c behind
};

double asymmetric_gaussian(const sim::Vec2& point, const sim::Vec2& person,
                           const sim::Vec2& velocity, double fallback_heading = 0.0);

}  // namespace socnav::agents
