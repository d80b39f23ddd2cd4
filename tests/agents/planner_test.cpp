// Planning: the OMPL planner avoids walls and people (at the times it meets them), respects its
// budget (a timeout is a safe stop), shapes every maneuver (turn left goes left, ...), is
// deterministic across planner instances and threads; the route field and maneuver shaping.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "agents/planning/bench_scene.h"
#include "agents/planning/maneuver.h"
#include "agents/planning/ompl_planner.h"
#include "agents/planning/route.h"
#include "agents/planning/social_cost.h"

namespace socnav::agents {
namespace {

sim::Wall wall(double x0, double y0, double x1, double y1) {
  sim::Wall w;
  w.segment = {{x0, y0}, {x1, y1}};
  return w;
}

// A 3 m wide, 14 m long corridor along x (like scenarios/canonical/frontal_approach.yaml).
sim::StaticMap corridor() {
  sim::StaticMap m;
  m.walls = {wall(0, -1.5, 14, -1.5), wall(0, 1.5, 14, 1.5), wall(0, -1.5, 0, 1.5),
             wall(14, -1.5, 14, 1.5)};
  return m;
}

// A map from wall polylines, as a scenario file writes them.
sim::StaticMap polylines(const std::vector<std::vector<sim::Vec2>>& lines) {
  sim::StaticMap m;
  for (const auto& line : lines)
    for (size_t i = 1; i < line.size(); ++i)
      m.walls.push_back(wall(line[i - 1].x(), line[i - 1].y(), line[i].x(), line[i].y()));
  return m;
}

PlanRequest request(const sim::StaticMap& map, Action action) {
  PlanRequest r;
  r.robot.pose = {1.0, 0.0, 0.0};
  r.robot.radius = 0.3;
  r.goal = {13.0, 0.0};
  r.action = action;
  r.map = &map;
  r.horizon = 2.0;
  r.budget_ms = 1e6;  // tests check behaviour, not speed: no wall-clock dependence
  r.seed = 7;
  return r;
}

std::string bytes(const Trajectory& t) {
  std::string s;
  for (const auto& p : t.points) {
    for (double v : {p.t, p.pose.x, p.pose.y, p.pose.theta, p.v, p.w}) {
      s.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
  }
  return s;
}

double lateral(const Trajectory& t, const sim::RobotState& robot) {
  // Final displacement to the robot's left (m).
  sim::Vec2 d = t.points.back().pose.position() - robot.pose.position();
  return -std::sin(robot.pose.theta) * d.x() + std::cos(robot.pose.theta) * d.y();
}

double travelled(const Trajectory& t) {
  double s = 0;
  for (size_t i = 1; i < t.points.size(); ++i)
    s += (t.points[i].pose.position() - t.points[i - 1].pose.position()).norm();
  return s;
}

TEST(SocialCost, AsymmetricGaussianMatchesSocNavBench) {
  sim::Vec2 walking(1.0, 0.0);  // sigma_front 2, side 0.5, rear 2/3
  EXPECT_DOUBLE_EQ(asymmetric_gaussian({0, 0}, {0, 0}, walking), 1.0);
  EXPECT_NEAR(asymmetric_gaussian({2, 0}, {0, 0}, walking), std::exp(-0.5), 1e-12);
  EXPECT_NEAR(asymmetric_gaussian({0, 0.5}, {0, 0}, walking), std::exp(-0.5), 1e-12);
  EXPECT_NEAR(asymmetric_gaussian({-2.0 / 3, 0}, {0, 0}, walking), std::exp(-0.5), 1e-12);
  // Rotating the scene rotates the cost.
  sim::Vec2 north(0.0, 1.0);
  EXPECT_NEAR(asymmetric_gaussian({0, 2}, {0, 0}, north), std::exp(-0.5), 1e-12);
  // Ahead costs more than behind at the same distance.
  EXPECT_GT(asymmetric_gaussian({1, 0}, {0, 0}, walking), asymmetric_gaussian({-1, 0}, {0, 0}, walking));
}

TEST(Route, GoesAroundAWall) {
  // A wall across most of a 10 x 6 room: the route to the far side goes round its open end.
  sim::StaticMap m;
  m.walls = {wall(0, 0, 10, 0), wall(10, 0, 10, 6), wall(10, 6, 0, 6), wall(0, 6, 0, 0),
             wall(5, 0, 5, 4.5)};
  RouteField route(m, {8, 1}, 0.35);
  double around = route.cost_to_go({2, 1});
  EXPECT_GT(around, 8.0);  // straight line would be 6 m
  EXPECT_LT(around, 11.0);
  sim::Vec2 next = route.lookahead({2, 1}, 2.0);
  EXPECT_GT(next.y(), 1.5);  // heads up toward the gap, not through the wall
  EXPECT_TRUE(route.segment_free({2, 1}, next, 0.3));
  EXPECT_NEAR(route.cost_to_go({8, 1}), 0.0, 0.2);  // bilinear between cell centres
  EXPECT_LT(route.cost_to_go({2, 1}) - route.cost_to_go(next), 2.2);
}

TEST(Route, LookaheadHandsOutTheGoalOnlyInSight) {
  // entering_elevator: the goal is in the cabin, up and to the right of its 1.1 m door. Below
  // the door the straight line to the goal cuts the right jamb; the descent reached the goal's
  // cell within the look-ahead and returned the goal anyway, so every forward rollout of the
  // oracle hit the jamb and it stood at the door until the time limit.
  auto m = polylines({{{3.45, 1.5}, {0, 1.5}, {0, -3}, {8, -3}, {8, 1.5}, {4.55, 1.5}},
                      {{3, 1.5}, {3, 3.5}, {5, 3.5}, {5, 1.5}}});
  const sim::Vec2 goal{4.5, 2.9};
  RouteField route(m, goal, 0.35, {{4.0, -2.0}});
  for (sim::Vec2 p : {sim::Vec2{4.168, 0.969}, sim::Vec2{4.194, 1.047}, sim::Vec2{4.2, 1.07}})
    for (double distance : {2.24, 3.5}) {  // slow and moderate forward's look-ahead
      sim::Vec2 q = route.lookahead(p, distance);
      EXPECT_TRUE(route.segment_free(p, q, 0.3)) << p.transpose() << " -> " << q.transpose();
    }
  // In the doorway the goal is in sight, and it is the sub-goal.
  EXPECT_NEAR((route.lookahead({4.4, 1.9}, 3.5) - goal).norm(), 0.0, 1e-9);
}

TEST(OmplPlanner, ForwardInAnEmptyCorridorIsStraightAndExact) {
  auto map = corridor();
  auto planner = make_planner("ompl");
  Plan p = planner->plan(request(map, {Maneuver::kContinueForward, Speed::kModerate, ""}));
  EXPECT_EQ(p.status, PlanStatus::kExact);
  ASSERT_GE(p.trajectory.points.size(), 3u);
  EXPECT_GT(p.trajectory.points.back().pose.x, 2.5);
  for (const auto& q : p.trajectory.points) EXPECT_LT(std::abs(q.pose.y), 0.05);
  EXPECT_LE(p.trajectory.points.back().t - p.trajectory.points.front().t, 30.0);
}

TEST(OmplPlanner, AvoidsPeopleAndWalls) {
  // A person walking head-on down the corridor and one standing off-centre.
  auto map = corridor();
  PlanRequest r = request(map, {Maneuver::kContinueForward, Speed::kModerate, ""});
  r.people = {{{7.0, 0.1}, {-1.0, 0.0}, 0.25, 0, ""}, {{3.0, -0.6}, {0, 0}, 0.25, 1, ""}};
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    r.seed = seed;
    Plan p = make_planner("ompl")->plan(r);
    ASSERT_TRUE(p.status == PlanStatus::kExact || p.status == PlanStatus::kApproximate) << p.note;
    EXPECT_GT(p.trajectory.points.back().pose.x, 2.0) << "seed " << seed;
    for (const auto& q : p.trajectory.points) {
      double dt = q.t - r.t;
      EXPECT_LT(std::abs(q.pose.y), 1.5 - 0.3 + 1e-9) << "wall clearance";
      for (const auto& person : r.people) {
        double gap = (q.pose.position() - person.at(dt)).norm() - 0.3 - person.radius;
        EXPECT_GT(gap, 0.0) << "seed " << seed << " t " << dt;
      }
    }
  }
}

TEST(OmplPlanner, AvoidsObstaclesInTheBenchScene) {
  BenchScene scene;
  auto planner = make_planner("ompl");
  int moved = 0;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    make_bench_scene(scene, 20, seed, {Maneuver::kContinueForward, Speed::kModerate, ""});
    scene.request.budget_ms = 1e6;
    Plan p = planner->plan(scene.request);
    if (p.status == PlanStatus::kExact || p.status == PlanStatus::kApproximate) ++moved;
    for (const auto& q : p.trajectory.points) {
      sim::Vec2 x = q.pose.position();
      EXPECT_GE(sim::distance_to_map(x, scene.map), 0.3 - 1e-6) << "seed " << seed;
      EXPECT_FALSE(sim::inside_obstacle(x, scene.map));
      for (const auto& person : scene.request.people)
        EXPECT_GT((x - person.at(q.t - scene.request.t)).norm(), 0.3 + person.radius)
            << "seed " << seed;
    }
  }
  EXPECT_GE(moved, 9);  // most crowded scenes still give a moving plan
}

TEST(OmplPlanner, TimeAwareCrossing) {
  // A person crossing 2 m ahead: the planner waits for them (or goes behind) instead of
  // cutting in front at the moment they cross.
  auto map = corridor();
  PlanRequest r = request(map, {Maneuver::kContinueForward, Speed::kModerate, ""});
  r.people = {{{3.0, -1.2}, {0.0, 0.8}, 0.25, 0, ""}};
  Plan p = make_planner("ompl")->plan(r);
  for (const auto& q : p.trajectory.points)
    EXPECT_GT((q.pose.position() - r.people[0].at(q.t - r.t)).norm(), 0.55) << "t " << q.t;
}

TEST(OmplPlanner, ManeuversShapeThePlan) {
  auto map = corridor();
  sim::StaticMap open;  // no walls: room for every maneuver
  auto planner = make_planner("ompl");
  auto plan = [&](const sim::StaticMap& m, Action a) {
    PlanRequest r = request(m, a);
    r.robot.pose = {5.0, 0.0, 0.0};
    return std::make_pair(planner->plan(r), r);
  };
  auto [left, rl] = plan(open, {Maneuver::kTurnLeft, Speed::kSlow, ""});
  auto [right, rr] = plan(open, {Maneuver::kTurnRight, Speed::kSlow, ""});
  auto [veer_l, rvl] = plan(map, {Maneuver::kVeerLeft, Speed::kModerate, ""});
  auto [veer_r, rvr] = plan(map, {Maneuver::kVeerRight, Speed::kModerate, ""});
  auto [fwd, rf] = plan(map, {Maneuver::kContinueForward, Speed::kModerate, ""});
  EXPECT_GT(lateral(left.trajectory, rl.robot), 1.5);
  EXPECT_LT(lateral(right.trajectory, rr.robot), -1.5);
  EXPECT_GT(lateral(veer_l.trajectory, rvl.robot), 0.4);
  EXPECT_LT(lateral(veer_l.trajectory, rvl.robot), 1.2);
  EXPECT_LT(lateral(veer_r.trajectory, rvr.robot), -0.4);
  EXPECT_NEAR(lateral(fwd.trajectory, rf.robot), 0.0, 0.05);
  // Veers stay inside the corridor.
  for (const auto& q : veer_l.trajectory.points) EXPECT_LT(q.pose.y, 1.2 + 1e-9);

  auto [stop, rs] = plan(map, {Maneuver::kStop, Speed::kNone, ""});
  EXPECT_EQ(stop.status, PlanStatus::kHold);
  EXPECT_LT(travelled(stop.trajectory), 1e-9);
  auto [back, rb] = plan(map, {Maneuver::kBackUp, Speed::kSlow, ""});
  EXPECT_LT(back.trajectory.points.back().pose.x, rb.robot.pose.x - 0.3);
  EXPECT_LT(back.trajectory.points[1].v, 0.0);
  // Speed words: a slow plan takes longer over the same first metre.
  auto [slow, rsl] = plan(map, {Maneuver::kContinueForward, Speed::kSlow, ""});
  double max_v_slow = 0, max_v_mod = 0;
  for (const auto& q : slow.trajectory.points) max_v_slow = std::max(max_v_slow, q.v);
  for (const auto& q : fwd.trajectory.points) max_v_mod = std::max(max_v_mod, q.v);
  EXPECT_NEAR(max_v_slow, 0.3, 1e-6);
  EXPECT_NEAR(max_v_mod, 0.6, 1e-6);
}

TEST(OmplPlanner, BackingUpKeepsTheWallMargin) {
  // robot_crowding: the robot kept saying "back up" with the wall behind it; each 0.15 m
  // reverse was allowed down to the bare radius, and the tracker's overshoot hit the wall.
  auto map = corridor();  // its end wall is at x = 0
  auto planner = make_planner("ompl");
  ManeuverConfig maneuvers;
  for (double x : {0.35, 0.4, 0.45, 0.47, 0.5, 0.6, 0.8, 1.0}) {
    PlanRequest r = request(map, {Maneuver::kBackUp, Speed::kSlow, ""});
    r.robot.pose = {x, 0.0, 0.0};
    r.robot.v = -0.3;  // already backing at slow speed
    Plan p = planner->plan(r);
    for (const auto& q : p.trajectory.points)  // braking from 0.3 m/s takes 0.045 m
      EXPECT_GT(q.pose.x, r.robot.radius) << "start x " << x << ", t " << q.t;
    ManeuverGoal g = shape_maneuver(r, nullptr, maneuvers);
    if (g.kind == ManeuverGoal::Kind::kReverse) {
      EXPECT_GE(g.subgoal.x(), r.robot.radius + maneuvers.wall_margin - 1e-9) << "start x " << x;
    }
  }
  // With room behind it the robot still backs up the full distance.
  PlanRequest r = request(map, {Maneuver::kBackUp, Speed::kSlow, ""});
  r.robot.pose = {2.0, 0.0, 0.0};
  EXPECT_NEAR(shape_maneuver(r, nullptr, maneuvers).subgoal.x(), 2.0 - maneuvers.back_up_distance, 1e-9);
}

TEST(OmplPlanner, BackingUpKeepsTheWallMarginAllTheWay) {
  // narrow_hallway: just inside the hallway, turned right and still turning, the oracle backed
  // up past the hallway's corner at (3, 0.7). The straight way kept the bare radius (0.35 m),
  // the tracker's turn bent it, and the robot hit the corner. The way now keeps the margin too.
  auto map = polylines({{{0, 1.5}, {3, 1.5}, {3, 0.7}, {11, 0.7}, {11, 1.5}, {14, 1.5}},
                        {{0, -1.5}, {3, -1.5}, {3, -0.7}, {11, -0.7}, {11, -1.5}, {14, -1.5}}});
  ManeuverConfig maneuvers;
  const double keep = 0.3 + maneuvers.wall_margin;
  int reverses = 0;
  for (sim::Pose2 pose : {sim::Pose2{3.1812, 0.2192, -0.4498}, sim::Pose2{3.0858, 0.2823, -0.5826},
                          sim::Pose2{2.9537, 0.3693, -0.5826}}) {
    PlanRequest r = request(map, {Maneuver::kBackUp, Speed::kSlow, ""});
    r.robot.pose = pose;
    ManeuverGoal g = shape_maneuver(r, nullptr, maneuvers);
    if (g.kind != ManeuverGoal::Kind::kReverse) continue;
    ++reverses;
    const sim::Vec2 a = pose.position();
    const double start_clearance = sim::distance_to_map(a, map);
    for (int i = 0; i <= 100; ++i)
      EXPECT_GE(sim::distance_to_map(a + (g.subgoal - a) * (i / 100.0), map),
                std::min(keep, start_clearance - 0.01) - 1e-9) << "from " << a.transpose() << ", " << i << "%";
  }
  EXPECT_GE(reverses, 1);  // a short reverse is still allowed
}

TEST(OmplPlanner, YieldHoldsAndFollowStaysBehind) {
  auto map = corridor();
  auto planner = make_planner("ompl");
  PlanRequest r = request(map, {Maneuver::kYield, Speed::kNone, ""});
  r.robot.v = 0.6;
  r.people = {{{3.0, 0.0}, {-1.0, 0.0}, 0.25, 0, ""}};
  Plan y = planner->plan(r);
  EXPECT_EQ(y.status, PlanStatus::kHold);
  EXPECT_DOUBLE_EQ(y.trajectory.points.back().v, 0.0);
  EXPECT_LT(travelled(y.trajectory), 0.6 * 0.6 / 2 + 1e-6);  // braking distance only

  r.action = {Maneuver::kFollow, Speed::kModerate, "the person ahead"};
  r.robot.v = 0;
  r.people = {{{5.0, 0.0}, {0.5, 0.0}, 0.25, 0, ""}, {{2.0, 1.0}, {0, 0}, 0.25, 1, ""}};
  Plan f = planner->plan(r);
  ASSERT_NE(f.status, PlanStatus::kFailedStop) << f.note;
  const auto& end = f.trajectory.points.back();
  sim::Vec2 target = r.people[0].at(end.t - r.t);
  EXPECT_LT(end.pose.x, target.x() - 1.0);  // stays behind the person it follows
  EXPECT_GT(end.pose.x, r.robot.pose.x + 1.0);
}

TEST(OmplPlanner, TimeoutIsASafeStopWithinBudget) {
  BenchScene scene;
  make_bench_scene(scene, 20, 3, {Maneuver::kVeerLeft, Speed::kModerate, ""});
  OmplPlannerConfig config;
  config.max_iterations = 1 << 30;  // only the wall clock can stop it
  auto planner = make_ompl_planner(config);
  scene.request.budget_ms = 2.0;
  scene.request.robot.v = 0.5;
  Plan p = planner->plan(scene.request);
  if (p.note == "direct") GTEST_SKIP() << "scene needs no search";
  EXPECT_EQ(p.status, PlanStatus::kTimeoutStop);
  EXPECT_LT(p.planning_ms, 2.0 + 200.0);  // one iteration past the deadline (loaded CI box)
  EXPECT_DOUBLE_EQ(p.trajectory.points.back().v, 0.0);
  EXPECT_LT(travelled(p.trajectory), 0.5 * 0.5 / 2 + 1e-6);
}

TEST(OmplPlanner, DeterministicAcrossInstancesAndThreads) {
  std::vector<BenchScene> scenes(6);
  for (int i = 0; i < 6; ++i) {
    make_bench_scene(scenes[i], 20, 100 + i,
                     {i % 2 ? Maneuver::kVeerRight : Maneuver::kContinueForward, Speed::kModerate, ""});
    scenes[i].request.budget_ms = 1e6;
  }
  std::vector<std::string> serial;
  for (auto& s : scenes) serial.push_back(bytes(make_planner("ompl")->plan(s.request).trajectory));
  std::vector<std::string> again(6), threaded(6);
  auto planner = make_planner("ompl");  // one instance reused: no state leaks between plans
  for (int i = 0; i < 6; ++i) again[i] = bytes(planner->plan(scenes[i].request).trajectory);
  std::thread a([&] { for (int i = 0; i < 6; i += 2) threaded[i] = bytes(make_planner("ompl")->plan(scenes[i].request).trajectory); });
  std::thread b([&] { for (int i = 1; i < 6; i += 2) threaded[i] = bytes(make_planner("ompl")->plan(scenes[i].request).trajectory); });
  a.join();
  b.join();
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(serial[i], again[i]) << i;
    EXPECT_EQ(serial[i], threaded[i]) << i;
  }
}

