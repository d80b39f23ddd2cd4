// Scenario loading: YAML -> Value tree -> extends: merge -> strict, typed Scenario.
#include <cmath>
#include <filesystem>
#include <set>

#include "scenarios/scenario.h"
#include "scenarios/vary.h"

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
      map.regions.push_back({parse_polyline(r.required("polygon"), 3),
                             parse_surface(r.required("surface"))});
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

RobotSpec parse_robot(const Value& v) {
  RobotSpec r;
  v.check_keys({"start", "goal", "goal_radius", "radius", "max_speed", "max_angular_speed",
                "max_acceleration", "max_angular_acceleration", "camera"});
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

PersonSpec parse_person(const Value& v) {
  PersonSpec p;
  p.where = v.where;
  v.check_keys({"start", "heading", "behaviour", "reaction", "attributes", "group"});
  p.start = v.required("start").as_point();
  if (const Value* h = v.find("heading")) {
    p.heading = h->as_number(-10, 10);
    p.heading_given = true;
  }
  p.behaviour = parse_component(v.find("behaviour") ? *v.find("behaviour") : Value{}, "stand");
  p.reaction = v.string("reaction", p.reaction);
  if (const Value* a = v.find("attributes")) p.attributes = *a;
  p.group = static_cast<int>(v.integer("group", -1, -1, 100000));
  return p;
}

CrowdSpec parse_crowd(const Value& v) {
  CrowdSpec c;
  c.model = parse_component(Value{}, "simple");
  if (v.is_null()) return c;
  v.check_keys({"model", "people", "groups", "spawns", "attributes"});
  if (const Value* m = v.find("model")) c.model = parse_component(*m, "simple");
  if (const Value* people = v.find("people")) {
    if (!people->is_list()) people->fail("expected a list of people");
    for (const auto& p : people->list) c.people.push_back(parse_person(p));
  }
  if (const Value* g = v.find("groups")) c.groups = *g;
  if (const Value* s = v.find("spawns")) c.spawns = *s;
  if (const Value* a = v.find("attributes")) c.attributes = *a;
  return c;
}

PolicySpec parse_policy(const Value& v) {
  PolicySpec p;
  Component c = parse_component(v, p.name);
  if (const Value* name = v.find("name")) {
    c.type = name->as_string();
    auto& m = c.params.map;
    for (auto it = m.begin(); it != m.end(); ++it) {
      if (it->first == "name") {
        m.erase(it);
        break;
      }
    }
  }
  p.name = c.type;
  p.params = c.params;
  return p;
}

void check_geometry(const Scenario& s, const Value& doc) {
  const Value& robot = doc.required("robot");
  auto check_free = [&](const sim::Vec2& p, double radius, const Value& where, const char* what) {
    if (sim::inside_obstacle(p, s.map)) where.fail(std::string(what) + " lies inside an obstacle");
    if (sim::distance_to_map(p, s.map) < radius) {
      where.fail(std::string(what) + " overlaps a wall (closer than its radius)");
    }
  };
  check_free(s.robot.start.position(), s.robot.radius, robot.required("start"), "robot start");
  check_free(s.robot.goal, 0.0, robot.required("goal"), "robot goal");
}

Value resolve_extends(const Value& doc, const fs::path& dir, std::set<std::string>& chain) {
  const Value* ext = doc.find("extends");
  if (!ext) return doc;
  fs::path base_path = dir / ext->as_string();
  std::string key = fs::weakly_canonical(base_path).string();
  if (chain.count(key)) ext->fail("extends: cycle through '" + ext->as_string() + "'");
  if (!fs::exists(base_path)) ext->fail("extends: no such file '" + base_path.string() + "'");
  chain.insert(key);
  Value base = resolve_extends(parse_yaml_file(base_path.string()), base_path.parent_path(), chain);
  Value own = doc;
  auto& m = own.map;
  for (auto it = m.begin(); it != m.end(); ++it) {
    if (it->first == "extends") {
      m.erase(it);
      break;
    }
  }
  return merge(base, own);
}

}  // namespace

Scenario scenario_from_value(const Value& doc) {
  if (!doc.is_map()) doc.fail("expected a scenario document (a YAML map)");
  doc.check_keys({"format", "name", "description", "map", "robot", "crowd", "policy",
                  "time_limit", "physics_dt", "decision_period", "stop_on_collision", "vary"});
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
  s.stop_on_collision = doc.boolean("stop_on_collision", s.stop_on_collision);
  if (const Value* v = doc.find("vary")) {
    s.vary = *v;
    expand_vary(s.vary, Value{});  // a malformed vary: block is an error even outside a suite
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
  std::set<std::string> chain{fs::weakly_canonical(path).string()};
  return scenario_from_value(resolve_extends(doc, fs::path(path).parent_path(), chain));
}

}  // namespace socnav::scenarios
