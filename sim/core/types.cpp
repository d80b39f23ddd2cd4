#include "sim/core/types.h"

#include <cmath>
#include <limits>

namespace socnav::sim {

double wrap_angle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0) a += 2.0 * M_PI;
  return a - M_PI;
}

double time_to_contact(const Vec2& d, const Vec2& r, double radius) {
  const double inf = std::numeric_limits<double>::infinity();
  double cc = d.dot(d) - radius * radius;
  if (cc <= 0) return 0;
  double a = r.dot(r), bb = 2 * d.dot(r);
  if (a < 1e-12) return inf;
  double disc = bb * bb - 4 * a * cc;
  if (disc < 0) return inf;
  double tau = (-bb - std::sqrt(disc)) / (2 * a);
  return tau >= 0 ? tau : inf;
}

}  // namespace socnav::sim
