#include "agents/planning/ompl_planner.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <thread>

#include <time.h>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/StateCostIntegralObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>

#include "agents/planning/path_smoothing.h"
#include "agents/planning/route.h"
#include "agents/planning/social_cost.h"
#include "agents/planning/time_parameterize.h"
#include "common/rng.h"

namespace socnav::agents {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

// OMPL writes Info lines to stdout (which would corrupt JSON output) and warnings to stderr;
// every outcome we care about comes back as a PlanStatus, so it stays silent. Its process-wide
// seed is fixed too, for the few OMPL-internal generators we cannot reach (nearest-neighbour
// tree layout), which never change a plan.
void init_ompl_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(1);
  });
}

// What the validity checker and the objective see: walls, and people at the time the robot
// could reach a point (distance from the start / speed, capped at the horizon).
struct SocialGeometry {
  struct Person {
    sim::Vec2 position, velocity;
    double hard = 0;              // m, centre distance the robot must keep
    PersonalSpace space{sim::Vec2(0, 0)};
  };
  const RouteField* route = nullptr;
  sim::Vec2 start{0, 0};
  double speed = 0.6;     // m/s
  double max_time = 3.0;  // s
  double wall_clear = 0.35;
  std::vector<Person> people;

  double time_at(const sim::Vec2& q) const { return std::min(max_time, (q - start).norm() / speed); }
  bool free(const sim::Vec2& q) const {
    if (route->wall_distance(q) < wall_clear) return false;
    double t = time_at(q);
    for (const auto& p : people)
      if ((q - (p.position + t * p.velocity)).squaredNorm() < p.hard * p.hard) return false;
    return true;
  }
  double social(const sim::Vec2& q) const {
    double t = time_at(q), sum = 0;
    for (const auto& p : people)
      sum += p.space.cost(q - (p.position + t * p.velocity));
    return sum;
  }
};

sim::Vec2 xy(const ob::State* s) {
  const auto* st = s->as<ob::RealVectorStateSpace::StateType>();
  return {st->values[0], st->values[1]};
}

void set_xy(ob::State* s, double x, double y) {
  auto* st = s->as<ob::RealVectorStateSpace::StateType>();
  st->values[0] = x;
  st->values[1] = y;
}

class ValidityChecker : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, std::shared_ptr<const SocialGeometry> geo)
      : ob::StateValidityChecker(si), geo_(std::move(geo)) {}
  bool isValid(const ob::State* s) const override {
    return si_->satisfiesBounds(s) && geo_->free(xy(s));
  }

 private:
  std::shared_ptr<const SocialGeometry> geo_;
};

// Path length plus the proxemic integral: cost rate 1 + weight * sum of Gaussians (trapezoid
// rule per motion), plus, for motions leaving the start, a turn cost for leaving at an angle to
// the robot's heading (a moving unicycle cannot turn on the spot). The Euclidean distance is an
// admissible heuristic since the rate is >= 1.
class SocialObjective : public ob::StateCostIntegralObjective {
 public:
  SocialObjective(const ob::SpaceInformationPtr& si, std::shared_ptr<const SocialGeometry> geo,
                  double weight, double start_heading, double turn_weight)
      : ob::StateCostIntegralObjective(si, false), geo_(std::move(geo)), weight_(weight),
        start_heading_(start_heading), turn_weight_(turn_weight) {
    setCostToGoHeuristic(&ob::goalRegionCostToGo);
  }
  ob::Cost stateCost(const ob::State* s) const override {
    return ob::Cost(1.0 + weight_ * geo_->social(xy(s)));
  }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    double c = ob::StateCostIntegralObjective::motionCost(s1, s2).value();
    sim::Vec2 a = xy(s1), b = xy(s2);
    if ((a - geo_->start).squaredNorm() < 1e-18 && (b - a).squaredNorm() > 1e-12) {
      double turn = sim::wrap_angle(std::atan2(b.y() - a.y(), b.x() - a.x()) - start_heading_);
      c += turn_weight_ * std::abs(turn);
    }
    return ob::Cost(c);
  }
  ob::Cost motionCostHeuristic(const ob::State* s1, const ob::State* s2) const override {
    return ob::Cost(si_->distance(s1, s2));
  }

 private:
  std::shared_ptr<const SocialGeometry> geo_;
  double weight_, start_heading_, turn_weight_;
};

