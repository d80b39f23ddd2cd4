// Motion quality: speed, acceleration and jerk (finite differences of the logged positions,
// divided by dt each time), angular speed, motion energy, heading change, path irregularity,
// curvature and roughness.
#include <cmath>

#include "eval/catalogue.h"

namespace socnav::eval::detail {
namespace {

using C = const MetricContext&;

std::vector<double> norms(const std::vector<sim::Vec2>& vs) {
  std::vector<double> out;
  out.reserve(vs.size());
  for (const auto& v : vs) out.push_back(v.norm());
  return out;
}

std::vector<sim::Vec2> differentiate(const std::vector<sim::Vec2>& vs, double dt) {
  std::vector<sim::Vec2> out;
  for (size_t i = 1; i < vs.size(); ++i) out.push_back((vs[i] - vs[i - 1]) / dt);
  return out;
}

// |v(t)| (T values), |a(t)| (T-1), |j(t)| (T-2).
const std::vector<double>& speeds(C c) {
  return c.memo<std::vector<double>>("speeds", [&] { return norms(c.displacement_velocity); });
}
const std::vector<double>& accelerations(C c) {
  return c.memo<std::vector<double>>(
      "accelerations", [&] { return norms(differentiate(c.displacement_velocity, c.dt)); });
}
const std::vector<double>& jerks(C c) {
  return c.memo<std::vector<double>>("jerks", [&] {
    return norms(differentiate(differentiate(c.displacement_velocity, c.dt), c.dt));
  });
}

double bearing(const sim::Vec2& d) { return std::atan2(d.y(), d.x()); }

// Menger curvature 4A/(abc) and roughness 2A/|p3 - p1|^2 over consecutive position triples with
// every side longer than 1 mm (shorter ones carry no direction).
template <class F>
double mean_over_triples(C c, F f) {
  std::vector<double> values;
  for (size_t i = 2; i < c.robot.size(); ++i) {
    const sim::Vec2 &p1 = c.robot[i - 2].p, &p2 = c.robot[i - 1].p, &p3 = c.robot[i].p;
    double a = (p2 - p1).norm(), bb = (p3 - p2).norm(), cc = (p3 - p1).norm();
    if (a < 1e-3 || bb < 1e-3 || cc < 1e-3) continue;
    sim::Vec2 u = p2 - p1, v = p3 - p1;
    double area = 0.5 * std::abs(u.x() * v.y() - u.y() * v.x());
    values.push_back(f(area, a, bb, cc));
  }
  return mean_of(values);
}

}  // namespace

double heading_change(C c) {
  double sum = 0;
  for (size_t i = 1; i < c.robot.size(); ++i)
    sum += std::abs(sim::wrap_angle(c.robot[i].theta - c.robot[i - 1].theta));
  return sum;
}

void add_motion_metrics(CatalogueBuilder& b) {
  b.set_family("motion");
  b.add("speed_min", "m/s", Better::kNone, "min |v|, v = (x(t) - x(t-dt)) / dt",
        [](C c) { return min_of(speeds(c)); });
  b.add("speed_avg", "m/s", Better::kHigher, "mean |v|", [](C c) { return mean_of(speeds(c)); });
  b.add("speed_max", "m/s", Better::kNone, "max |v|", [](C c) { return max_of(speeds(c)); });
  b.add("acceleration_min", "m/s^2", Better::kNone, "min |a|, a = (v(t) - v(t-dt)) / dt",
        [](C c) { return min_of(accelerations(c)); });
  b.add("acceleration_avg", "m/s^2", Better::kLower, "mean |a|",
        [](C c) { return mean_of(accelerations(c)); });
  b.add("acceleration_max", "m/s^2", Better::kLower, "max |a|",
        [](C c) { return max_of(accelerations(c)); });
  b.add("jerk_min", "m/s^3", Better::kNone, "min |j|, j = (a(t) - a(t-dt)) / dt",
        [](C c) { return min_of(jerks(c)); });
  b.add("jerk_avg", "m/s^3", Better::kLower, "mean |j|", [](C c) { return mean_of(jerks(c)); });
  b.add("jerk_max", "m/s^3", Better::kLower, "max |j|", [](C c) { return max_of(jerks(c)); });
  b.add("angular_speed_avg", "rad/s", Better::kLower, "mean |w| (logged yaw rate)", [](C c) {
    std::vector<double> w;
    for (size_t i = 1; i < c.robot.size(); ++i) w.push_back(std::abs(c.robot[i].w));
    return mean_of(w);
  });
  b.add("angular_speed_max", "rad/s", Better::kLower, "max |w|", [](C c) {
    std::vector<double> w;
    for (size_t i = 1; i < c.robot.size(); ++i) w.push_back(std::abs(c.robot[i].w));
    return max_of(w);
  });
  b.add("motion_energy", "m^2/s", Better::kLower, "integral of |v|^2 dt", [](C c) {
    if (c.steps() == 0) return kNaN;
    double e = 0;
    for (double s : speeds(c)) e += s * s * c.dt;
    return e;
  });
  b.add("heading_change", "rad", Better::kLower,
        "sum of |wrap(theta(t+1) - theta(t))| (HuNavSim cumulative heading changes)",
        [](C c) { return heading_change(c); });
  b.add("path_irregularity", "rad/m", Better::kLower,
        "(heading change - rotation the shortest path needs) / path length (Francis et al.)",
        [](C c) {
          double l = c.path_length();
          if (l < 1e-9) return kNaN;
          // Rotation the shortest path needs: turn from the start heading onto its first leg,
          // then the turn at every waypoint. Straight line when no map path is known.
          std::vector<sim::Vec2> path = c.reference_path();
          if (path.size() < 2) path = {c.info.start, c.info.goal};
          double needed = 0, heading = c.info.start_heading;
          for (size_t i = 1; i < path.size(); ++i) {
            sim::Vec2 leg = path[i] - path[i - 1];
            if (leg.norm() < 1e-9) continue;
            needed += std::abs(sim::wrap_angle(bearing(leg) - heading));
            heading = bearing(leg);
          }
          return std::max(0.0, heading_change(c) - needed) / l;
        });
  b.add("curvature_avg", "1/m", Better::kLower, "mean Menger curvature 4A/(abc) (Arena)",
        [](C c) {
          return mean_over_triples(c, [](double area, double a, double bb, double cc) {
            return 4 * area / (a * bb * cc);
          });
        });
  b.add("roughness_avg", "-", Better::kLower, "mean 2A/|x(t+2) - x(t)|^2 (Arena)", [](C c) {
    return mean_over_triples(
        c, [](double area, double, double, double cc) { return 2 * area / (cc * cc); });
  });
}

}  // namespace socnav::eval::detail
