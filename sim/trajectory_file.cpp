#include "sim/trajectory_file.h"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "eval/metric_context.h"
#include "sim/core/csv.h"
#include "common/input_error.h"
#include "sim/episode_output.h"

namespace socnav::sim {
namespace {

constexpr double kMaxCoordinate = 1e6;  // m: anything larger is a unit or parse mistake
constexpr double kMaxTime = 1e7;        // s
constexpr size_t kMaxPeople = 100000;

// Where each known column sits in a row; -1 when the file has no such column.
struct Layout {
  int t = -1, x = -1, y = -1, theta = -1, v = -1, w = -1;
  std::vector<std::map<std::string, int>> people;  // per person: column name -> field index
  size_t fields = 0;
};

bool is_person_column(const std::string& name) {
  for (const char* c : kPersonColumns)
    if (name == c) return true;
  return false;
}

Layout read_header(const std::vector<CsvField>& header, const std::string& file, int line) {
  Layout l;
  l.fields = header.size();
  std::map<std::string, int> seen;
  for (size_t i = 0; i < header.size(); ++i) {
    const std::string& name = header[i].text;
    auto fail = [&](const std::string& m) { throw InputError({file, line, header[i].column}, m); };
    if (!seen.emplace(name, static_cast<int>(i)).second)
      fail("column '" + name + "' appears twice");
    int index = static_cast<int>(i);
    if (name == "t")
      l.t = index;
    else if (name == "robot_x")
      l.x = index;
    else if (name == "robot_y")
      l.y = index;
    else if (name == "robot_theta")
      l.theta = index;
    else if (name == "robot_v")
      l.v = index;
    else if (name == "robot_w")
      l.w = index;
    else if (name.size() > 1 && name[0] == 'p' &&
             std::isdigit(static_cast<unsigned char>(name[1]))) {
      size_t underscore = name.find('_');
      std::string number = name.substr(1, underscore - 1);
      if (underscore == std::string::npos || number.size() > 6 ||
          number.find_first_not_of("0123456789") != std::string::npos ||
          !is_person_column(name.substr(underscore + 1)))
        continue;  // not one of ours: other tools may add columns
      size_t k = std::stoul(number);
      if (k >= kMaxPeople)
        fail("person index " + number + " is over " + std::to_string(kMaxPeople));
      if (l.people.size() <= k) l.people.resize(k + 1);
      l.people[k][name.substr(underscore + 1)] = index;
    }
  }
  auto need = [&](int index, const std::string& name) {
    if (index < 0) throw InputError({file, line, 1}, "missing column '" + name + "'");
  };
  need(l.t, "t");
  need(l.x, "robot_x");
  need(l.y, "robot_y");
  for (size_t k = 0; k < l.people.size(); ++k) {
    if (l.people[k].empty()) continue;
    for (const char* c : {"x", "y"})
      if (!l.people[k].count(c))
        throw InputError({file, line, 1}, "person p" + std::to_string(k) + " has no column 'p" +
                                              std::to_string(k) + "_" + c + "'");
  }
  return l;
}

// Fills what the file left out: robot heading and speeds, people's velocities and headings
// from finite differences (backward; the first sample forward).
void derive_missing(EpisodeLog& log, const Layout& l) {
  auto& s = log.steps;
  const double dt = log.dt;
  for (size_t i = 0; i < s.size(); ++i) {
    size_t a = i > 0 ? i - 1 : 0, b = i > 0 ? i : std::min<size_t>(1, s.size() - 1);
    Vec2 d(s[b].robot.pose.x - s[a].robot.pose.x, s[b].robot.pose.y - s[a].robot.pose.y);
    if (l.theta < 0)
      s[i].robot.pose.theta =
          d.norm() > 1e-9 ? std::atan2(d.y(), d.x()) : (i ? s[i - 1].robot.pose.theta : 0);
    if (l.v < 0) s[i].robot.v = b > a ? d.norm() / dt : 0;
  }
  if (l.w < 0)
    for (size_t i = 1; i < s.size(); ++i)
      s[i].robot.w = wrap_angle(s[i].robot.pose.theta - s[i - 1].robot.pose.theta) / dt;
  for (size_t k = 0; k < l.people.size(); ++k) {
    if (l.people[k].empty()) continue;
    bool has_v = l.people[k].count("vx") && l.people[k].count("vy");
    bool has_heading = l.people[k].count("heading") > 0;
    std::optional<Vec2> previous;
    double heading = 0;
    for (auto& step : s) {
      PersonState& p = step.people[k];
      if (!p.active) {
        previous.reset();
        continue;
      }
      if (!has_v) p.velocity = previous ? Vec2((p.position - *previous) / dt) : Vec2(0, 0);
      if (!has_heading) {
        if (p.velocity.norm() > 1e-9) heading = std::atan2(p.velocity.y(), p.velocity.x());
        p.heading = heading;
      }
      previous = p.position;
    }
  }
}

}  // namespace

EpisodeLog parse_trajectory_csv(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::optional<Layout> layout;
  EpisodeLog log;
  std::vector<bool> radius_seen;
  std::vector<int> row_lines;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line[start] == '#') continue;
    std::vector<CsvField> fields = split_csv_line(line);
    if (!layout) {
      layout = read_header(fields, file, line_no);
      log.attributes.resize(layout->people.size());
      radius_seen.assign(layout->people.size(), false);
      continue;
    }
    const Layout& l = *layout;
    if (fields.size() != l.fields) {
      int column =
          fields.size() > l.fields ? fields[l.fields].column : static_cast<int>(line.size()) + 1;
      throw InputError({file, line_no, column}, "expected " + std::to_string(l.fields) +
                                                    " fields as in the header, got " +
                                                    std::to_string(fields.size()));
    }
    auto number = [&](int index, const std::string& what, double limit) {
      const CsvField& f = fields[static_cast<size_t>(index)];
      double v = 0;
      if (!parse_finite_number(f.text, v))
        throw InputError({file, line_no, f.column},
                         "expected a finite number for " + what + ", got '" + f.text + "'");
      if (std::abs(v) > limit) throw InputError({file, line_no, f.column}, what + " out of range");
      return v;
    };
    StepRecord step;
    step.t = number(l.t, "t", kMaxTime);
    step.robot.pose.x = number(l.x, "robot_x", kMaxCoordinate);
    step.robot.pose.y = number(l.y, "robot_y", kMaxCoordinate);
    if (l.theta >= 0) step.robot.pose.theta = number(l.theta, "robot_theta", 1e3);
    if (l.v >= 0) step.robot.v = number(l.v, "robot_v", 1e3);
    if (l.w >= 0) step.robot.w = number(l.w, "robot_w", 1e3);
    if (!log.steps.empty() && !(step.t > log.steps.back().t))
      throw InputError({file, line_no, fields[static_cast<size_t>(l.t)].column},
                       "t does not increase");
    step.people.resize(l.people.size());
    for (size_t k = 0; k < l.people.size(); ++k) {
      PersonState& p = step.people[k];
      p.id = static_cast<int>(k);
      const auto& columns = l.people[k];
      std::string name = "p" + std::to_string(k) + "_";
      auto cell = [&](const char* c) -> const CsvField* {
        auto it = columns.find(c);
        return it == columns.end() ? nullptr : &fields[static_cast<size_t>(it->second)];
      };
      auto value = [&](const char* c, double limit, double fallback) {
        return cell(c) ? number(columns.at(c), name + c, limit) : fallback;
      };
      p.active = !columns.empty() && !cell("x")->text.empty() && !cell("y")->text.empty();
      if (p.active && cell("active")) {
        double a = value("active", 1e3, 1);
        if (a != 0 && a != 1)
          throw InputError({file, line_no, cell("active")->column}, name + "active must be 0 or 1");
        p.active = a == 1;
      }
      if (!p.active) continue;
      p.position = {value("x", kMaxCoordinate, 0), value("y", kMaxCoordinate, 0)};
      p.velocity = {value("vx", 1e3, 0), value("vy", 1e3, 0)};
      p.heading = value("heading", 1e3, 0);
      double group = value("group", 1e9, -1);
      if (group != std::floor(group) || group < -1)
        throw InputError({file, line_no, cell("group")->column},
                         name + "group must be a whole number >= -1");
      p.group = static_cast<int>(group);
      double radius = value("radius", 100, PersonAttributes{}.radius);
      if (!(radius > 0))
        throw InputError({file, line_no, cell("radius")->column}, name + "radius must be > 0");
      if (!radius_seen[k]) log.attributes[k].radius = radius;  // the first active row's
      radius_seen[k] = true;
    }
    log.steps.push_back(std::move(step));
    row_lines.push_back(line_no);
  }
  if (!layout) throw InputError({file, 1, 1}, "empty file: expected a header line");
  if (log.steps.empty()) throw InputError({file, line_no + 1, 1}, "no rows after the header");
  const auto& s = log.steps;
  if (s.size() == 1) {
    log.dt = s[0].t;
    if (!(log.dt > 0)) throw InputError({file, row_lines[0], 1}, "one row needs t > 0 (its dt)");
  } else {
    log.dt = (s.back().t - s.front().t) / static_cast<double>(s.size() - 1);
    // socnav's rows start at t = dt (the end of the first step): take it exactly from there.
    if (std::abs(s.front().t - log.dt) < 1e-9 * log.dt) log.dt = s.front().t;
    for (size_t i = 1; i < s.size(); ++i)
      if (std::abs((s[i].t - s[i - 1].t) - log.dt) > 0.01 * log.dt)
        throw InputError({file, row_lines[i], 1}, "rows must be evenly spaced in t (mean step " +
                                                      std::to_string(log.dt) + " s, this one " +
                                                      std::to_string(s[i].t - s[i - 1].t) + " s)");
  }
  derive_missing(log, *layout);
  return log;
}

