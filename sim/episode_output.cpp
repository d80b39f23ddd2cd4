#include "sim/episode_output.h"

#include <box2d/b2_common.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace socnav::sim {
namespace {

// The shortest text that reads back as the same double (std::to_chars), so an outside evaluator
// recomputes every metric from the file exactly; negative zero is written as 0.
void append_number(std::string& out, double v) {
  char buf[32];
  if (v == 0) v = 0;  // -0.0 -> 0.0
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ec == std::errc() ? end : buf);
}

}  // namespace

std::string socnav_version() { return "0.1.0"; }

eval::EpisodeInfo episode_info(const scenarios::Scenario& s) {
  eval::EpisodeInfo info;
  info.start = s.robot.start.position();
  info.start_heading = s.robot.start.theta;
  info.goal = s.robot.goal;
  info.max_speed = s.robot.max_speed;
  info.goal_radius = s.robot.goal_radius;
  info.robot_radius = s.robot.radius;
  info.time_limit = s.time_limit;
  info.map = &s.map;
  return info;
}

nlohmann::json metrics_json(const eval::MetricValues& metrics) {
  nlohmann::json m = nlohmann::json::object();
  for (const auto& [name, value] : metrics) {
    if (std::isfinite(value)) m[name] = value;
    else m[name] = nullptr;
  }
  return m;
}

nlohmann::json episode_summary(const scenarios::Scenario& scenario, const RunOptions& options,
                               const EpisodeResult& result, const eval::MetricValues& metrics) {
  nlohmann::json j;
  j["scenario"] = {{"name", scenario.name}, {"file", scenario.source_file}};
  j["seed"] = options.seed;
  j["policy"] = result.policy;
  j["planner"] = options.planner;
  j["outcome"] = to_string(result.log.outcome);
  j["metrics"] = metrics_json(metrics);
  j["steps"] = result.log.steps.size();
  j["physics_dt"] = scenario.physics_dt;
  j["time_limit"] = scenario.time_limit;
  // A measured latency (the decision's own wall time) makes the episode machine-dependent.
  j["deterministic"] = scenario.policy.latency.kind != scenarios::LatencySpec::Kind::kMeasured;
  // What an outside evaluator needs besides trajectory.csv (docs/metrics.md, "Trajectories").
  const auto& r = scenario.robot;
  j["robot"] = {{"radius", r.radius},
                {"start", {r.start.x, r.start.y, r.start.theta}},
                {"goal", {r.goal.x(), r.goal.y()}},
                {"goal_radius", r.goal_radius},
                {"max_speed", r.max_speed}};
  // Which perception the policies and the planner had (the metrics always use the true state).
  const auto& pc = r.perception;
  j["perception"] = pc.privileged ? nlohmann::json("privileged")
                                  : nlohmann::json{{"field_of_view", pc.field_of_view},
                                                   {"range", pc.range},
                                                   {"occlusion", pc.occlusion},
                                                   {"miss_rate", pc.miss_rate},
                                                   {"position_noise", pc.position_noise},
                                                   {"velocity_noise", pc.velocity_noise},
                                                   {"id_switch_rate", pc.id_switch_rate}};
  nlohmann::json walls = nlohmann::json::array();
  for (const auto& seg : scenario.map.collision_segments())
    walls.push_back({seg.a.x(), seg.a.y(), seg.b.x(), seg.b.y()});
  j["walls"] = walls;
  nlohmann::json people = nlohmann::json::array();  // p<k> of trajectory.csv
  for (const auto& a : result.log.attributes)
    people.push_back({{"radius", a.radius}, {"reaction", a.reaction}});
  j["people"] = people;
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : result.log.events) {
    nlohmann::json ev = {{"t", e.t}, {"kind", to_string(e.kind)}};
    if (e.other >= 0) ev["person"] = e.other;
    if (e.kind == EventKind::kCollisionPerson || e.kind == EventKind::kCollisionWall) {
      ev["robot_at_fault"] = e.robot_at_fault;
    }
    events.push_back(ev);
  }
  j["events"] = events;
  nlohmann::json decisions = nlohmann::json::array();
  for (const auto& d : result.log.decisions) {
    nlohmann::json rec = {{"t", d.t},           {"age", d.age},       {"text", d.text},
                          {"action", d.action}, {"status", d.status}, {"plan_status", d.plan_status}};
    if (d.direct) rec["velocity"] = {d.v, d.w};
    decisions.push_back(rec);
  }
  j["decisions"] = decisions;
  return j;
}

nlohmann::json with_timings(nlohmann::json j, const EpisodeResult& result) {
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [stage, ms] : result.profile.total_ms) {
    stages[stage] = {{"total_ms", ms}, {"calls", result.profile.calls.at(stage)}};
  }
  // Per decision: what the policy measured (model: image/prefill/decode ms and token counts)
  // and the planner's ms, in the order of j["decisions"].
  nlohmann::json decisions = nlohmann::json::array();
  for (const auto& d : result.log.decisions) {
    nlohmann::json one = {{"t", d.t}};
    for (const auto& [name, value] : d.timings_ms) one[name] = value;
    decisions.push_back(one);
  }
  j["timings"] = {{"wall_ms", result.wall_ms}, {"stages", stages}, {"decisions", decisions}};
  j["versions"] = {{"socnav", socnav_version()},
                   {"box2d", std::to_string(b2_version.major) + "." +
                                 std::to_string(b2_version.minor) + "." +
                                 std::to_string(b2_version.revision)}};
  return j;
}

std::string trajectory_csv(const EpisodeLog& log) {
  std::string out = "t,robot_x,robot_y,robot_theta,robot_v,robot_w";
  size_t n = log.steps.empty() ? 0 : log.steps.front().people.size();
  for (size_t k = 0; k < n; ++k) {
    std::string p = "p" + std::to_string(k);
    for (const char* column : kPersonColumns) out += "," + p + "_" + column;
  }
  out += "\n";
  for (const auto& s : log.steps) {
    append_number(out, s.t);
    for (double v : {s.robot.pose.x, s.robot.pose.y, s.robot.pose.theta, s.robot.v, s.robot.w}) {
      out += ",";
      append_number(out, v);
    }
    for (size_t k = 0; k < s.people.size(); ++k) {
      const auto& p = s.people[k];
      double radius = k < log.attributes.size() ? log.attributes[k].radius : 0;
      for (double v : {p.position.x(), p.position.y(), p.velocity.x(), p.velocity.y(), p.heading,
                       radius, static_cast<double>(p.group), p.active ? 1.0 : 0.0}) {
        out += ",";
        append_number(out, v);
      }
    }
    out += "\n";
  }
  return out;
}

void write_file_atomic(const std::string& path, const std::string& text) {
  std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    if (!out.flush()) throw std::runtime_error("write failed: " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace socnav::sim
