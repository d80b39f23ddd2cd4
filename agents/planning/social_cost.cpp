#include "agents/planning/social_cost.h"

#include <algorithm>
#include <cmath>

namespace socnav::agents {

PersonalSpace::PersonalSpace(const sim::Vec2& velocity, double fallback_heading) {
  double speed = velocity.norm();
  double theta = speed > 0.05 ? std::atan2(velocity.y(), velocity.x()) : fallback_heading;
  cos_ = std::cos(theta);
  sin_ = std::sin(theta);
  double sig_front = std::max(2.0 * speed, 0.5);
  double sig_side = sig_front / 4.0;
  double sig_rear = sig_front / 3.0;
  double c2 = cos_ * cos_, s2 = sin_ * sin_, sin2 = std::sin(2.0 * theta);
  auto fill = [&](double sigma, double* k) {
    double is = 1.0 / (sigma * sigma), iside = 1.0 / (sig_side * sig_side);
    k[0] = (c2 * is + s2 * iside) / 2.0;
    k[1] = sin2 * (is - iside) / 4.0;
    k[2] = (s2 * is + c2 * iside) / 2.0;
  };
  fill(sig_front, front_);
  fill(sig_rear, rear_);
}

double PersonalSpace::cost(const sim::Vec2& offset) const {
  double dx = offset.x(), dy = offset.y();
  const double* k = dx * cos_ + dy * sin_ > 0 ? front_ : rear_;
  double q = k[0] * dx * dx + 2.0 * k[1] * dx * dy + k[2] * dy * dy;
  return q > 16.0 ? 0.0 : std::exp(-q);
}

double asymmetric_gaussian(const sim::Vec2& point, const sim::Vec2& person,
                           const sim::Vec2& velocity, double fallback_heading) {
  return PersonalSpace(velocity, fallback_heading).cost(point - person);
}

}  // namespace socnav::agents