EpisodeFacts episode_facts_from_json(const std::string& text, const std::string& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(json_error_location(file, text, e.byte), "malformed JSON");
  }
  auto fail = [&](const std::string& key, const std::string& what) -> void {
    throw InputError({file, 0, 0}, "'" + key + "': expected " + what);
  };
  auto number = [&](const nlohmann::json& v, const std::string& key) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(key, "a finite number");
    return v.get<double>();
  };
  auto numbers = [&](const nlohmann::json& v, const std::string& key, size_t n) {
    if (!v.is_array() || v.size() != n) fail(key, "an array of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (size_t i = 0; i < n; ++i) out.push_back(number(v[i], key));
    return out;
  };
  if (!j.is_object()) fail("(top level)", "an object");
  if (!j.contains("robot"))
    fail("robot",
         "an object with radius, start, goal, goal_radius (episode.json from socnav "
         "0.1.0 before trajectories carried it? give --scenario)");
  const auto& r = j["robot"];
  if (!r.is_object()) fail("robot", "an object");
  EpisodeFacts f;
  eval::EpisodeInfo& info = f.info;
  for (const char* key : {"radius", "start", "goal", "goal_radius", "max_speed"})
    if (!r.contains(key)) fail(std::string("robot.") + key, "to be present");
  info.robot_radius = number(r["radius"], "robot.radius");
  std::vector<double> start = numbers(r["start"], "robot.start", 3);
  info.start = {start[0], start[1]};
  info.start_heading = start[2];
  std::vector<double> goal = numbers(r["goal"], "robot.goal", 2);
  info.goal = {goal[0], goal[1]};
  info.goal_radius = number(r["goal_radius"], "robot.goal_radius");
  info.max_speed = number(r["max_speed"], "robot.max_speed");
  if (!(info.robot_radius > 0) || !(info.goal_radius >= 0) || !(info.max_speed > 0))
    fail("robot", "radius and max_speed > 0, goal_radius >= 0");
  if (j.contains("time_limit")) info.time_limit = number(j["time_limit"], "time_limit");
  if (j.contains("walls")) {
    if (!j["walls"].is_array()) fail("walls", "an array of [x1, y1, x2, y2]");
    for (const auto& w : j["walls"]) {
      std::vector<double> s = numbers(w, "walls[]", 4);
      Wall wall;
      wall.segment = {{s[0], s[1]}, {s[2], s[3]}};
      f.map->walls.push_back(wall);
    }
  }
  info.map = f.map.get();
  if (j.contains("events") && j.contains("outcome")) {
    const auto& o = j["outcome"];
    bool known = false;
    for (Outcome c : {Outcome::kSuccess, Outcome::kCollision, Outcome::kTimeout, Outcome::kRunning})
      if (o.is_string() && o.get<std::string>() == to_string(c)) {
        f.outcome = c;
        known = true;
      }
    if (!known) fail("outcome", "success, collision, timeout or running");
    if (!j["events"].is_array()) fail("events", "an array");
    f.events.emplace();
    for (const auto& e : j["events"]) {
      if (!e.is_object() || !e.contains("t") || !e.contains("kind") || !e["kind"].is_string())
        fail("events[]", "objects with t and kind");
      Event ev;
      ev.t = number(e["t"], "events[].t");
      bool kind_known = false;
      for (EventKind k : {EventKind::kCollisionPerson, EventKind::kCollisionWall,
                          EventKind::kGoalReached, EventKind::kTimeout})
        if (e["kind"].get<std::string>() == to_string(k)) {
          ev.kind = k;
          kind_known = true;
        }
      if (!kind_known)
        fail("events[].kind", "collision_person, collision_wall, goal_reached or timeout");
      if (e.contains("person")) {
        double k = number(e["person"], "events[].person");
        if (k < 0 || k != std::floor(k) || k >= kMaxPeople)
          fail("events[].person", "a person index");
        ev.other = static_cast<int>(k);
      }
      if (e.contains("robot_at_fault")) {
        if (!e["robot_at_fault"].is_boolean()) fail("events[].robot_at_fault", "true or false");
        ev.robot_at_fault = e["robot_at_fault"].get<bool>();
      }
      f.events->push_back(ev);
    }
  }
  if (j.contains("decisions")) {
    if (!j["decisions"].is_array()) fail("decisions", "an array");
    for (const auto& d : j["decisions"]) {
      if (!d.is_object() || !d.contains("t")) fail("decisions[]", "objects with t");
      DecisionRecord rec;
      rec.t = number(d["t"], "decisions[].t");
      if (d.contains("age")) rec.age = number(d["age"], "decisions[].age");
      for (auto [key, field] : {std::pair{"text", &rec.text}, std::pair{"action", &rec.action},
                                std::pair{"status", &rec.status},
                                std::pair{"plan_status", &rec.plan_status}}) {
        if (!d.contains(key)) continue;
        if (!d[key].is_string()) fail(std::string("decisions[].") + key, "a string");
        *field = d[key].get<std::string>();
      }
      if (d.contains("velocity")) {
        const auto& vw = d["velocity"];
        if (!vw.is_array() || vw.size() != 2) fail("decisions[].velocity", "[v, w]");
        rec.direct = true;
        rec.v = number(vw[0], "decisions[].velocity");
        rec.w = number(vw[1], "decisions[].velocity");
      }
      f.decisions.push_back(std::move(rec));
    }
  }
  return f;
}

}  // namespace socnav::sim

