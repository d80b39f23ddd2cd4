#include "sim/episode.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agents/planning/safety.h"
#include "scenarios/suite.h"

namespace socnav::sim {
namespace {

using Clock = std::chrono::steady_clock;

agents::RobotLimits limits_from(const scenarios::RobotSpec& r) {
  return {r.max_speed, r.max_angular_speed, r.max_acceleration, r.max_angular_acceleration};
}

}  // namespace

template <class F>
void Episode::timed(const char* stage, F&& f) {
  auto start = Clock::now();
  f();
  profile_.total_ms[stage] +=
      std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  profile_.calls[stage] += 1;
}

Episode::Episode(const scenarios::Scenario& scenario, const RunOptions& options)
    : scenario_(scenario), options_(options) {
  policy_name_ = options.policy.empty() ? scenario.policy.name : options.policy;
  // Capped like a scenario's time_limit, so no caller (CLI, sweep, library, Python) can ask for an
  // episode that never ends.
  time_limit_ = std::min(options.max_time > 0 ? options.max_time : scenario.time_limit,
                         scenarios::kMaxEpisodeTime);
  limits_ = limits_from(scenario.robot);
  if (scenario.robot.safety.evade) walls_ = scenario.map.collision_segments();
  log_.safety_layer = scenario.robot.safety.evade;
  log_.dt = scenario.physics_dt;

  robot_.pose = scenario.robot.start;
  robot_.radius = scenario.robot.radius;
  world_ = std::make_unique<World>(scenario.map, robot_.pose.position(), robot_.radius);
  crowd_ = std::make_unique<agents::Crowd>(scenario, options.seed);
  people_ = crowd_->initial_people();
  for (const auto& p : people_) {
    int index = world_->add_person(p.position, crowd_->attributes()[p.id].radius);
    world_->set_person_active(index, p.active);
  }
  log_.attributes = crowd_->attributes();

  agents::PolicyOptions policy_options;
  policy_options.model = options.model;
  policy_options.seed = options.seed;
  policy_ = options.make_policy
                ? options.make_policy()
                : agents::make_policy(policy_name_, scenario.policy, scenario, policy_options);
  planner_ = agents::make_planner(options.planner);
  if (!scenario.robot.perception.privileged)
    perception_ = std::make_unique<agents::PeopleDetector>(scenario.robot.perception, options.seed);
  if (policy_->needs_image() && !options.render_frame) {
    throw std::runtime_error("policy '" + policy_name_ + "' needs camera frames but no renderer "
                             "is available");
  }
}

Episode::~Episode() = default;

Snapshot Episode::snapshot() const {
  Snapshot s;
  s.t = t_;
  s.robot = robot_;
  s.people = people_;
  s.attributes = crowd_->attributes();
  return s;
}

const Snapshot& Episode::perceived(const Snapshot& truth) {
  // Cached per step: the policy and a plan made at the same step see the same detections.
  if (perceived_step_ != step_index_) {
    timed("perception", [&] { perceived_ = perception_->perceive(truth, scenario_, step_index_); });
    perceived_step_ = step_index_;
  }
  return perceived_;
}

bool Episode::decision_due() const { return !done() && step_index_ >= next_decision_step_; }

const Image& Episode::sense() {
  // A decision still pending past this step drops this one: no frame needed.
  if (pending_ && step_index_ < pending_->step) return frame_;
  if (policy_->needs_image() || options_.on_decision) {
    if (options_.render_frame) timed("render", [&] { frame_ = options_.render_frame(snapshot(), scenario_); });
  }
  return frame_;
}

void Episode::decide() {
  long period_steps = std::max(1L, std::lround(scenario_.decision_period / scenario_.physics_dt));
  next_decision_step_ = step_index_ + period_steps;
  stage_pending_decision();  // one that reaches the robot now does not block this one
  DecisionRecord rec;
  rec.t = t_;
  if (pending_) {  // the previous decision has not reached the robot yet
    rec.status = kDroppedDecision;
    log_.decisions.push_back(std::move(rec));
    return;
  }
  Snapshot snap = snapshot();
  const Snapshot& seen = perception_ ? perceived(snap) : snap;
  agents::Observation obs{seen, scenario_, frame_.empty() ? nullptr : &frame_, &snap};
  agents::Decision decision;
  auto start = Clock::now();
  timed("policy", [&] { decision = policy_->decide(obs); });
  double policy_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  rec.text = decision.text;
  rec.action = agents::format_action(decision.action);
  rec.status = decision.status;
  rec.timings_ms = decision.timings_ms;
  log_.decisions.push_back(std::move(rec));
  size_t record = log_.decisions.size() - 1;
  const double latency = latency_of(decision, policy_ms);
  if (latency <= 0) {
    execute(std::move(decision), record, snap, frame_);
    return;
  }
  // The robot acts at the first physics step at or after t + latency.
  long delay = std::max(1L, static_cast<long>(std::ceil(latency / scenario_.physics_dt - 1e-9)));
  pending_ = Pending{std::move(decision), record, std::move(snap), frame_, step_index_ + delay};
}

double Episode::latency_of(const agents::Decision& d, double policy_ms) const {
  const scenarios::LatencySpec& l = scenario_.policy.latency;
  auto count = [&](const char* key) {
    auto it = d.timings_ms.find(key);
    return it == d.timings_ms.end() ? 0.0 : it->second;
  };
  switch (l.kind) {
    case scenarios::LatencySpec::Kind::kNone: return 0;
    case scenarios::LatencySpec::Kind::kFixed: return l.seconds;
    case scenarios::LatencySpec::Kind::kMeasured: return policy_ms / 1000;
    case scenarios::LatencySpec::Kind::kCostModel:
      return (policy_->needs_image() ? l.per_image : 0) +
             l.per_prompt_token * count("prompt_tokens") +
             l.per_generated_token * count("generated_tokens");
  }
  return 0;
}

// The people as the robot perceives them now, for the planner and the safety layer: the true
// state (read in place) unless robot.perception sets a detector. `describe` adds the words
// action targets are matched against.
std::vector<agents::PredictedPerson> Episode::predicted_people(bool describe) {
  const std::vector<PersonState>* people = &people_;
  const std::vector<PersonAttributes>* attributes = &crowd_->attributes();
  if (perception_) {
    const Snapshot& seen = perceived(snapshot());
    people = &seen.people;
    attributes = &seen.attributes;
  }
  std::vector<agents::PredictedPerson> out;
  for (size_t i = 0; i < people->size(); ++i) {
    const PersonState& person = (*people)[i];
    if (!person.active) continue;
    const PersonAttributes& at = (*attributes)[i];
    agents::PredictedPerson p;
    p.position = person.position;
    p.velocity = person.velocity;
    p.radius = at.radius;
    p.id = person.id;
    if (describe) {
      p.description = at.shirt_name + " shirt " + at.trousers_name + " trousers" +
                      (at.hat ? " hat" : "") + (at.bag ? " bag" : "");
    }
    out.push_back(std::move(p));
  }
  return out;
}

// robot.safety: evade. The true people are read every step; a detector's are those of the last
// decision, moved on at their perceived velocity (the detector runs at the decision rate).
agents::VelocityCommand Episode::safety_layer(const agents::VelocityCommand& wanted) {
  const scenarios::SafetySpec& spec = scenario_.robot.safety;
  if (!spec.evade) return wanted;
  std::vector<agents::PredictedPerson> people;
  if (perception_) {
    people = safety_people_;
    for (auto& p : people) p.position = p.at(t_ - safety_people_t_);
  } else {
    people = predicted_people(/*describe=*/false);
  }
  agents::SafetyConfig config;
  config.horizon = spec.horizon;
  config.margin = spec.margin;
  agents::SafetyScene scene;
  scene.robot = robot_;
  scene.limits = limits_;
  scene.people = &people;
  scene.walls = &walls_;
  if (!last_decision_.direct_velocity) scene.plan = &trajectory_;
  scene.t = t_;
  std::optional<agents::VelocityCommand> evade = agents::evasive_command(config, scene, wanted);
  if (!evade) return wanted;
  ++log_.safety_overrides;
  return *evade;
}

// Plans the decision from the state the robot is in now and hands it to the controller.
void Episode::execute(agents::Decision decision, size_t record, const Snapshot& snap,
                      const Image& frame) {
  last_decision_ = std::move(decision);
  DecisionRecord& rec = log_.decisions[record];
  rec.age = t_ - rec.t;
  if (perception_ && scenario_.robot.safety.evade) {
    safety_people_ = predicted_people(/*describe=*/false);
    safety_people_t_ = t_;
  }
  if (!last_decision_.direct_velocity) {
    agents::PlanRequest req;
    req.t = t_;
    req.robot = robot_;
    req.goal = scenario_.robot.goal;
    req.goal_radius = scenario_.robot.goal_radius;
    req.action = last_decision_.action;
    req.map = &scenario_.map;
    req.people = predicted_people(/*describe=*/true);
    req.limits = limits_;
    req.horizon = std::max(2.0 * scenario_.decision_period, 2.0);
    req.seed = derive_seed(options_.seed, "planner") + static_cast<std::uint64_t>(step_index_);
    req.budget_ms = options_.planner_budget_ms > 0 ? options_.planner_budget_ms : 1e9;
    agents::Plan plan;
    timed("plan", [&] { plan = planner_->plan(req); });
    trajectory_ = std::move(plan.trajectory);
    rec.plan_status = agents::to_string(plan.status);
    rec.timings_ms["plan"] = plan.planning_ms;
  } else {
    rec.plan_status = "direct";
    rec.direct = true;
    rec.v = last_decision_.v;
    rec.w = last_decision_.w;
  }
  if (options_.on_decision) options_.on_decision(snap, last_decision_, trajectory_, frame);
}

void Episode::stage_pending_decision() {
  if (!pending_ || step_index_ < pending_->step) return;
  Pending p = std::move(*pending_);
  pending_.reset();
  execute(std::move(p.decision), p.record, p.snap, p.frame);
}

void Episode::stage_crowd_and_control(agents::CrowdCommand& crowd_cmd,
                                      agents::VelocityCommand& robot_cmd) {
  const double dt = scenario_.physics_dt;
  timed("crowd", [&] { crowd_cmd = crowd_->step(snapshot(), dt); });
  timed("control", [&] {
    agents::VelocityCommand wanted =
        last_decision_.direct_velocity
            ? agents::VelocityCommand{last_decision_.v, last_decision_.w}
            : tracker_.command(robot_, trajectory_, t_ + dt);
    robot_cmd = agents::limit_command(safety_layer(wanted), robot_, limits_, dt);
  });
}

void Episode::stage_physics(const agents::CrowdCommand& crowd_cmd,
                            const agents::VelocityCommand& cmd) {
  const double dt = scenario_.physics_dt;
  timed("physics", [&] {
    // Drive along the mid-step heading so the straight Box2D motion matches the unicycle arc.
    double mid = robot_.pose.theta + 0.5 * cmd.w * dt;
    world_->set_robot_velocity(cmd.v * Vec2(std::cos(mid), std::sin(mid)));
    for (size_t i = 0; i < people_.size(); ++i) {
      world_->set_person_active(static_cast<int>(i), crowd_cmd.active[i]);
      if (crowd_cmd.teleport[i]) world_->teleport_person(static_cast<int>(i), *crowd_cmd.teleport[i]);
      world_->set_person_velocity(static_cast<int>(i), crowd_cmd.velocity[i]);
    }
    world_->step(dt);
  });
  robot_.pose.theta = wrap_angle(robot_.pose.theta + cmd.w * dt);
  Vec2 rp = world_->robot_position();
  robot_.pose.x = rp.x();
  robot_.pose.y = rp.y();
  robot_.v = cmd.v;
  robot_.w = cmd.w;
  for (size_t i = 0; i < people_.size(); ++i) {
    PersonState& p = people_[i];
    p.active = crowd_cmd.active[i];
    Vec2 before = p.position;
    if (crowd_cmd.teleport[i]) {
      p.position = *crowd_cmd.teleport[i];
      p.velocity = crowd_cmd.velocity[i];
      world_->teleport_person(static_cast<int>(i), p.position);
    } else {
      p.position = world_->person_position(static_cast<int>(i));
      p.velocity = world_->person_velocity(static_cast<int>(i));
    }
    double speed = p.velocity.norm();
    if (speed > 0.05) p.heading = std::atan2(p.velocity.y(), p.velocity.x());
    if (crowd_cmd.heading[i]) p.heading = *crowd_cmd.heading[i];  // standing, talking, looking
    constexpr double kStride = 0.7;  // m per half gait cycle
    p.gait_phase = std::fmod(p.gait_phase + (p.position - before).norm() / kStride * M_PI,
                             2.0 * M_PI);
  }
  ++step_index_;
  t_ = static_cast<double>(step_index_) * dt;  // no accumulated rounding in logged times
}

void Episode::stage_record() {
  timed("record", [&] {
    StepRecord rec;
    rec.t = t_;
    rec.robot = robot_;
    rec.people = people_;
    rec.recorded = crowd_->recorded();  // replayed people's recordings (drift metric)
    log_.steps.push_back(std::move(rec));
    for (const auto& c : world_->take_contacts()) {
      Event e;
      e.t = t_;
      if (c.kind == WorldContact::Kind::kRobotWall) {
        e.kind = EventKind::kCollisionWall;
        e.robot_at_fault = true;
      } else {
        e.kind = EventKind::kCollisionPerson;
        e.other = c.person;
        // Fault: who was moving into whom (HuNavSim's robot-on-person vs person-on-robot).
        const PersonState& p = people_[c.person];
        Vec2 to_person = p.position - robot_.pose.position();
        if (to_person.norm() > 1e-9) to_person.normalize();
        Vec2 robot_vel = robot_.v * Vec2(std::cos(robot_.pose.theta), std::sin(robot_.pose.theta));
        // A robot that is not closing in (e.g. standing still) is never at fault.
        double robot_closing = robot_vel.dot(to_person);
        e.robot_at_fault = robot_closing > 1e-3 && robot_closing >= -p.velocity.dot(to_person);
      }
      log_.events.push_back(e);
    }
  });
}

void Episode::stage_terminate() {
  bool collided = false;
  for (const auto& e : log_.events) {
    if (e.t == t_ && (e.kind == EventKind::kCollisionPerson || e.kind == EventKind::kCollisionWall))
      collided = true;
  }
  if ((robot_.pose.position() - scenario_.robot.goal).norm() <= scenario_.robot.goal_radius) {
    log_.events.push_back({t_, EventKind::kGoalReached, -1, false});
    log_.outcome = Outcome::kSuccess;
  } else if (collided && scenario_.stop_on_collision) {
    log_.outcome = Outcome::kCollision;
  } else if (t_ >= time_limit_ - 1e-9) {
    log_.events.push_back({t_, EventKind::kTimeout, -1, false});
    bool any_collision = false;
    for (const auto& e : log_.events)
      any_collision = any_collision || e.kind == EventKind::kCollisionPerson ||
                      e.kind == EventKind::kCollisionWall;
    log_.outcome = any_collision ? Outcome::kCollision : Outcome::kTimeout;
  }
}

void Episode::act() {
  if (done()) return;
  stage_pending_decision();
  agents::CrowdCommand crowd_cmd;
  agents::VelocityCommand robot_cmd;
  stage_crowd_and_control(crowd_cmd, robot_cmd);
  stage_physics(crowd_cmd, robot_cmd);
  stage_record();
  stage_terminate();
}

void Episode::step() {
  if (done()) return;
  if (decision_due()) {
    sense();
    decide();
  }
  act();
}

EpisodeResult run_episode(const scenarios::Scenario& scenario, const RunOptions& options) {
  auto start = Clock::now();
  Episode episode(scenario, options);
  while (!episode.done()) episode.step();
  EpisodeResult r;
  r.log = episode.log();
  r.profile = episode.profile();
  r.policy = episode.policy_name();
  r.wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return r;
}

}  // namespace socnav::sim
