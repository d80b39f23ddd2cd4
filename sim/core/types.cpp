#include "sim/core/types.h"

#include <cmath>

namespace socnav::sim {

double wrap_angle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0) a += 2.0 * M_PI;
  return a - M_PI;
}

}  // namespace socnav::sim
