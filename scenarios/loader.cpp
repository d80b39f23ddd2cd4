// Scenario loading: YAML -> Value tree -> extends: merge -> strict, typed Scenario.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>

#include "scenarios/scenario.h"
#include "scenarios/vary.h"
#include "sim/core/shortest_path.h"

namespace socnav::scenarios {
namespace {

namespace fs = std::filesystem;
constexpr double kBig = 1e6;  // m, bound on any coordinate

sim::Surface parse_surface(const Value& v) {
  const std::string& s = v.as_string();
  if (s == "sidewalk") return sim::Surface::kSidewalk;
  if (s == "road") return sim::Surface::kRoad;
  if (s == "grass") return sim::Surface::kGrass;
  if (s == "indoor") return sim::Surface::kIndoor;
  if (s == "crosswalk") return sim::Surface::kCrosswalk;
  v.fail("unknown surface '" + s + "' (expected one of: sidewalk, road, grass, indoor, crosswalk)");
}

std::vector<sim::Vec2> parse_polyline(const Value& v, size_t min_points) {
  auto points = v.as_points();
  if (points.size() < min_points) {
    v.fail("expected at least " + std::to_string(min_points) + " points");
  }
  for (const auto& p : points) {
    if (std::abs(p.x()) > kBig || std::abs(p.y()) > kBig) v.fail("coordinate out of range");
  }
  return points;
}

sim::StaticMap parse_map(const Value& v) {
  sim::StaticMap map;
  if (v.is_null()) return map;
  v.check_keys({"walls", "obstacles", "doors", "regions", "surface", "indoor"});
  if (const Value* walls = v.find("walls")) {
    if (!walls->is_list()) walls->fail("expected a list of walls");
    for (const auto& w : walls->list) {
      // A wall is a polyline, written either as [[x, y], ...] or {points: [...], height: h}.
      const Value* points = &w;
      double height = 2.5, thickness = 0.1;
      if (w.is_map()) {
        w.check_keys({"points", "height", "thickness"});
        points = &w.required("points");
        height = w.number("height", height, 0.1, 100);
        thickness = w.number("thickness", thickness, 0.01, 5);
      }
      auto line = parse_polyline(*points, 2);
      for (size_t i = 0; i + 1 < line.size(); ++i) {
        map.walls.push_back({{line[i], line[i + 1]}, height, thickness});
      }
    }
  }
  if (const Value* obstacles = v.find("obstacles")) {
    if (!obstacles->is_list()) obstacles->fail("expected a list of polygons");
    for (const auto& o : obstacles->list) map.obstacles.push_back(parse_polyline(o, 3));
  }
  if (const Value* doors = v.find("doors")) {
    if (!doors->is_list()) doors->fail("expected a list of doors");
    for (const auto& d : doors->list) {
      d.check_keys({"from", "to", "height"});
      map.doors.push_back({{d.required("from").as_point(), d.required("to").as_point()},
                           d.number("height", 2.1, 0.5, 10)});
    }
  }
  if (const Value* regions = v.find("regions")) {
    if (!regions->is_list()) regions->fail("expected a list of regions");
    for (const auto& r : regions->list) {
      r.check_keys({"surface", "polygon"});
      map.regions.push_back(
          {parse_polyline(r.required("polygon"), 3), parse_surface(r.required("surface"))});
    }
  }
  if (const Value* s = v.find("surface")) map.default_surface = parse_surface(*s);
  map.indoor = v.boolean("indoor", false);
  return map;
}

sim::Pose2 parse_pose(const Value& v) {
  auto n = v.as_numbers();
  if (n.size() != 3) v.fail("expected a pose [x, y, theta]");
  if (std::abs(n[0]) > kBig || std::abs(n[1]) > kBig) v.fail("coordinate out of range");
  return {n[0], n[1], sim::wrap_angle(n[2])};
}

CameraSpec parse_camera(const Value& v) {
  CameraSpec c;
  if (v.is_null()) return c;
  v.check_keys({"mount_height", "pitch", "hfov", "image_width", "image_height", "noise"});
  c.mount_height = v.number("mount_height", c.mount_height, 0.05, 5.0);
  c.pitch = v.number("pitch", c.pitch, -1.2, 1.2);
  c.hfov = v.number("hfov", c.hfov, 0.2, 3.0);
  c.image_width = static_cast<int>(v.integer("image_width", c.image_width, 16, 4096));
  c.image_height = static_cast<int>(v.integer("image_height", c.image_height, 16, 4096));
  c.noise = v.boolean("noise", c.noise);
  return c;
}

// robot.perception: privileged | {field_of_view, range, occlusion, miss_rate, position_noise,
// velocity_noise, id_switch_rate} (a map is the sensor model, its keys defaulting as below).
PerceptionSpec parse_perception(const Value& v) {
  PerceptionSpec p;
  if (v.is_scalar()) {
    if (v.as_string() != "privileged") v.fail("expected 'privileged' or a map of sensor settings");
    return p;
  }
  if (!v.is_map()) v.fail("expected 'privileged' or a map of sensor settings");
  v.check_keys({"field_of_view", "range", "occlusion", "miss_rate", "position_noise",
                "velocity_noise", "id_switch_rate"});
  p.privileged = false;
  p.field_of_view = v.number("field_of_view", p.field_of_view, 0, 2 * M_PI);
  p.range = v.number("range", p.range, 0.1, 1000);
  p.occlusion = v.boolean("occlusion", p.occlusion);
  p.miss_rate = v.number("miss_rate", p.miss_rate, 0, 1);
  p.position_noise = v.number("position_noise", p.position_noise, 0, 5);
  p.velocity_noise = v.number("velocity_noise", p.velocity_noise, 0, 5);
  p.id_switch_rate = v.number("id_switch_rate", p.id_switch_rate, 0, 1);
  return p;
}

// robot.safety: none | evade | {type: none|evade, horizon, margin}.
SafetySpec parse_safety(const Value& v) {
  SafetySpec s;
  const Value* type = &v;
  if (v.is_map()) {
    v.check_keys({"type", "horizon", "margin"});
    type = &v.required("type");
    s.horizon = v.number("horizon", s.horizon, 0.1, 10);
    s.margin = v.number("margin", s.margin, 0, 1);
  }
  if (!type->is_scalar() || (type->as_string() != "none" && type->as_string() != "evade"))
    type->fail("expected 'none' or 'evade' (or a map with type: and horizon:, margin:)");
  s.evade = type->as_string() == "evade";
  return s;
}

RobotSpec parse_robot(const Value& v) {
  RobotSpec r;
  v.check_keys({"start", "goal", "goal_radius", "radius", "max_speed", "max_angular_speed",
                "max_acceleration", "max_angular_acceleration", "camera", "perception", "safety"});
  r.start = parse_pose(v.required("start"));
  r.goal = v.required("goal").as_point();
  r.goal_radius = v.number("goal_radius", r.goal_radius, 0.01, 10);
  r.radius = v.number("radius", r.radius, 0.05, 2);
  r.max_speed = v.number("max_speed", r.max_speed, 0.01, 5);
  r.max_angular_speed = v.number("max_angular_speed", r.max_angular_speed, 0.01, 10);
  r.max_acceleration = v.number("max_acceleration", r.max_acceleration, 0.01, 20);
  r.max_angular_acceleration =
      v.number("max_angular_acceleration", r.max_angular_acceleration, 0.01, 50);
  if (const Value* cam = v.find("camera")) r.camera = parse_camera(*cam);
  if (const Value* p = v.find("perception")) r.perception = parse_perception(*p);
  if (const Value* s = v.find("safety")) r.safety = parse_safety(*s);
  return r;
}

Component parse_component(const Value& v, const std::string& default_type) {
  Component c;
  c.where = v.where;
  c.type = default_type;
  c.params.kind = Value::Kind::kMap;
  c.params.where = v.where;
  c.params.path = v.path;
  if (v.is_null()) return c;
  if (v.is_scalar()) {  // shorthand: `model: orca`
    c.type = v.as_string();
    return c;
  }
  if (!v.is_map()) v.fail("expected a name or a map with 'type'");
  c.params = v;
  if (const Value* t = v.find("type")) c.type = t->as_string();
  // `type` is the component's name, not one of its parameters.
  auto& m = c.params.map;
  for (auto it = m.begin(); it != m.end(); ++it) {
    if (it->first == "type") {
      m.erase(it);
      break;
    }
  }
  return c;
}

constexpr const char* kReactions[] = {"regular", "impassive", "surprised",
                                      "scared",  "curious",   "threatening"};

PersonSpec parse_person(const Value& v) {
  PersonSpec p;
  p.where = v.where;
  if (!v.is_map()) v.fail("expected a person (a map with start, behaviour, ...)");
  v.check_keys({"start", "heading", "behaviour", "reaction", "attributes", "group"});
  p.behaviour = parse_component(v.find("behaviour") ? *v.find("behaviour") : Value{}, "stand");
  // A replayed person starts where the recorded track starts; everyone else needs a start.
  if (p.behaviour.type != "replay" || v.has("start")) p.start = v.required("start").as_point();
  if (std::abs(p.start.x()) > kBig || std::abs(p.start.y()) > kBig) {
    v.required("start").fail("coordinate out of range");
  }
  if (const Value* h = v.find("heading")) {
    p.heading = h->as_number(-10, 10);
    p.heading_given = true;
  }
  if (const Value* r = v.find("reaction")) {
    p.reaction = r->as_string();
    bool known = false;
    std::string names;
    for (const char* k : kReactions) {
      known = known || p.reaction == k;
      names += (names.empty() ? "" : ", ") + std::string(k);
    }
    if (!known) r->fail("unknown reaction '" + p.reaction + "' (expected one of: " + names + ")");
  }
  if (const Value* a = v.find("attributes")) {
    if (!a->is_map()) a->fail("expected a map of attributes");
    p.attributes = *a;
  }
  p.group = static_cast<int>(v.integer("group", -1, 0, 100000));
  return p;
}

CrowdSpec parse_crowd(const Value& v) {
  CrowdSpec c;
  c.model = parse_component(Value{}, "simple");
  if (v.is_null()) return c;
  v.check_keys({"model", "people", "groups", "spawns", "attributes"});
  if (const Value* m = v.find("model")) c.model = parse_component(*m, "simple");
  if (const Value* g = v.find("groups")) {
    if (!g->is_list()) g->fail("expected a list of groups");
    for (const auto& item : g->list) {
      if (!item.is_map()) item.fail("expected a group (a map with formation, ...)");
      item.required("formation").as_string();
    }
    c.groups = *g;
  }
  if (const Value* people = v.find("people")) {
    if (!people->is_list()) people->fail("expected a list of people");
    for (const auto& p : people->list) {
      c.people.push_back(parse_person(p));
      int g = c.people.back().group;
      size_t n = c.groups.is_list() ? c.groups.list.size() : 0;
      if (g >= 0 && static_cast<size_t>(g) >= n) {
        p.required("group").fail("group " + std::to_string(g) +
                                 " does not exist (crowd.groups has " + std::to_string(n) + ")");
      }
    }
  }
  if (const Value* s = v.find("spawns")) {
    if (!s->is_list()) s->fail("expected a list of spawn blocks");
    for (const auto& item : s->list) {
      if (!item.is_map()) item.fail("expected a spawn block (a map with region, count, ...)");
      if (item.string("type", "region") != "replay") item.required("region");  // replay: the file
    }
    c.spawns = *s;
  }
  if (const Value* a = v.find("attributes")) {
    if (!a->is_map()) a->fail("expected a map of attribute distributions");
    c.attributes = *a;
  }
  return c;
}

// policy.latency: none | measured | SECONDS | {per_image, per_prompt_token, per_generated_token}.
LatencySpec parse_latency(const Value& v) {
  constexpr double kMaxLatency = 60;  // s
  LatencySpec l;
  if (v.is_map()) {
    v.check_keys({"per_image", "per_prompt_token", "per_generated_token"});
    l.kind = LatencySpec::Kind::kCostModel;
    l.per_image = v.number("per_image", 0, 0, kMaxLatency);
    l.per_prompt_token = v.number("per_prompt_token", 0, 0, 1);
    l.per_generated_token = v.number("per_generated_token", 0, 0, 1);
    return l;
  }
  if (v.is_scalar() && (v.scalar == "none" || v.scalar == "measured")) {
    l.kind = v.scalar == "none" ? LatencySpec::Kind::kNone : LatencySpec::Kind::kMeasured;
    return l;
  }
  if (!v.is_scalar())
    v.fail("expected none, measured, a delay in seconds or {per_image, per_prompt_token, "
           "per_generated_token}");
  l.seconds = v.as_number(0, kMaxLatency);
  l.kind = l.seconds > 0 ? LatencySpec::Kind::kFixed : LatencySpec::Kind::kNone;
  return l;
}

PolicySpec parse_policy(const Value& v) {
  PolicySpec p;
  Component c = parse_component(v, p.name);
  auto& m = c.params.map;
  for (auto it = m.begin(); it != m.end();) {  // name and latency are the episode's, not params
    if (it->first == "name") {
      c.type = it->second.as_string();
      it = m.erase(it);
    } else if (it->first == "latency") {
      p.latency = parse_latency(it->second);
      it = m.erase(it);
    } else {
      ++it;
    }
  }
  p.name = c.type;
  p.params = c.params;
  return p;
}

// ---- Geometry checks: every hand-placed person and the robot start clear of the map and of
// each other, every goal reachable on the static map (sim::ClearanceGrid). People are checked
// at the largest radius their attribute distribution allows, so a file valid for one seed is
// valid for all.

// m, the crowd's default radius when no distribution is given, and the range a person's radius
// may take (agents/crowd/attributes.cpp draws within it).
constexpr double kDefaultPersonRadius = 0.25;
constexpr double kMinPersonRadius = 0.1, kMaxPersonRadius = 0.6;

double largest_radius(const Value* v, double fallback) {
  if (!v) return fallback;
  if (v->is_list()) {
    auto r = v->as_numbers(kMinPersonRadius, kMaxPersonRadius);
    if (r.size() != 2) v->fail("expected a number or a range [lo, hi]");
    return std::max(r[0], r[1]);
  }
  return v->as_number(kMinPersonRadius, kMaxPersonRadius);
}

double person_radius(const CrowdSpec& crowd, const PersonSpec& p) {
  double r = largest_radius(crowd.attributes.find("radius"), kDefaultPersonRadius);
  return largest_radius(p.attributes.find("radius"), r);
}

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

std::string metres(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f m", x);
  return buf;
}

// Fails at `where` unless a disc of `radius` at `p` keeps clear of walls and obstacles.
void check_clear(const sim::StaticMap& map, const sim::Vec2& p, double radius, const Value& where,
                 const std::string& what) {
  if (sim::inside_obstacle(p, map)) where.fail(what + " lies inside an obstacle");
  double d = sim::distance_to_map(p, map);
  if (d < radius) {
    where.fail(what + " overlaps a wall or obstacle edge (" + metres(d) + " from it, radius " +
               metres(radius) + ")");
  }
}

// One grid per clearance, built on first use.
class Grids {
 public:
  Grids(const sim::StaticMap& map, std::vector<sim::Vec2> include)
      : map_(map), include_(std::move(include)) {}
  const sim::ClearanceGrid& at(double clearance) {
    for (auto& [c, g] : grids_)
      if (c == clearance) return *g;
    grids_.emplace_back(clearance, std::make_unique<sim::ClearanceGrid>(map_, clearance, include_));
    return *grids_.back().second;
  }