TEST(PlannerRegistry, KnowsItsNames) {
  for (const auto& n : planner_names()) EXPECT_EQ(make_planner(n)->name(), n == "ompl-rrtstar" ? "ompl" : n);
  try {
    make_planner("teleport");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ompl"), std::string::npos);
  }
}

TEST(StraightPlanner, StillStopsShortOfPeople) {
  auto map = corridor();
  PlanRequest r = request(map, {Maneuver::kContinueForward, Speed::kModerate, ""});
  r.people = {{{2.5, 0.0}, {0, 0}, 0.25, 0, ""}};
  Plan p = make_planner("straight")->plan(r);
  for (const auto& q : p.trajectory.points) EXPECT_LT(q.pose.x, 2.5 - 0.55);
}

TEST(Maneuver, TargetsResolveBySideAndDescription) {
  auto map = corridor();
  PlanRequest r = request(map, {Maneuver::kFollow, Speed::kNone, ""});
  r.people = {{{4.0, 1.0}, {0.5, 0}, 0.25, 0, "red shirt black trousers"},
              {{4.0, -1.0}, {0.5, 0}, 0.25, 1, "blue shirt grey trousers hat"},
              {{-1.0, 0.0}, {0.5, 0}, 0.25, 2, "green shirt black trousers"}};
  sim::Vec2 dir(1, 0);
  EXPECT_EQ(resolve_target("the person on the left", Maneuver::kFollow, r, dir), 0);
  EXPECT_EQ(resolve_target("the person on the right", Maneuver::kFollow, r, dir), 1);
  EXPECT_EQ(resolve_target("the man in the blue shirt", Maneuver::kFollow, r, dir), 1);
  EXPECT_EQ(resolve_target("the person wearing a hat", Maneuver::kFollow, r, dir), 1);
  EXPECT_EQ(resolve_target("the person behind", Maneuver::kFollow, r, dir), 2);
  EXPECT_NE(resolve_target("", Maneuver::kFollow, r, dir), 2);  // follows someone ahead
  r.people.clear();
  EXPECT_EQ(resolve_target("the person on the left", Maneuver::kFollow, r, dir), -1);
  // With only someone behind, nobody is followed (follow drives on slowly) unless asked for.
  r.people = {{{-1.0, 0.0}, {0.5, 0}, 0.25, 2, "green shirt black trousers"}};
  EXPECT_EQ(resolve_target("", Maneuver::kFollow, r, dir), -1);
  EXPECT_EQ(resolve_target("the person behind", Maneuver::kFollow, r, dir), 0);
  ManeuverGoal g = shape_maneuver(r, nullptr);
  EXPECT_EQ(g.kind, ManeuverGoal::Kind::kDrive);
  EXPECT_GT(g.subgoal.x(), r.robot.pose.x + 0.5);
}

