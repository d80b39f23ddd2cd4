// Safety and proximity: distances to people, danger frequency, near misses, time to collision,
// fear / panic / surprise costs, SocNavBench's asymmetric Gaussian cost, clearance to walls.
// d_c is the centre distance robot-person, d_s = d_c - r_r - r_k the surface distance.
#include <cmath>

#include "eval/catalogue.h"

namespace socnav::eval::detail {
namespace {

using C = const MetricContext&;

double bearing(const sim::Vec2& d) { return std::atan2(d.y(), d.x()); }

// Per-step values of f over the steps that have someone active (f gets the log step).
template <class F>
std::vector<double> over_people_steps(C c, F f) {
  std::vector<double> out;
  for (size_t i = 0; i < c.steps(); ++i)
    if (c.closest[i] >= 0) out.push_back(f(i));
  return out;
}

// Fear of person k at log step i: |v_rel| / |p_rel| while approaching, 0 otherwise (1/s).
// Panic: fear damped by how far the straight relative motion misses the person (surface).
struct Costs {
  double fear = 0, panic = 0;
};
Costs approach_costs(C c, size_t i, size_t k) {
  const auto& person = c.log.steps[i].people[k];
  sim::Vec2 p_rel = person.position - c.robot[i + 1].p;
  sim::Vec2 v_rel = c.robot[i + 1].velocity() - person.velocity;  // robot relative to person
  double dist = p_rel.norm(), speed = v_rel.norm();
  Costs out;
  if (dist < 1e-9 || speed < 1e-9 || v_rel.dot(p_rel) <= 0) return out;
  out.fear = speed / dist;
  double miss = std::abs(p_rel.x() * v_rel.y() - p_rel.y() * v_rel.x()) / speed;
  double gap = std::max(0.0, miss - c.info.robot_radius - c.person_radius(k));
  out.panic = out.fear * std::exp(-gap * gap / (2 * c.params.panic_sigma * c.params.panic_sigma));
  return out;
}

const std::vector<double>& step_max_cost(C c, bool panic) {
  return c.memo<std::vector<double>>(panic ? "panic" : "fear", [&] {
    return over_people_steps(c, [&](size_t i) {
      double m = 0;
      c.for_people(i, [&](size_t k, const sim::PersonState&) {
        Costs x = approach_costs(c, i, k);
        m = std::max(m, panic ? x.panic : x.fear);
      });
      return m;
    });
  });
}

// The robot is in person k's field of view (half angle `half`) with a clear line of sight.
bool sees_robot(C c, size_t i, size_t k, double half) {
  const auto& person = c.log.steps[i].people[k];
  sim::Vec2 to_robot = c.robot[i + 1].p - person.position;
  if (to_robot.norm() < 1e-9) return true;
  if (std::abs(sim::wrap_angle(bearing(to_robot) - person.heading)) > half) return false;
  return c.line_of_sight(person.position, c.robot[i + 1].p);
}

// SocNavBench's asymmetric Gaussian of person k evaluated at the robot: front sigma
// max(2|v|, 0.5) along the walking direction, side sigma/4, rear sigma/3.
double asymmetric_gaussian(C c, size_t i, size_t k) {
  const auto& person = c.log.steps[i].people[k];
  double theta = bearing(person.velocity);
  double sig = std::max(2 * person.velocity.norm(), 0.5);
  sim::Vec2 d = c.robot[i + 1].p - person.position;
  bool rear = std::abs(sim::wrap_angle(bearing(d) - theta)) > M_PI / 2;
  double sf = rear ? sig / 3 : sig, ss = sig / 4;
  double ct = std::cos(theta), st = std::sin(theta);
  double a = (std::pow(ct / sf, 2) + std::pow(st / ss, 2)) / 2;
  double b = std::sin(2 * theta) * (1 / (sf * sf) - 1 / (ss * ss)) / 4;
  double cc = (std::pow(st / sf, 2) + std::pow(ct / ss, 2)) / 2;
  return std::exp(-(a * d.x() * d.x() + 2 * b * d.x() * d.y() + cc * d.y() * d.y()));
}

const std::vector<double>& step_max_gaussian(C c) {
  return c.memo<std::vector<double>>("asymmetric_gaussian", [&] {
    return over_people_steps(c, [&](size_t i) {
      double m = 0;
      c.for_people(i, [&](size_t k, const sim::PersonState&) {
        m = std::max(m, asymmetric_gaussian(c, i, k));
      });
      return m;
    });
  });
}

const std::vector<double>& wall_clearances(C c) {
  return c.memo<std::vector<double>>("wall_clearances", [&] {
    std::vector<double> out;
    if (!c.info.map) return out;
    for (size_t i = 1; i < c.robot.size(); ++i) {
      double d = c.distance_to_walls(c.robot[i].p);
      if (!std::isfinite(d)) return std::vector<double>{};
      out.push_back(d - c.info.robot_radius);
    }
    return out;
  });
}

}  // namespace

void add_safety_metrics(CatalogueBuilder& b) {
  b.set_family("safety");
  b.add("min_distance_to_people", "m", Better::kHigher, "min over t, k of d_s, clamped at 0",
        [](C c) {
          double m = min_of(over_people_steps(c, [&](size_t i) { return c.closest_ds[i]; }));
          return std::isnan(m) ? m : std::max(0.0, m);  // std::max(0, NaN) would be 0
        });
  b.add("avg_distance_to_closest_person", "m", Better::kHigher,
        "mean over steps with people of min_k d_s (clamped at 0)", [](C c) {
          return mean_of(over_people_steps(c, [&](size_t i) {
            return std::max(0.0, c.closest_ds[i]);
          }));
        });
  b.add("min_centre_distance_to_people", "m", Better::kHigher,
        "min over t, k of d_c (SocNavBench, SocNavGym)", [](C c) {
          double m = kInf;
          for (size_t i = 0; i < c.steps(); ++i)
            c.for_people(i, [&](size_t k, const sim::PersonState&) {
              m = std::min(m, c.centre_distance(i, k));
            });
          return c.any_person ? m : kNaN;
        });
  b.add("danger_frequency", "0..1", Better::kLower,
        "share of all steps with min_k d_s < danger_distance (CrowdNav)", [](C c) {
          if (!c.any_person) return kNaN;
          double n = 0;
          for (size_t i = 0; i < c.steps(); ++i)
            if (c.closest[i] >= 0 && c.closest_ds[i] < c.params.danger_distance) n += 1;
          return n / static_cast<double>(c.steps());
        });
  b.add("danger_mean_separation", "m", Better::kHigher,
        "mean min_k d_s over the danger steps (CrowdNav); NaN without danger", [](C c) {
          std::vector<double> d;
          for (size_t i = 0; i < c.steps(); ++i)
            if (c.closest[i] >= 0 && c.closest_ds[i] < c.params.danger_distance)
              d.push_back(c.closest_ds[i]);
          return mean_of(d);
        });
  b.add("near_misses", "steps", Better::kLower,
        "steps with near_miss_min <= min_k d_s < near_miss_max (robot_sf band, as surface "
        "distance)",
        [](C c) {
          if (!c.any_person) return kNaN;
          double n = 0;
          for (size_t i = 0; i < c.steps(); ++i)
            if (c.closest[i] >= 0 && c.closest_ds[i] >= c.params.near_miss_min &&
                c.closest_ds[i] < c.params.near_miss_max)
              n += 1;
          return n;
        });
  b.add("min_time_to_collision", "s", Better::kHigher,
        "min over t, k of the time until the discs touch at constant velocities; NaN when never "
        "on a collision course",
        [](C c) {
          double m = kInf;
          for (size_t i = 0; i < c.steps(); ++i)
            c.for_people(i, [&](size_t k, const sim::PersonState& p) {
              m = std::min(m, sim::time_to_contact(p.position - c.robot[i + 1].p,
                                              p.velocity - c.robot[i + 1].velocity(),
                                              c.info.robot_radius + c.person_radius(k)));
            });
          return std::isfinite(m) ? m : kNaN;
        });
  b.add("fear_avg", "1/s", Better::kLower,
        "mean over steps with people of max_k |v_rel| / |p_rel| while approaching",
        [](C c) { return mean_of(step_max_cost(c, false)); });
  b.add("fear_max", "1/s", Better::kLower, "max over t of the fear cost",
        [](C c) { return max_of(step_max_cost(c, false)); });
  b.add("panic_avg", "1/s", Better::kLower,
        "mean of the fear cost damped by exp(-gap^2 / 2 sigma^2), gap = perpendicular miss "
        "distance (surface)",
        [](C c) { return mean_of(step_max_cost(c, true)); });
  b.add("panic_max", "1/s", Better::kLower, "max over t of the panic cost",
        [](C c) { return max_of(step_max_cost(c, true)); });
  b.add("surprise_events", "count", Better::kLower,
        "times the robot comes into a person's 120 degree view, with line of sight, already "
        "closer than surprise_distance (d_s)",
        [](C c) {
          if (!c.any_person) return kNaN;
          double n = 0;
          std::vector<bool> saw;
          for (size_t i = 0; i < c.steps(); ++i) {
            const auto& people = c.log.steps[i].people;
            saw.resize(people.size(), true);  // nobody is surprised at the first step
            for (size_t k = 0; k < people.size(); ++k) {
              bool sees = people[k].active && sees_robot(c, i, k, c.params.fov_half_angle);
              if (sees && !saw[k] && c.surface_distance(i, k) < c.params.surprise_distance) n += 1;
              saw[k] = sees;
            }
          }
          return n;
        });
  b.add("asymmetric_gaussian_avg", "0..1", Better::kLower,
        "mean over steps of max_k of SocNavBench's asymmetric Gaussian at the robot",
        [](C c) { return mean_of(step_max_gaussian(c)); });
  b.add("asymmetric_gaussian_max", "0..1", Better::kLower, "max of the asymmetric Gaussian",
        [](C c) { return max_of(step_max_gaussian(c)); });
  b.add("min_clearance_to_walls", "m", Better::kHigher,
        "min over t of the distance to the nearest wall/obstacle edge minus r_r (Francis "
        "clearing distance)",
        [](C c) { return min_of(wall_clearances(c)); });
  b.add("avg_clearance_to_walls", "m", Better::kHigher, "mean clearance to walls",
        [](C c) { return mean_of(wall_clearances(c)); });
}

}  // namespace socnav::eval::detail