// The sub-goal disc: within `tolerance` of the sub-goal; its one goal sample is the sub-goal
// itself (RRT*'s goal bias, BIT*'s and PRM*'s goal states).
class SubgoalRegion : public ob::GoalSampleableRegion {
 public:
  SubgoalRegion(const ob::SpaceInformationPtr& si, sim::Vec2 goal, double tol)
      : ob::GoalSampleableRegion(si), goal_(goal) {
    setThreshold(tol);
  }
  double distanceGoal(const ob::State* s) const override { return (xy(s) - goal_).norm(); }
  void sampleGoal(ob::State* s) const override { set_xy(s, goal_.x(), goal_.y()); }
  unsigned int maxSampleCount() const override { return 1; }
  const sim::Vec2& centre() const { return goal_; }

 private:
  sim::Vec2 goal_;
};

// Uniform sampling from socnav's own seeded generator (OMPL's default samplers draw their seeds
// from a process-wide sequence, which depends on thread scheduling).
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::shared_ptr<Rng> rng)
      : ob::StateSampler(space), seeded_(std::move(rng)) {}
  void sampleUniform(ob::State* s) override {
    const auto& b = bounds();
    set(s, seeded_->uniform(b.low[0], b.high[0]), seeded_->uniform(b.low[1], b.high[1]));
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double d) override {
    sim::Vec2 n = xy(near);
    set(s, n.x() + seeded_->uniform(-d, d), n.y() + seeded_->uniform(-d, d));
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double sd) override {
    sim::Vec2 m = xy(mean);
    set(s, seeded_->normal(m.x(), sd), seeded_->normal(m.y(), sd));
  }

 private:
  const ob::RealVectorBounds& bounds() const {
    return space_->as<ob::RealVectorStateSpace>()->getBounds();
  }
  void set(ob::State* s, double x, double y) {
    const auto& b = bounds();
    set_xy(s, std::clamp(x, b.low[0], b.high[0]), std::clamp(y, b.low[1], b.high[1]));
  }
  std::shared_ptr<Rng> seeded_;
};

class SeededRRTstar : public og::RRTstar {
 public:
  SeededRRTstar(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRTstar(si) {
    rng_.setLocalSeed(seed);
  }
};

class OmplPlanner : public Planner {
 public:
  explicit OmplPlanner(OmplPlannerConfig c) : config_(std::move(c)) { init_ompl_once(); }
  std::string name() const override {
    return config_.algorithm == "rrtstar" ? "ompl" : "ompl-" + config_.algorithm;
  }
  Plan plan(const PlanRequest& r) override;

 private:
  const RouteField& route_for(const PlanRequest& r);
  Plan plan_drive(const PlanRequest& r, const ManeuverGoal& g, const RouteField& route,
                  Clock::time_point deadline);
  using Failure = std::pair<PlanStatus, std::string>;
  std::optional<Failure> search(const ob::SpaceInformationPtr& si,
                                const ob::ProblemDefinitionPtr& pdef,
                                const ob::OptimizationObjectivePtr& objective,
                                Clock::time_point deadline, double budget_ms, std::uint64_t seed,
                                std::vector<sim::Vec2>& points, bool& exact, Plan& out) const;

