#include "sim/dataset/annotator.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>

#include "sim/core/map.h"
#include "common/rng.h"

namespace socnav::sim::dataset {
namespace {

// Picks one phrasing; without variation always the first, so tests can pin exact text.
class Wording {
 public:
  Wording(std::uint64_t seed, bool vary) : rng_(seed), vary_(vary) {}
  size_t choose(size_t n) { return vary_ ? static_cast<size_t>(rng_.below(n)) : 0; }
  std::string pick(std::initializer_list<const char*> options) {
    return *(options.begin() + choose(options.size()));
  }

 private:
  Rng rng_;
  bool vary_;
};

std::string capitalise(std::string s) {
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

std::string number_word(size_t n) {
  static const char* kWords[] = {"no",    "one",  "two", "three",  "four",   "five",  "six",
                                 "seven", "eight", "nine", "ten", "eleven", "twelve"};
  return n < std::size(kWords) ? kWords[n] : std::to_string(n);
}

Vec2 to_robot_frame(const Vec2& v, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()};
}

Surface surface_at(const Vec2& p, const StaticMap& map) {
  Surface s = map.default_surface;
  for (const Region& r : map.regions)  // later regions are drawn over earlier ones
    if (point_in_polygon(p, r.polygon)) s = r.surface;
  return s;
}

std::string setting_phrase(Surface s, bool indoor) {
  if (indoor || s == Surface::kIndoor) return "in an indoor hallway";
  switch (s) {
    case Surface::kSidewalk: return "on a sidewalk";
    case Surface::kRoad: return "on a road";
    case Surface::kGrass: return "on a grassy path";
    case Surface::kCrosswalk: return "at a crosswalk";
    case Surface::kIndoor: break;
  }
  return "on a sidewalk";
}

Intent predict_intent(const Vec2& p0, const Vec2& v, double horizon) {
  const double speed = v.norm();
  if (speed < kStandingSpeed) return Intent::kStanding;
  // Crossing: the lateral offset changes sign ahead of the robot within the horizon.
  if (std::abs(v.y()) > 1e-9) {
    const double t_cross = -p0.y() / v.y();
    if (t_cross > 0 && t_cross <= horizon) {
      const double x_cross = p0.x() + v.x() * t_cross;
      if (x_cross > 0 && x_cross < kPathLength + kCloseDistance)
        return p0.y() > 0 ? Intent::kCrossLeftRight : Intent::kCrossRightLeft;
    }
  }
  const double t_min = std::clamp(-p0.dot(v) / (speed * speed), 0.0, horizon);
  const Vec2 closest = p0 + v * t_min;
  if (closest.norm() < kCloseDistance && closest.norm() < p0.norm() - 0.3) return Intent::kApproach;
  if (p0.dot(v) < 0 && v.x() < 0) return closest.y() >= 0 ? Intent::kPassLeft : Intent::kPassRight;
  if (p0.dot(v) > 0) return Intent::kWalkAway;
  return Intent::kContinue;
}

// Room to move to one side: a point beside and slightly ahead of the robot is reachable, away
// from walls, and no person is near it now or over the next seconds.
bool side_free(double sign, const Snapshot& snap, const StaticMap& map) {
  const Pose2& pose = snap.robot.pose;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  auto world = [&](double x, double y) { return Vec2(pose.x + c * x - s * y, pose.y + s * x + c * y); };
  for (const Vec2& probe : {world(1.5, sign * 1.0), world(0.6, sign * 0.9)}) {
    if (!line_of_sight(pose.position(), probe, map)) return false;
    if (distance_to_map(probe, map) < snap.robot.radius + 0.1) return false;
    for (size_t i = 0; i < snap.people.size(); ++i) {
      const PersonState& p = snap.people[i];
      if (!p.active) continue;
      const double clearance = snap.attributes[i].radius + snap.robot.radius + 0.4;
      for (double t : {0.0, 1.0, 2.0})
        if ((p.position + t * p.velocity - probe).norm() < clearance) return false;
    }
  }
  return true;
}

std::string appearance_of(const PersonFacts& p, Wording& w) {
  std::string s = w.pick({"a person wearing a ", "a person in a ", "someone in a "}) + p.shirt +
                  " shirt";
  if (!p.hat.empty()) s += w.pick({" and a ", " with a "}) + p.hat + " hat";
  if (p.bag) s += w.pick({", carrying a bag", " with a bag"});
  return s;
}

std::string reference_of(const PersonFacts& p) {
  std::string s = "the person in the " + p.shirt + " shirt";
  if (!p.hat.empty()) s += " and " + p.hat + " hat";
  return s;
}

std::string location_phrase(const PersonFacts& p, Wording& w) {
  std::string where = p.side == "ahead" ? w.pick({"straight ahead", "ahead"}) : "on the " + p.side;
  if (p.distance_word == "close") return "close " + where;
  if (p.distance_word == "moderate") return "at a moderate distance " + where;
  return w.pick({"far ", "far away "}) + where;
}

std::string motion_phrase(const PersonFacts& p, Wording& w) {
  if (!p.moving) return w.pick({"standing still", "not moving"});
  std::string verb = w.pick({"moving", "walking"});
  std::string path = p.from_compass != p.to_compass
                         ? " from the " + p.from_compass + " to the " + p.to_compass
                         : " toward the " + p.heading_compass;
  return verb + path + " at a " + p.speed_word + " speed";
}

std::string intent_phrase(const PersonFacts& p, Wording& w) {
  switch (p.intent) {
    case Intent::kStanding: return w.pick({"keep standing still", "stay where they are"});
    case Intent::kCrossLeftRight: return "cross in front of the robot from left to right";
    case Intent::kCrossRightLeft: return "cross in front of the robot from right to left";
    case Intent::kApproach:
      return w.pick({"come close to the robot, walking toward the ", "approach the robot, heading "
                     "toward the "}) + p.heading_compass;
    case Intent::kPassLeft: return "pass the robot on its left";
    case Intent::kPassRight: return "pass the robot on its right";
    case Intent::kWalkAway:
      return w.pick({"keep walking away from the robot toward the ",
                     "continue walking away toward the "}) + p.heading_compass;
    case Intent::kContinue:
      return p.from_compass != p.to_compass
                 ? w.pick({"continue walking", "keep walking"}) + " from the " + p.from_compass +
                       " to the " + p.to_compass
                 : w.pick({"continue walking", "keep walking"}) + " toward the " +
                       p.heading_compass;
  }
  return "keep standing still";
}

std::string subject(const SceneFacts& f, size_t i) {
  return f.people.size() == 1 ? "the human" : f.people[i].reference;
}

size_t described_count(const SceneFacts& f, const AnnotatorOptions& o) {
  return std::min(f.people.size(), static_cast<size_t>(std::max(0, o.max_described)));
}

std::string perception(const SceneFacts& f, const AnnotatorOptions& o, Wording& w) {
  const std::string motion = f.robot_moving ? "moving forward" : w.pick({"stopped", "standing still"});
  std::string s = w.choose(2) == 0
                      ? "The robot is " + motion + " " + f.setting + " with a " + f.density +
                            " crowd density."
                      : "The robot is " + motion + " " + f.setting + ", and the crowd density is " +
                            f.density + ".";
  const size_t n = f.people.size();
  if (n == 0) return s + " " + w.pick({"There are no humans in view.", "No humans are visible."});
  s += n == 1 ? " There is one human, " : " There are " + number_word(n) + " humans: ";
  const size_t shown = described_count(f, o);
  for (size_t i = 0; i < shown; ++i) {
    if (i > 0) s += i + 1 == shown ? "; and " : "; ";
    // Appearance, place and motion each draw their own phrasing.
    s += appearance_of(f.people[i], w);
    s += ", " + location_phrase(f.people[i], w);
    s += ", " + motion_phrase(f.people[i], w);
  }
  s += ".";
  if (shown < n) s += " " + w.pick({"The others are farther away.", "Others are farther away."});
  return s;
}

std::string prediction(const SceneFacts& f, const AnnotatorOptions& o, Wording& w) {
  if (f.people.empty())
    return w.pick({"There are no humans in view, so the path should stay clear.",
                   "No humans are visible; the way ahead should stay clear."});
  std::string s;
  for (size_t i = 0; i < described_count(f, o); ++i) {
    if (i > 0) s += " ";
    // One phrasing draw per statement: operands of + have no evaluation order.
    s += capitalise(subject(f, i)) + w.pick({" will ", " is likely to "});
    s += intent_phrase(f.people[i], w) + ".";
  }
  return s;
}

std::string sides_sentence(const SceneFacts& f, Wording& w) {
  if (f.left_free && f.right_free) return w.pick({"There is room on both sides.", "Both sides are free."});
  if (f.left_free) return "The left side is free, but the right side is not.";
  if (f.right_free) return "The right side is free, but the left side is not.";
  return w.pick({"Neither side has enough room.", "Both sides are blocked."});
}

std::string reasoning(const SceneFacts& f, Wording& w) {
  if (f.people.empty()) {
    std::string s = w.pick({"No humans are near the robot's path, so the way ahead is clear.",
                            "Nobody is in view, so the path ahead is clear."});
    return s + " " + sides_sentence(f, w);
  }
  if (f.blocker >= 0) {
    const PersonFacts& p = f.people[f.blocker];
    const std::string how_far = p.distance_word == "moderate" ? "at a moderate distance" : p.distance_word;
    std::string s = capitalise(p.reference) + " is " + how_far + " in the robot's path" +
                    (p.moving ? w.pick({" and moving", " and walking"}) + " toward the " + p.heading_compass
                              : std::string(" and standing still")) +
                    ", so the path ahead is blocked.";
    return s + " " + sides_sentence(f, w);
  }
  const PersonFacts& p = f.people.front();
  const bool may_enter = p.intent == Intent::kCrossLeftRight ||
                         p.intent == Intent::kCrossRightLeft || p.intent == Intent::kApproach;
  std::string s = capitalise(p.reference) + " is " + location_phrase(p, w);
  s += may_enter ? ", and may enter the robot's path soon, so the robot must be careful."
                 : w.pick({", but not in the robot's path, so the way ahead is clear.",
                           ", away from the robot's path, so the path ahead is clear."});
  return s + " " + sides_sentence(f, w);
}

std::string explanation(const SceneFacts& f, const agents::Action& a, Wording& w) {
  const PersonFacts* key = f.blocker >= 0 ? &f.people[f.blocker]
                                          : (f.people.empty() ? nullptr : &f.people.front());
  const std::string who = key ? key->reference : "the people around";
  using agents::Maneuver;
  switch (a.maneuver) {
    case Maneuver::kStop:
      return f.blocker >= 0
                 ? capitalise(who) + " blocks the path, so " +
                       w.pick({"stopping and waiting for a clear path avoids a collision.",
                               "waiting for a clear path is the safe choice."})
                 : w.pick({"Stopping keeps the robot safe until the way is clear.",
                           "Waiting keeps everyone safe until the way is clear."});
    case Maneuver::kContinueForward:
      return (f.blocker >= 0 ? std::string("The robot can still keep moving forward")
                             : w.pick({"The path ahead is clear, so the robot can keep moving forward",
                                       "Nothing blocks the way, so the robot can keep going forward"})) +
             " at a " + agents::to_string(a.speed) + " speed" +
             (key && key->distance_word == "close" ? " while keeping a safe distance from " + who : "") +
             ".";
    case Maneuver::kTurnLeft:
    case Maneuver::kVeerLeft:
      return "Moving to the left keeps a comfortable distance from " + who +
             w.pick({", and the left side is free.", ", using the free space on the left."});
    case Maneuver::kTurnRight:
    case Maneuver::kVeerRight:
      return "Moving to the right keeps a comfortable distance from " + who +
             w.pick({", and the right side is free.", ", using the free space on the right."});
    case Maneuver::kSlowDown:
      return "Slowing down gives " + who + " time and space to pass safely.";
    case Maneuver::kSpeedUp:
      return "The way ahead is clear, so speeding up helps the robot reach its goal sooner.";
    case Maneuver::kYield:
      return "Yielding lets " + who + " pass first, which is the polite and safe choice.";
    case Maneuver::kFollow:
      return "Following " + who + " lets the robot move with the flow of people.";
    case Maneuver::kBackUp:
      return capitalise(who) + " is too close, so backing up restores a safe distance.";
  }
  return "This is the safest choice.";
}

}  // namespace

std::string compass_word(double angle) {
  static const char* kWords[8] = {"north", "northwest", "west", "southwest",
                                  "south", "southeast", "east", "northeast"};
  int k = static_cast<int>(std::lround(wrap_angle(angle) / (M_PI / 4)));
  return kWords[((k % 8) + 8) % 8];
}

std::string crowd_density_word(int n) {
  if (n <= 1) return "very low";
  if (n <= 3) return "low";
  if (n <= 6) return "medium";
  return "high";
}

std::string speed_word(double speed) {
  if (speed < 0.7) return "slow";
  if (speed < 1.3) return "moderate";
  return "fast";
}

std::string distance_word(double d) {
  if (d < kCloseDistance) return "close";
  if (d < kModerateDistance) return "moderate";
  return "far";
}

std::string colour_name(const Rgb& c) {
  struct Named {
    const char* name;
    Rgb rgb;
  };
  // The crowd's palette (agents/crowd/attributes.cpp).
  static const Named kPalette[] = {
      {"red", {200, 30, 30}},     {"blue", {30, 70, 200}},    {"green", {30, 150, 50}},
      {"yellow", {230, 200, 30}}, {"white", {235, 235, 235}}, {"black", {25, 25, 25}},
      {"grey", {130, 130, 130}},  {"orange", {240, 130, 20}}, {"purple", {120, 40, 160}},
      {"brown", {110, 70, 35}},
  };
  const char* best = "grey";
  long best_d = -1;
  for (const Named& n : kPalette) {
    long dr = c.r - n.rgb.r, dg = c.g - n.rgb.g, db = c.b - n.rgb.b;
    long d = dr * dr + dg * dg + db * db;
    if (best_d < 0 || d < best_d) best_d = d, best = n.name;
  }
  return best;
}

SceneFacts scene_facts(const Snapshot& snap, const scenarios::Scenario& scenario,
                       const std::vector<VisiblePerson>& visible, const AnnotatorOptions& options) {
  SceneFacts f;
  const Pose2& pose = snap.robot.pose;
  f.setting = setting_phrase(surface_at(pose.position(), scenario.map), scenario.map.indoor);
  f.robot_moving = snap.robot.v > 0.05;
  f.density = crowd_density_word(static_cast<int>(visible.size()));
  for (const VisiblePerson& v : visible) {
    const PersonState& p = snap.people.at(v.id);
    const PersonAttributes& a = snap.attributes.at(v.id);
    PersonFacts pf;
    pf.id = v.id;
    pf.rel_position = to_robot_frame(p.position - pose.position(), pose.theta);
    pf.rel_velocity = to_robot_frame(p.velocity, pose.theta);
    pf.distance = pf.rel_position.norm();
    pf.bearing = std::atan2(pf.rel_position.y(), pf.rel_position.x());
    pf.speed = pf.rel_velocity.norm();
    // "ahead" exactly where the compass word is "north", so side and direction never disagree.
    constexpr double kAheadHalfAngle = M_PI / 8;
    pf.side = std::abs(pf.bearing) < kAheadHalfAngle ? "ahead" : (pf.bearing > 0 ? "left" : "right");
    pf.distance_word = distance_word(pf.distance);
    pf.moving = pf.speed >= kStandingSpeed;
    pf.speed_word = pf.moving ? speed_word(pf.speed) : "";
    const Vec2 later = pf.rel_position + options.prediction_horizon * pf.rel_velocity;
    pf.from_compass = compass_word(pf.bearing);
    pf.to_compass = compass_word(std::atan2(later.y(), later.x()));
    pf.heading_compass = compass_word(std::atan2(pf.rel_velocity.y(), pf.rel_velocity.x()));
    pf.intent = predict_intent(pf.rel_position, pf.rel_velocity, options.prediction_horizon);
    const double corridor = snap.robot.radius + a.radius + 0.4;
    for (double t : {0.0, 1.0, 2.0}) {
      const Vec2 q = pf.rel_position + t * pf.rel_velocity;
      if (q.x() > 0 && q.x() < kPathLength && std::abs(q.y()) < corridor) pf.in_path = true;
    }
    pf.shirt = a.shirt_name;
    pf.hat = a.hat ? colour_name(a.hat_colour) : "";
    pf.bag = a.bag;
    pf.reference = reference_of(pf);
    f.people.push_back(std::move(pf));
  }
  std::stable_sort(f.people.begin(), f.people.end(),
                   [](const PersonFacts& a, const PersonFacts& b) { return a.distance < b.distance; });
  for (size_t i = 0; i < f.people.size(); ++i)
    if (f.people[i].in_path) {
      f.blocker = static_cast<int>(i);
      break;
    }
  f.left_free = side_free(+1, snap, scenario.map);
  f.right_free = side_free(-1, snap, scenario.map);
  return f;
}

Dialog annotate(const SceneFacts& facts_in, const agents::Action& action,
                std::uint64_t wording_seed, const AnnotatorOptions& options) {
  Dialog d;
  d.facts = facts_in;
  d.action = action;
  Wording w(wording_seed, options.vary_wording);
  const std::string answers[5] = {perception(d.facts, options, w), prediction(d.facts, options, w),
                                  reasoning(d.facts, w), agents::format_action(action),
                                  explanation(d.facts, action, w)};
  for (int i = 0; i < 5; ++i) d.turns[i] = {kQuestions[i], answers[i]};
  return d;
}

}  // namespace socnav::sim::dataset