 private:
  const sim::StaticMap& map_;
  std::vector<sim::Vec2> include_;
  std::vector<std::pair<double, std::unique_ptr<sim::ClearanceGrid>>> grids_;
};

// A person's route as (point, where it is written) pairs, from their behaviour or group.
struct RoutePoint {
  sim::Vec2 p;
  const Value* where;
};

std::vector<RoutePoint> waypoint_list(const Value* list) {
  std::vector<RoutePoint> out;
  if (!list) return out;
  if (!list->is_list()) list->fail("expected a list of points [[x, y], ...]");
  for (const auto& w : list->list) out.push_back({w.as_point(), &w});
  return out;
}

void check_route(Grids& grids, const sim::StaticMap& map, sim::Vec2 start, const Value& start_at,
                 const std::vector<RoutePoint>& route, bool loop, double radius,
                 const std::string& who) {
  sim::Vec2 from = start;
  const Value* from_at = &start_at;
  std::vector<RoutePoint> legs = route;
  if (loop && route.size() > 1) legs.push_back(route.front());
  for (size_t i = 0; i < legs.size(); ++i) {
    const RoutePoint& to = legs[i];
    if (i < route.size()) check_clear(map, to.p, radius, *to.where, who + " waypoint");
    if (!grids.at(radius).reachable(from, to.p)) {
      to.where->fail("unreachable: no collision-free path on the static map from " + from_at->path +
                     " for " + who + " (radius " + metres(radius) + ")");
    }
    from = to.p;
    from_at = to.where;
  }
}

void check_geometry(const Scenario& s, const Value& doc) {
  const Value& robot = doc.required("robot");
  const Value& robot_start = robot.required("start");
  const Value& robot_goal = robot.required("goal");
  const sim::Vec2 start = s.robot.start.position();
  check_clear(s.map, start, s.robot.radius, robot_start, "robot start");
  if (sim::inside_obstacle(s.robot.goal, s.map))
    robot_goal.fail("robot goal lies inside an obstacle");

  // The grids must cover every point that is queried: starts, goals, waypoints, queue heads.
  std::vector<sim::Vec2> include{start, s.robot.goal};
  auto include_points = [&include](const Value* list) {
    if (!list || !list->is_list()) return;
    for (const auto& w : list->list)
      if (w.is_list() && w.list.size() == 2) include.push_back(w.as_point());
  };
  for (const auto& p : s.crowd.people) {
    include.push_back(p.start);
    include_points(p.behaviour.params.find("waypoints"));
    if (p.behaviour.type == "queue" && p.behaviour.params.find("head"))
      include.push_back(p.behaviour.params.find("head")->as_point());
  }
  if (s.crowd.groups.is_list())
    for (const auto& g : s.crowd.groups.list) include_points(g.find("waypoints"));
  Grids grids(s.map, include);
  const sim::ClearanceGrid& robot_grid = grids.at(s.robot.radius);
  if (!robot_grid.point_free(s.robot.goal)) {
    robot_goal.fail("robot goal is closer than the robot radius (" + metres(s.robot.radius) +
                    ") to a wall or obstacle: the robot cannot reach it");
  }
  if (!robot_grid.reachable(start, s.robot.goal)) {
    robot_goal.fail(
        "robot goal is unreachable: no collision-free path on the static map from "
        "robot.start for a robot of radius " +
        metres(s.robot.radius));
  }
  // A goal the robot cannot reach in time even on the shortest path at full speed.
  double shortest = 0;
  {
    std::vector<sim::Vec2> path = robot_grid.path(start, s.robot.goal);
    for (size_t i = 0; i + 1 < path.size(); ++i) shortest += (path[i + 1] - path[i]).norm();
  }
  if (shortest / s.robot.max_speed > s.time_limit) {
    const Value* tl = doc.find("time_limit");
    (tl ? *tl : robot_goal)
        .fail("time_limit " + number_text(s.time_limit) + " s is too short: the shortest path (" +
              metres(shortest) + ") takes " + number_text(shortest / s.robot.max_speed) +
              " s at robot.max_speed (" + number_text(s.robot.max_speed) + " m/s)");
  }

  const Value* people_list = doc.find("crowd") ? doc.find("crowd")->find("people") : nullptr;
  const Value* groups = s.crowd.groups.is_list() ? &s.crowd.groups : nullptr;
  std::vector<double> radii;
  for (size_t i = 0; i < s.crowd.people.size(); ++i) {
    const PersonSpec& p = s.crowd.people[i];
    const Value& pv = people_list->list[i];
    radii.push_back(person_radius(s.crowd, p));
    if (p.behaviour.type == "replay") continue;  // starts where its recorded track starts
    const Value& start_at = pv.required("start");
    const std::string who = "person " + std::to_string(i);
    const double r = radii.back();
    check_clear(s.map, p.start, r, start_at, who);
    double to_robot = (p.start - start).norm();
    if (to_robot < r + s.robot.radius) {
      start_at.fail(who + " overlaps the robot start (" + metres(to_robot) + " apart, radii " +
                    metres(r) + " + " + metres(s.robot.radius) + ")");
    }
    for (size_t j = 0; j < i; ++j) {
      if (s.crowd.people[j].behaviour.type == "replay") continue;
      double d = (p.start - s.crowd.people[j].start).norm();
      if (d < r + radii[j]) {
        start_at.fail(who + " overlaps person " + std::to_string(j) + " (" + metres(d) +
                      " apart, radii " + metres(r) + " + " + metres(radii[j]) + ")");
      }
    }
    // Routes: the person's own waypoints or queue head; a walking group's waypoints.
    const Value& b = p.behaviour.params;
    if (p.group >= 0 && groups) {
      const Value& g = groups->list[static_cast<size_t>(p.group)];
      if (g.is_map() && g.string("formation", "") == "walk") {
        check_route(grids, s.map, p.start, start_at, waypoint_list(g.find("waypoints")),
                    g.find("loop") && g.find("loop")->as_bool(), r,
                    who + " (group " + std::to_string(p.group) + ")");
      }
    } else if (p.behaviour.type == "waypoints") {
      check_route(grids, s.map, p.start, start_at, waypoint_list(b.find("waypoints")),
                  b.find("loop") && b.find("loop")->as_bool(), r, who);
    } else if (p.behaviour.type == "queue" && b.find("head")) {
      check_route(grids, s.map, p.start, start_at, {{b.find("head")->as_point(), b.find("head")}},
                  false, r, who + " (queue head)");
    }
  }
}

// A chain of extends: longer than this is refused (a cycle is caught earlier, by name).
constexpr size_t kMaxExtendsDepth = 16;

// The identity of a file for cycle detection; never throws (an over-long path or a symlink loop
// has been refused by read_outside_file before this is asked).
std::string file_key(const fs::path& p) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal().string() : canonical.string();
}

Value resolve_extends(const Value& doc, const fs::path& dir, std::set<std::string>& chain) {
  const Value* ext = doc.find("extends");
  if (!ext) return doc;
  const std::string& name = ext->as_string();
  if (name.empty()) ext->fail("extends: expected a file name");
  fs::path base_path = dir / name;
  if (chain.size() >= kMaxExtendsDepth) {
    ext->fail("extends: chain longer than " + std::to_string(kMaxExtendsDepth) + " files");
  }
  // Regular files only (a folder, FIFO or /dev/zero is refused before it is opened).
  std::string text = read_named_file(*ext, base_path.string(), "extends: ", "file", kMaxYamlBytes);
  std::string key = file_key(base_path);
  if (chain.count(key)) ext->fail("extends: cycle through '" + name + "'");
  chain.insert(key);
  Value base = resolve_extends(parse_yaml(text, base_path.string()), base_path.parent_path(), chain);
  Value own = doc;
  auto& m = own.map;
  for (auto it = m.begin(); it != m.end(); ++it) {
    if (it->first == "extends") {
      m.erase(it);
      break;
    }
  }
  Value merged = merge(base, own);
  merged.where = doc.where;  // errors and source_file name the file that was loaded
  return merged;
}

}  // namespace

