// scenario_to_value: the fully resolved scenario (after extends: and defaults) as a document,
// for `socnav scenarios show`. Loading the output again gives the same Scenario.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "scenarios/scenario.h"

namespace socnav::scenarios {
namespace {

Value text(const std::string& s) {
  Value v;
  v.kind = Value::Kind::kScalar;
  v.scalar = s;
  return v;
}

// Shortest text that reads back as the same double.
Value number(double x) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return text(buf);
}

Value boolean(bool b) { return text(b ? "true" : "false"); }

Value list(std::vector<Value> items) {
  Value v;
  v.kind = Value::Kind::kList;
  v.list = std::move(items);
  return v;
}

Value point(const sim::Vec2& p) { return list({number(p.x()), number(p.y())}); }

Value points(const std::vector<sim::Vec2>& ps) {
  std::vector<Value> items;
  for (const auto& p : ps) items.push_back(point(p));
  return list(std::move(items));
}

struct MapBuilder {
  Value v = Value::empty_map();
  MapBuilder& add(const std::string& key, Value value) {
    v.map.emplace_back(key, std::move(value));
    return *this;
  }
};

// A component block {type: NAME, params...} with `name_key` holding the name.
Value component(const std::string& name_key, const std::string& name, const Value& params) {
  MapBuilder b;
  b.add(name_key, text(name));
  if (params.is_map())
    for (const auto& [k, v] : params.map) b.add(k, v);
  return b.v;
}

Value latency(const LatencySpec& l) {
  switch (l.kind) {
    case LatencySpec::Kind::kNone: return text("none");
    case LatencySpec::Kind::kMeasured: return text("measured");
    case LatencySpec::Kind::kFixed: return number(l.seconds);
    case LatencySpec::Kind::kCostModel: {
      MapBuilder b;
      b.add("per_image", number(l.per_image))
          .add("per_prompt_token", number(l.per_prompt_token))
          .add("per_generated_token", number(l.per_generated_token));
      return b.v;
    }
  }
  return text("none");
}

Value perception(const PerceptionSpec& p) {
  if (p.privileged) return text("privileged");
  MapBuilder b;
  b.add("field_of_view", number(p.field_of_view))
      .add("range", number(p.range))
      .add("occlusion", boolean(p.occlusion))
      .add("miss_rate", number(p.miss_rate))
      .add("position_noise", number(p.position_noise))
      .add("velocity_noise", number(p.velocity_noise))
      .add("id_switch_rate", number(p.id_switch_rate));
  return b.v;
}

Value safety(const SafetySpec& s) {
  MapBuilder b;
  b.add("type", text(s.evade ? "evade" : "none"))
      .add("horizon", number(s.horizon))
      .add("margin", number(s.margin));
  return b.v;
}

Value policy(const PolicySpec& p) {
  Value v = component("name", p.name, p.params);
  v.map.emplace_back("latency", latency(p.latency));
  return v;
}

Value or_empty_map(const Value& v) { return v.is_null() ? Value::empty_map() : v; }
Value or_empty_list(const Value& v) { return v.is_null() ? list({}) : v; }

}  // namespace

Value scenario_to_value(const Scenario& s) {
  MapBuilder map;
  std::vector<Value> walls, obstacles, doors, regions;
  for (const auto& w : s.map.walls) {
    walls.push_back(MapBuilder()
                        .add("points", points({w.segment.a, w.segment.b}))
                        .add("height", number(w.height))
                        .add("thickness", number(w.thickness))
                        .v);
  }
  for (const auto& o : s.map.obstacles) obstacles.push_back(points(o));
  for (const auto& d : s.map.doors) {
    doors.push_back(MapBuilder()
                        .add("from", point(d.segment.a))
                        .add("to", point(d.segment.b))
                        .add("height", number(d.height))
                        .v);
  }
  for (const auto& r : s.map.regions) {
    regions.push_back(MapBuilder()
                          .add("surface", text(sim::to_string(r.surface)))
                          .add("polygon", points(r.polygon))
                          .v);
  }
  map.add("surface", text(sim::to_string(s.map.default_surface)))
      .add("indoor", boolean(s.map.indoor))
      .add("walls", list(walls))
      .add("obstacles", list(obstacles))
      .add("doors", list(doors))
      .add("regions", list(regions));

  const RobotSpec& r = s.robot;
  const CameraSpec& c = r.camera;
  MapBuilder camera;
  camera.add("mount_height", number(c.mount_height))
      .add("pitch", number(c.pitch))
      .add("hfov", number(c.hfov))
      .add("image_width", number(c.image_width))
      .add("image_height", number(c.image_height))
      .add("noise", boolean(c.noise));
  MapBuilder robot;
  robot.add("start", list({number(r.start.x), number(r.start.y), number(r.start.theta)}))
      .add("goal", point(r.goal))
      .add("goal_radius", number(r.goal_radius))
      .add("radius", number(r.radius))
      .add("max_speed", number(r.max_speed))
      .add("max_angular_speed", number(r.max_angular_speed))
      .add("max_acceleration", number(r.max_acceleration))
      .add("max_angular_acceleration", number(r.max_angular_acceleration))
      .add("camera", camera.v);
  // Written only when set, so that the documents (and config hashes) of every scenario from
  // before the perception stage stay as they were.
  if (!r.perception.privileged) robot.add("perception", perception(r.perception));
  if (r.safety.evade) robot.add("safety", safety(r.safety));

  std::vector<Value> people;
  for (const auto& p : s.crowd.people) {
    MapBuilder person;
    person.add("start", point(p.start));
    if (p.heading_given) person.add("heading", number(p.heading));
    person.add("behaviour", component("type", p.behaviour.type, p.behaviour.params))
        .add("reaction", text(p.reaction))
        .add("attributes", or_empty_map(p.attributes));
    if (p.group >= 0) person.add("group", number(p.group));
    people.push_back(person.v);
  }
  MapBuilder crowd;
  crowd.add("model", component("type", s.crowd.model.type, s.crowd.model.params))
      .add("attributes", or_empty_map(s.crowd.attributes))
      .add("people", list(people))
      .add("groups", or_empty_list(s.crowd.groups))
      .add("spawns", or_empty_list(s.crowd.spawns));

  MapBuilder doc;
  doc.add("format", text(kFormatV1))
      .add("name", text(s.name))
      .add("description", text(s.description))
      .add("map", map.v)
      .add("robot", robot.v)
      .add("crowd", crowd.v)
      .add("policy", policy(s.policy))
      .add("time_limit", number(s.time_limit))
      .add("physics_dt", number(s.physics_dt))
      .add("decision_period", number(s.decision_period))
      .add("stop_on_collision", boolean(s.stop_on_collision));
  if (!s.vary.is_null()) doc.add("vary", s.vary);
  return doc.v;
}

}  // namespace socnav::scenarios
