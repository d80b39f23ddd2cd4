#include "agents/planning/route_words.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "agents/perception/visibility.h"

namespace socnav::agents {
namespace {

constexpr double kLookahead = 2.0;  // m along the route: where "the route leads"

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

}  // namespace

const std::vector<std::string>& observation_kinds() {
  static const std::vector<std::string> kKinds = {kObservationRoute, kObservationRouteAroundPeople,
                                                  kObservationSpeed, kObservationPeople};
  return kKinds;
}

void check_observation_kinds(const std::vector<std::string>& kinds) {
  const auto& known = observation_kinds();
  for (size_t i = 0; i < kinds.size(); ++i) {
    if (std::find(known.begin(), known.end(), kinds[i]) == known.end())
      throw std::invalid_argument("unknown observation '" + kinds[i] + "' (known: " + join(known) + ")");
    if (std::find(kinds.begin(), kinds.begin() + static_cast<long>(i), kinds[i]) !=
        kinds.begin() + static_cast<long>(i))
      throw std::invalid_argument("observation '" + kinds[i] + "' is listed twice");
  }
  if (std::find(kinds.begin(), kinds.end(), kObservationRoute) != kinds.end() &&
      std::find(kinds.begin(), kinds.end(), kObservationRouteAroundPeople) != kinds.end())
    throw std::invalid_argument(std::string("observations '") + kObservationRoute + "' and '" +
                                kObservationRouteAroundPeople + "' exclude each other (one route)");
}

std::optional<std::vector<std::string>> observation_key(const scenarios::Value& params) {
  const scenarios::Value* list = params.find("observation");
  if (!list) return std::nullopt;
  if (!list->is_list()) list->fail("expected a list of observation kinds, e.g. [route, speed]");
  std::vector<std::string> kinds;
  for (const auto& kind : list->list) kinds.push_back(kind.as_string());
  try {
    check_observation_kinds(kinds);
  } catch (const std::invalid_argument& e) {
    list->fail(e.what());
  }
  return kinds;
}

RouteField robot_route_field(const scenarios::Scenario& s, double robot_radius) {
  return RouteField(s.map, s.robot.goal, robot_radius + 0.05,
                    std::vector<sim::Vec2>{s.robot.start.position()});
}

std::string route_sentence(const RouteField& route, const sim::Pose2& pose) {
  const sim::Vec2 p = pose.position();
  double length = route.cost_to_go(p);
  if (!std::isfinite(length)) length = (route.goal() - p).norm();
  const sim::Vec2 to = route.lookahead(p, kLookahead) - p;
  const double bearing =
      to.norm() < 1e-6 ? 0.0 : sim::wrap_angle(std::atan2(to.y(), to.x()) - pose.theta);
  const long degrees = std::lround(std::abs(bearing) * 180.0 / M_PI / 10.0) * 10;
  const long metres = std::lround(length);
  std::string where = metres < 1 ? "The goal is less than 1 m away"
                                 : "The goal is " + std::to_string(metres) + " m away";
  std::string leads;
  if (degrees == 0) leads = "straight ahead";
  else if (degrees >= 180) leads = "straight behind";
  else leads = std::to_string(degrees) + " degrees to the " + (bearing > 0 ? "left" : "right");
  return where + " along the route, which leads " + leads + ".";
}

std::string speed_sentence(double v) {
  char buf[64];
  const double shown = std::round(std::abs(v) * 10.0) / 10.0;
  if (shown < 0.05) return "The robot is standing still.";
  std::snprintf(buf, sizeof(buf), "The robot is %s at %.1f m/s.", v < 0 ? "backing up" : "moving",
                shown);
  return buf;
}

std::string people_sentence(const sim::Snapshot& snapshot, const scenarios::Scenario& scenario) {
  constexpr double kStraight = 0.7;     // |cos| of the walking direction to the line of sight
  constexpr double kAheadAngle = 0.26;  // rad (15 degrees): "ahead" rather than "ahead on a side"
  const sim::Pose2& pose = snapshot.robot.pose;
  struct Seen {
    double distance;
    int index;
  };
  std::vector<Seen> seen;
  const std::vector<bool> visible = visible_mask(snapshot, scenario);
  for (size_t i = 0; i < snapshot.people.size(); ++i)
    if (visible[i])
      seen.push_back({(snapshot.people[i].position - pose.position()).norm(), static_cast<int>(i)});
  if (seen.empty()) return "Nobody is in view.";
  std::stable_sort(seen.begin(), seen.end(),
                   [](const Seen& a, const Seen& b) { return a.distance < b.distance; });
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  std::string out;
  for (size_t k = 0; k < seen.size() && k < static_cast<size_t>(kMaxPeopleSaid); ++k) {
    const sim::PersonState& p = snapshot.people[seen[k].index];
    const sim::Vec2 rel = p.position - pose.position();
    const double bearing = sim::wrap_angle(std::atan2(rel.y(), rel.x()) - pose.theta);
    const long metres = std::lround(seen[k].distance);
    std::string where = metres < 1 ? "less than 1 m" : std::to_string(metres) + " m";
    where += std::abs(bearing) < kAheadAngle ? " ahead"
                                             : (bearing > 0 ? " ahead on the left" : " ahead on the right");
    std::string motion;
    const double speed = p.velocity.norm();
    if (speed < kStandingSpeed) {
      motion = "standing";
    } else {
      const double towards = -p.velocity.dot(rel) / (speed * std::max(1e-6, rel.norm()));
      const double left = -s * p.velocity.x() + c * p.velocity.y();  // robot frame, y to the left
      if (towards > kStraight) motion = "walking toward the robot";
      else if (towards < -kStraight) motion = "walking away";
      else motion = left > 0 ? "crossing to the left" : "crossing to the right";
    }
    out += (out.empty() ? "" : " ") + std::string("A person ") + where + " is " + motion + ".";
  }
  return out;
}

std::string observation_text(const std::vector<std::string>& kinds, const RouteField& route,
                             const sim::Snapshot& snapshot, const scenarios::Scenario& scenario) {
  check_observation_kinds(kinds);
  std::string out;
  auto add = [&](const std::string& sentence) { out += (out.empty() ? "" : " ") + sentence; };
  for (const auto& kind : observation_kinds()) {
    if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) continue;
    if (kind == kObservationRoute) add(route_sentence(route, snapshot.robot.pose));
    if (kind == kObservationRouteAroundPeople) {
      const RouteBlockers seen_blockers =
          standing_blockers(snapshot, visible_mask(snapshot, scenario));
      const auto aware = people_aware_route(route, seen_blockers, snapshot.robot.pose.position());
      add(route_sentence(aware ? *aware : route, snapshot.robot.pose));
    }
    if (kind == kObservationSpeed) add(speed_sentence(snapshot.robot.v));
    if (kind == kObservationPeople) add(people_sentence(snapshot, scenario));
  }
  return out;
}

}  // namespace socnav::agents