  OmplPlannerConfig config_;
  std::unique_ptr<RouteField> route_;
  const sim::StaticMap* route_map_ = nullptr;
  sim::Vec2 route_goal_{0, 0};
  double route_clearance_ = -1;
};

const sim::StaticMap& empty_map() {
  static const sim::StaticMap kEmpty;
  return kEmpty;
}

const RouteField& OmplPlanner::route_for(const PlanRequest& r) {
  const sim::StaticMap* map = r.map ? r.map : &empty_map();
  double clearance = r.robot.radius + config_.wall_margin;
  if (!route_ || map != route_map_ || r.goal != route_goal_ || clearance != route_clearance_) {
    route_ = std::make_unique<RouteField>(*map, r.goal, clearance,
                                          std::vector<sim::Vec2>{r.robot.pose.position()});
    route_map_ = map;
    route_goal_ = r.goal;
    route_clearance_ = clearance;
  }
  return *route_;
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double since_ms(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// First trajectory point that comes within `margin` of a person's disc under the
// constant-velocity prediction; -1 when none.
int first_contact(const Trajectory& traj, const PlanRequest& r, double margin) {
  for (size_t i = 0; i < traj.points.size(); ++i) {
    const auto& p = traj.points[i];
    double dt = p.t - r.t;
    for (const auto& person : r.people) {
      double keep = r.robot.radius + person.radius + margin;
      if ((p.pose.position() - person.at(dt)).squaredNorm() < keep * keep)
        return static_cast<int>(i);
    }
  }
  return -1;
}

Plan OmplPlanner::plan(const PlanRequest& r) {
  auto start = Clock::now();
  const RouteField& route = route_for(r);
  // The budget counts from here: the route is per-episode map preprocessing, cached.
  auto deadline = Clock::now() + std::chrono::microseconds(static_cast<long>(r.budget_ms * 1000));
  ManeuverGoal g = shape_maneuver(r, &route, config_.maneuver);
  Plan out;
  out.note = g.note;
  switch (g.kind) {
    case ManeuverGoal::Kind::kHold:
      out.trajectory = hold_trajectory(r);
      out.status = PlanStatus::kHold;
      break;
    case ManeuverGoal::Kind::kRotate:
      out.trajectory = rotate_in_place(r.robot.pose, g.heading, r.limits, r.t, r.horizon);
      out.status = PlanStatus::kApproximate;
      break;
    case ManeuverGoal::Kind::kReverse: {
      std::vector<sim::Pose2> poses;
      sim::Vec2 a = r.robot.pose.position();
      int n = std::max(1, static_cast<int>(std::ceil((g.subgoal - a).norm() / 0.05)));
      for (int i = 0; i <= n; ++i) {
        sim::Vec2 q = a + (g.subgoal - a) * (static_cast<double>(i) / n);
        poses.push_back({q.x(), q.y(), r.robot.pose.theta});
      }
      TimingOptions o;
      o.t0 = r.t;
      o.v_start = std::max(0.0, -r.robot.v);
      o.cruise = g.speed;
      o.reverse = true;
      o.min_duration = r.horizon;
      out.trajectory = time_parameterize(poses, r.limits, o);
      out.status = PlanStatus::kExact;
      break;
    }
    case ManeuverGoal::Kind::kDrive: {
      std::string note = out.note;
      out = plan_drive(r, g, route, deadline);
      if (!note.empty()) out.note = note + (out.note.empty() ? "" : "; " + out.note);
      break;
    }
  }
  out.planning_ms = since_ms(start);
  return out;
}

// Runs the configured OMPL algorithm on the problem; fills the path's points and whether it
// reaches the goal region, or returns why it failed.
std::optional<OmplPlanner::Failure> OmplPlanner::search(
    const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
    const ob::OptimizationObjectivePtr& objective, Clock::time_point deadline, double budget_ms,
    std::uint64_t seed, std::vector<sim::Vec2>& points, bool& exact, Plan& out) const {
  const sim::Vec2 goal = pdef->getGoal()->as<SubgoalRegion>()->centre();
  auto seed32 = static_cast<std::uint32_t>(derive_seed(seed, "ompl-planner") & 0xffffffffu);
  ob::PlannerPtr planner;
  if (config_.algorithm == "rrtstar") {
    auto p = std::make_shared<SeededRRTstar>(si, seed32);
    p->setRange(config_.range);
    p->setGoalBias(config_.goal_bias);
    planner = p;
  } else if (config_.algorithm == "bitstar") {
    planner = std::make_shared<og::BITstar>(si);
  } else if (config_.algorithm == "prmstar") {
    planner = std::make_shared<og::PRMstar>(si);
  } else {
    return Failure{PlanStatus::kFailedStop, "unknown OMPL algorithm '" + config_.algorithm + "'"};
  }

  std::atomic<int> iterations{0};
  std::atomic<bool> timed_out{false};
  const int max_iterations = config_.max_iterations;
  const double cpu_deadline = thread_cpu_ms() + budget_ms;
  const bool anytime = config_.anytime;
  const auto caller = std::this_thread::get_id();
  ob::PlannerTerminationCondition ptc([&] {
    if (iterations.fetch_add(1) + 1 >= max_iterations) return true;
    // (PRM* also checks from its helper thread, whose CPU clock is not the caller's.)
    bool late = anytime ? std::this_thread::get_id() == caller && thread_cpu_ms() >= cpu_deadline
                        : Clock::now() >= deadline;
    if (late) timed_out = true;
    return timed_out.load();
  });
  ob::PlannerStatus status;
  try {
    planner->setProblemDefinition(pdef);
    planner->setup();
    status = planner->solve(ptc);
  } catch (const ompl::Exception& e) {
    return Failure{PlanStatus::kFailedStop, std::string("ompl: ") + e.what()};
  }
  if (timed_out && !config_.anytime) return Failure{PlanStatus::kTimeoutStop, "planning budget spent"};
  out.iterations = iterations;
  exact = status == ob::PlannerStatus::EXACT_SOLUTION || pdef->hasExactSolution();
  if (!exact && status != ob::PlannerStatus::APPROXIMATE_SOLUTION && !pdef->hasSolution())
    return Failure{PlanStatus::kFailedStop, std::string("no path: ") + status.asString()};

  og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
  for (size_t i = 0; i < path.getStateCount(); ++i) points.push_back(xy(path.getState(i)));
  double end_gap = (points.back() - goal).norm();
  if (!exact && end_gap > (xy(pdef->getStartState(0)) - goal).norm() - 0.2)
    return Failure{PlanStatus::kFailedStop, "no progress toward the sub-goal"};
  out.cost = path.cost(objective).value();
  return std::nullopt;
}

Plan OmplPlanner::plan_drive(const PlanRequest& r, const ManeuverGoal& g, const RouteField& route,
                             Clock::time_point deadline) {
  Plan out;
  const sim::Vec2 start = r.robot.pose.position();
  auto fail = [&](PlanStatus status, const std::string& why) {
    Plan f;
    f.trajectory = hold_trajectory(r);
    f.status = status;
    f.note = why;
    return f;
  };
  if ((g.subgoal - start).norm() <= g.tolerance) return fail(PlanStatus::kHold, "at the sub-goal");

  // Geometry, with the start exempt: inflations shrink to what the robot already keeps.
  auto geo = std::make_shared<SocialGeometry>();
  geo->route = &route;
  geo->start = start;
  geo->speed = std::max(0.1, g.speed);
  geo->max_time = std::max(r.horizon, 1.0);
  geo->wall_clear = std::min(r.robot.radius + config_.wall_margin, route.wall_distance(start) - 0.01);
  double reach = (g.subgoal - start).norm() + config_.window_margin;
  for (const auto& p : r.people) {
    // Only people whose predicted track comes near the planning window matter.
    sim::Segment track{p.position, p.at(geo->max_time)};
    if (sim::distance_to_segment(start, track) > reach + 3.0) continue;
    SocialGeometry::Person q;
    q.position = p.position;
    q.velocity = p.velocity;
    double now = (start - p.position).norm();
    double margin = p.velocity.norm() < config_.standing_speed ? config_.standing_margin
                                                               : config_.personal_margin;
    q.hard = std::min(r.robot.radius + p.radius + margin, now - 0.02);
    sim::Vec2 to_robot = start - p.position;
    q.space = PersonalSpace(p.velocity, std::atan2(to_robot.y(), to_robot.x()));  // standing: face us
    geo->people.push_back(q);
  }

  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, std::min(start.x(), g.subgoal.x()) - config_.window_margin);
  bounds.setHigh(0, std::max(start.x(), g.subgoal.x()) + config_.window_margin);
  bounds.setLow(1, std::min(start.y(), g.subgoal.y()) - config_.window_margin);
  bounds.setHigh(1, std::max(start.y(), g.subgoal.y()) + config_.window_margin);
  space->setBounds(bounds);
  auto rng = std::make_shared<Rng>(derive_seed(r.seed, "ompl-sampler"));
  space->setStateSamplerAllocator(
      [rng](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, rng); });

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<ValidityChecker>(si, geo));
  si->setStateValidityCheckingResolution(config_.resolution / space->getMaximumExtent());
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> s0(space);
  s0[0] = start.x();
  s0[1] = start.y();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->addStartState(s0);
  pdef->setGoal(std::make_shared<SubgoalRegion>(si, g.subgoal, g.tolerance));
  // Leaving at an angle costs more the faster the robot already drives.
  double turn_weight = config_.start_turn_weight * (0.2 + std::max(0.0, r.robot.v));
  auto objective = std::make_shared<SocialObjective>(si, geo, config_.proxemic_weight,
                                                     r.robot.pose.theta, turn_weight);
  pdef->setOptimizationObjective(objective);