// Near the goal a veer keeps its angle: its sub-goal is shifted in proportion to the distance,
// so it ends within reach of the goal instead of 1 m beside it (the robot used to circle the
// goal of circular_crossing, saying "veer right").
TEST(Maneuver, VeerNearTheGoalStillEndsAtTheGoal) {
  auto map = corridor();
  PlanRequest r = request(map, {Maneuver::kVeerRight, Speed::kModerate, ""});
  RouteField route(map, r.goal, 0.35, {r.robot.pose.position()});
  for (const RouteField* field : {static_cast<const RouteField*>(&route), static_cast<const RouteField*>(nullptr)}) {
    r.robot.pose = {1.0, 0.0, 0.0};
    ManeuverGoal far = shape_maneuver(r, field);  // 2.2 m ahead (the look-ahead), 1 m right
    EXPECT_NEAR(far.subgoal.x(), 3.2, 1e-6);
    EXPECT_NEAR(far.subgoal.y(), -1.0, 1e-6);
    r.robot.pose = {12.5, 0.0, 0.0};  // the goal 0.5 m ahead: 0.5 / 2.2 of the shift
    ManeuverGoal near = shape_maneuver(r, field);
    EXPECT_NEAR(near.subgoal.y(), -0.5 / 2.2, 1e-6);
    EXPECT_LT((near.subgoal - r.goal).norm(), r.goal_radius);
  }
}

}  // namespace
}  // namespace socnav::agents