Scenario scenario_from_value(const Value& doc) {
  if (!doc.is_map()) doc.fail("expected a scenario document (a YAML map)");
  doc.check_keys({"format", "name", "description", "map", "robot", "crowd", "policy", "time_limit",
                  "physics_dt", "decision_period", "stop_on_collision", "vary"});
  const Value& format = doc.required("format");
  if (format.as_string() != kFormatV1) {
    format.fail("unsupported format '" + format.scalar + "' (expected " + kFormatV1 + ")");
  }
  Scenario s;
  s.source_file = doc.where.file;
  s.name = doc.required("name").as_string();
  s.description = doc.string("description", "");
  s.map = parse_map(doc.find("map") ? *doc.find("map") : Value{});
  s.robot = parse_robot(doc.required("robot"));
  s.crowd = parse_crowd(doc.find("crowd") ? *doc.find("crowd") : Value{});
  if (const Value* p = doc.find("policy")) s.policy = parse_policy(*p);
  s.time_limit = doc.number("time_limit", s.time_limit, 0.1, 36000);
  s.physics_dt = doc.number("physics_dt", s.physics_dt, 0.001, 0.5);
  s.decision_period = doc.number("decision_period", s.decision_period, s.physics_dt, 60);
  {
    double steps = s.decision_period / s.physics_dt;
    if (std::abs(steps - std::round(steps)) > 1e-6 * steps) {
      const Value* at =
          doc.find("decision_period") ? doc.find("decision_period") : doc.find("physics_dt");
      at->fail("decision_period (" + number_text(s.decision_period) +
               " s) must be a whole multiple of physics_dt (" + number_text(s.physics_dt) + " s)");
    }
  }
  s.stop_on_collision = doc.boolean("stop_on_collision", s.stop_on_collision);
  if (const Value* v = doc.find("vary")) {
    s.vary = *v;
    // A malformed vary: block is an error even outside a suite. Checked, not expanded: every
    // variation is materialised through here, and expanding N variations each time was O(N^2).
    check_vary(s.vary);
  }
  s.resolved = doc;
  check_geometry(s, doc);
  return s;
}

Scenario load_scenario_text(const std::string& yaml, const std::string& name_for_errors) {
  Value doc = parse_yaml(yaml, name_for_errors);
  std::set<std::string> chain;
  fs::path dir = fs::path(name_for_errors).parent_path();
  return scenario_from_value(resolve_extends(doc, dir.empty() ? "." : dir, chain));
}

Scenario load_scenario(const std::string& path) {
  Value doc = parse_yaml_file(path);
  std::set<std::string> chain{file_key(path)};
  return scenario_from_value(resolve_extends(doc, fs::path(path).parent_path(), chain));
}

}  // namespace socnav::scenarios