  // The direct segment, when it is valid and touches no personal space, is the optimum of the
  // objective (shortest, cost rate exactly 1) up to the start-turn term: skip the search.
  std::vector<sim::Vec2> points;
  bool direct = false;
  double leave = std::atan2(g.subgoal.y() - start.y(), g.subgoal.x() - start.x());
  if (std::abs(sim::wrap_angle(leave - r.robot.pose.theta)) < 0.5) {
    ob::ScopedState<ob::RealVectorStateSpace> sg(space);
    sg[0] = g.subgoal.x();
    sg[1] = g.subgoal.y();
    if (si->checkMotion(s0.get(), sg.get())) {
      double social = 0;
      const int n = std::max(2, static_cast<int>(std::ceil((g.subgoal - start).norm() / 0.1)));
      for (int i = 0; i <= n; ++i) social += geo->social(start + (g.subgoal - start) * (double(i) / n));
      direct = social < 1e-6;
    }
  }
  bool exact = true;
  if (direct) {
    points = {start, g.subgoal};
    out.cost = (g.subgoal - start).norm();
    out.note = "direct";
  } else if (auto failed = search(si, pdef, objective, deadline, r.budget_ms, r.seed, points, exact, out)) {
    return fail(failed->first, failed->second);
  }

  // Smooth for the unicycle: shortcuts (valid and no costlier), then corners rounded with the
  // turning radius the cruise speed allows within the yaw-rate budget.
  auto segment_ok = [&](const sim::Vec2& a, const sim::Vec2& b) {
    ob::ScopedState<ob::RealVectorStateSpace> sa(space), sb(space);
    sa[0] = a.x();
    sa[1] = a.y();
    sb[0] = b.x();
    sb[1] = b.y();
    return si->checkMotion(sa.get(), sb.get());
  };
  auto segment_cost = [&](const sim::Vec2& a, const sim::Vec2& b) {
    ob::ScopedState<ob::RealVectorStateSpace> sa(space), sb(space);
    sa[0] = a.x();
    sa[1] = a.y();
    sb[0] = b.x();
    sb[1] = b.y();
    return objective->motionCost(sa.get(), sb.get()).value();
  };
  points = shortcut_path(points, segment_ok, segment_cost);
  double rho = std::max(config_.min_turning_radius,
                        geo->speed / (config_.yaw_fraction * r.limits.max_angular_speed));
  std::vector<sim::Pose2> poses = fillet_path(
      points, rho, 0.05, [&](const sim::Vec2& q) { return geo->free(q); }, r.robot.pose.theta);

