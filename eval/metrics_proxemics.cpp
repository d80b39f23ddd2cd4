// Proxemics (Hall's zones): space intrusions, group space intrusions, violation counts by fault,
// time in personal space, personal space compliance.
#include <cmath>
#include <map>

#include "eval/catalogue.h"

namespace socnav::eval::detail {
namespace {

using C = const MetricContext&;

enum class Zone { kIntimate, kPersonal, kSocial, kPublic };

bool in_zone(double d, Zone z, const MetricParams& p) {
  switch (z) {
    case Zone::kIntimate: return d < p.intimate;
    case Zone::kPersonal: return d >= p.intimate && d < p.personal;
    case Zone::kSocial: return d >= p.personal && d < p.social;
    case Zone::kPublic: return d >= p.social;
  }
  return false;
}

// Percent of the steps with people whose closest person (d_s) is in the zone.
double intrusions(C c, Zone z) {
  double n = 0, in = 0;
  for (size_t i = 0; i < c.steps(); ++i) {
    if (c.closest[i] < 0) continue;
    n += 1;
    if (in_zone(c.closest_ds[i], z, c.params)) in += 1;
  }
  return n > 0 ? 100.0 * in / n : kNaN;
}

// Distance from the robot's disc to the nearest group o-space centre at log step i (the mean of
// the points group_ahead m in front of each active member, HuNavSim); NaN without groups.
double group_distance(C c, size_t i) {
  std::map<int, std::pair<sim::Vec2, int>> centres;  // group -> (sum, members)
  c.for_people(i, [&](size_t, const sim::PersonState& p) {
    if (p.group < 0) return;
    auto& [sum, n] = centres.try_emplace(p.group, sim::Vec2(0, 0), 0).first->second;
    sum += p.position + c.params.group_ahead * sim::Vec2(std::cos(p.heading), std::sin(p.heading));
    n += 1;
  });
  double best = kNaN;
  for (const auto& [g, sn] : centres) {
    double d = (c.robot[i + 1].p - sn.first / sn.second).norm() - c.info.robot_radius;
    if (std::isnan(best) || d < best) best = d;
  }
  return best;
}

double group_intrusions(C c, Zone z) {
  if (!c.any_group) return kNaN;
  double n = 0, in = 0;
  for (size_t i = 0; i < c.steps(); ++i) {
    double d = group_distance(c, i);
    if (std::isnan(d)) continue;
    n += 1;
    if (in_zone(d, z, c.params)) in += 1;
  }
  return n > 0 ? 100.0 * in / n : kNaN;
}

// Entries of a person into d_s < radius, split by who moved into whom (SEAN).
double violations(C c, double radius, bool robot_fault) {
  if (!c.any_person) return kNaN;
  double n = 0;
  std::vector<bool> inside;
  for (size_t i = 0; i < c.steps(); ++i) {
    const auto& people = c.log.steps[i].people;
    inside.resize(people.size(), false);
    for (size_t k = 0; k < people.size(); ++k) {
      bool in = people[k].active && c.surface_distance(i, k) < radius;
      if (in && !inside[k]) {
        bool fault = robot_at_fault(c.robot[i + 1].p, c.robot[i + 1].velocity(),
                                    people[k].position, people[k].velocity);
        if (fault == robot_fault) n += 1;
      }
      inside[k] = in;
    }
  }
  return n;
}

}  // namespace

void add_proxemics_metrics(CatalogueBuilder& b) {
  b.set_family("proxemics");
  b.add("intimate_space_intrusions", "%", Better::kLower,
        "percent of steps with people whose closest d_s is in [0, 0.45) m",
        [](C c) { return intrusions(c, Zone::kIntimate); });
  b.add("personal_space_intrusions", "%", Better::kLower, "closest d_s in [0.45, 1.2) m",
        [](C c) { return intrusions(c, Zone::kPersonal); });
  b.add("social_space_intrusions", "%", Better::kNone, "closest d_s in [1.2, 3.6) m",
        [](C c) { return intrusions(c, Zone::kSocial); });
  b.add("public_space_share", "%", Better::kNone, "closest d_s >= 3.6 m",
        [](C c) { return intrusions(c, Zone::kPublic); });
  b.add("group_intimate_space_intrusions", "%", Better::kLower,
        "percent of steps with groups whose nearest o-space centre minus r_r is < 0.45 m",
        [](C c) { return group_intrusions(c, Zone::kIntimate); });
  b.add("group_personal_space_intrusions", "%", Better::kLower, "... in [0.45, 1.2) m",
        [](C c) { return group_intrusions(c, Zone::kPersonal); });
  b.add("group_social_space_intrusions", "%", Better::kNone, "... in [1.2, 3.6) m",
        [](C c) { return group_intrusions(c, Zone::kSocial); });
  b.add("intimate_violations_robot_on_person", "count", Better::kLower,
        "entries into d_s < 0.45 m where the robot moved into the person (SEAN)",
        [](C c) { return violations(c, c.params.intimate, true); });
  b.add("intimate_violations_person_on_robot", "count", Better::kNone,
        "entries into d_s < 0.45 m where the person moved into the robot",
        [](C c) { return violations(c, c.params.intimate, false); });
  b.add("personal_violations_robot_on_person", "count", Better::kLower,
        "entries into d_s < 1.2 m where the robot moved into the person (SEAN)",
        [](C c) { return violations(c, c.params.personal, true); });
  b.add("personal_violations_person_on_robot", "count", Better::kNone,
        "entries into d_s < 1.2 m where the person moved into the robot",
        [](C c) { return violations(c, c.params.personal, false); });
  b.add("time_in_personal_space", "s", Better::kLower,
        "time with min_k d_s < personal_radius (SEAN 1.2 m)", [](C c) {
          if (!c.any_person) return kNaN;
          double t = 0;
          for (size_t i = 0; i < c.steps(); ++i)
            if (c.closest[i] >= 0 && c.closest_ds[i] < c.params.personal_radius) t += c.dt;
          return t;
        });
  b.add("speed_in_personal_space", "m/s", Better::kLower,
        "mean robot speed while inside personal_radius (Arena)", [](C c) {
          std::vector<double> v;
          for (size_t i = 0; i < c.steps(); ++i)
            if (c.closest[i] >= 0 && c.closest_ds[i] < c.params.personal_radius)
              v.push_back(c.displacement_velocity[i].norm());
          return mean_of(v);
        });
  b.add("psc", "0..1", Better::kHigher,
        "personal space compliance: share of steps with people where every d_s >= psc_distance",
        [](C c) {
          double n = 0, ok = 0;
          for (size_t i = 0; i < c.steps(); ++i) {
            if (c.closest[i] < 0) continue;
            n += 1;
            if (c.closest_ds[i] >= c.params.psc_distance) ok += 1;
          }
          return n > 0 ? ok / n : kNaN;
        });
  b.add("psc_centre", "0..1", Better::kHigher,
        "share of steps with people where every d_c >= psc_centre_distance (iGibson 0.5 m)",
        [](C c) {
          double n = 0, ok = 0;
          for (size_t i = 0; i < c.steps(); ++i) {
            if (c.closest[i] < 0) continue;
            n += 1;
            bool all = true;
            c.for_people(i, [&](size_t k, const sim::PersonState&) {
              if (c.centre_distance(i, k) < c.params.psc_centre_distance) all = false;
            });
            if (all) ok += 1;
          }
          return n > 0 ? ok / n : kNaN;
        });
}

}  // namespace socnav::eval::detail