namespace socnav::sim {

void apply_facts(EpisodeLog& log, const EpisodeFacts& facts) {
  log.decisions = facts.decisions;
  if (facts.events) {
    log.events = *facts.events;
    log.outcome = facts.outcome;
  } else {
    derive_events(log, facts.info);
  }
}

void derive_events(EpisodeLog& log, const eval::EpisodeInfo& info) {
  std::vector<bool> touching;
  bool on_wall = false, goal = false;
  std::optional<Outcome> first;
  for (const auto& step : log.steps) {
    Vec2 x(step.robot.pose.x, step.robot.pose.y);
    Vec2 u = step.robot.v * Vec2(std::cos(step.robot.pose.theta), std::sin(step.robot.pose.theta));
    touching.resize(step.people.size(), false);
    for (size_t k = 0; k < step.people.size(); ++k) {
      const PersonState& p = step.people[k];
      double r = k < log.attributes.size() ? log.attributes[k].radius : PersonAttributes{}.radius;
      bool now = p.active && (p.position - x).norm() < info.robot_radius + r;
      if (now && !touching[k]) {
        bool robot_fault = eval::robot_at_fault(x, u, p.position, p.velocity);
        log.events.push_back(
            {step.t, EventKind::kCollisionPerson, static_cast<int>(k), robot_fault});
        if (!first) first = Outcome::kCollision;
      }
      touching[k] = now;
    }
    bool wall = info.map && distance_to_map(x, *info.map) < info.robot_radius;
    if (wall && !on_wall) {
      log.events.push_back({step.t, EventKind::kCollisionWall, -1, true});
      if (!first) first = Outcome::kCollision;
    }
    on_wall = wall;
    if (!goal && (x - info.goal).norm() < info.goal_radius) {
      goal = true;
      log.events.push_back({step.t, EventKind::kGoalReached, -1, false});
      if (!first) first = Outcome::kSuccess;
    }
  }
  log.outcome = first.value_or(Outcome::kTimeout);
}

}  // namespace socnav::sim