  TimingOptions o;
  o.t0 = r.t;
  o.v_start = std::max(0.0, r.robot.v);
  o.cruise = g.speed;
  o.min_duration = r.horizon;
  o.yaw_fraction = std::min(0.9, config_.yaw_fraction + 0.1);
  out.trajectory = time_parameterize(poses, r.limits, o);
  out.status = exact ? PlanStatus::kExact : PlanStatus::kApproximate;

  // With its real timing the path may still meet a prediction (the planner assumed the robot
  // reaches each point at full speed): stop 0.3 m short of the first contact.
  for (int pass = 0; pass < 3; ++pass) {
    int hit = first_contact(out.trajectory, r, config_.contact_margin);
    if (hit < 0) break;
    std::vector<double> s(poses.size(), 0.0);
    for (size_t i = 1; i < poses.size(); ++i)
      s[i] = s[i - 1] + std::hypot(poses[i].x - poses[i - 1].x, poses[i].y - poses[i - 1].y);
    sim::Vec2 hp = out.trajectory.points[hit].pose.position();
    size_t k = 0;
    for (size_t i = 1; i < poses.size(); ++i)
      if ((poses[i].position() - hp).squaredNorm() < (poses[k].position() - hp).squaredNorm()) k = i;
    double keep = s[k] - 0.3;
    if (keep < 0.05) return fail(PlanStatus::kFailedStop, "predicted contact ahead");
    size_t last = k;
    while (last > 1 && s[last] > keep) --last;
    poses.resize(last + 1);
    out.trajectory = time_parameterize(poses, r.limits, o);
    out.status = PlanStatus::kApproximate;
    out.note = "cut short of a predicted contact";
  }
  if (first_contact(out.trajectory, r, config_.contact_margin) >= 0)
    return fail(PlanStatus::kFailedStop, "predicted contact ahead");
  return out;
}

}  // namespace

std::unique_ptr<Planner> make_ompl_planner(const OmplPlannerConfig& config) {
  return std::make_unique<OmplPlanner>(config);
}

}  // namespace socnav::agents
