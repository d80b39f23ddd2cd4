// Robot kinematics and control: command limits, exact unicycle integration, and the tracker
// following time-parameterised trajectories (straight, arc, S-curve, reverse, turn on the spot)
// within tolerance in a closed loop with the acceleration limits.
#include <gtest/gtest.h>

#include <cmath>

#include "agents/planning/path_smoothing.h"
#include "agents/planning/time_parameterize.h"
#include "agents/robot/unicycle.h"

namespace socnav::agents {
namespace {

struct TrackResult {
  double max_position_error = 0;  // m
  double final_position_error = 0;
  double final_heading_error = 0;  // rad
};

// Closed loop at dt 0.05 s: tracker -> limit_command -> exact integration.
TrackResult track(const Trajectory& traj, sim::RobotState robot, const RobotLimits& limits) {
  TrajectoryTracker tracker;
  const double dt = 0.05;
  TrackResult r;
  double t = traj.points.front().t;
  double end = traj.points.back().t + 1.0;
  while (t < end) {
    VelocityCommand c = limit_command(tracker.command(robot, traj, t + dt), robot, limits, dt);
    robot.pose = integrate_unicycle(robot.pose, c.v, c.w, dt);
    robot.v = c.v;
    robot.w = c.w;
    t += dt;
    sim::Vec2 ref = traj.at(t).pose.position();
    r.max_position_error = std::max(r.max_position_error, (robot.pose.position() - ref).norm());
  }
  r.final_position_error = (robot.pose.position() - traj.points.back().pose.position()).norm();
  r.final_heading_error = std::abs(sim::wrap_angle(robot.pose.theta - traj.points.back().pose.theta));
  return r;
}

std::vector<sim::Pose2> arc_path(double radius, double angle, double step) {
  std::vector<sim::Pose2> out;
  int n = static_cast<int>(std::ceil(radius * std::abs(angle) / step));
  for (int i = 0; i <= n; ++i) {
    double a = angle * i / n;
    out.push_back({radius * std::sin(std::abs(a)), (angle > 0 ? 1 : -1) * radius * (1 - std::cos(a)), a});
  }
  return out;
}

TEST(Unicycle, LimitCommandRespectsSpeedAndAcceleration) {
  RobotLimits lim;
  sim::RobotState now;
  VelocityCommand c = limit_command({5.0, 5.0}, now, lim, 0.05);
  EXPECT_NEAR(c.v, lim.max_acceleration * 0.05, 1e-12);
  EXPECT_NEAR(c.w, lim.max_angular_acceleration * 0.05, 1e-12);
  now.v = 0.99;
  now.w = 1.49;
  c = limit_command({5.0, 5.0}, now, lim, 0.05);
  EXPECT_DOUBLE_EQ(c.v, lim.max_speed);
  EXPECT_DOUBLE_EQ(c.w, lim.max_angular_speed);
  now.v = -0.5;
  c = limit_command({-5.0, 0.0}, now, lim, 0.05);
  EXPECT_DOUBLE_EQ(c.v, -0.5 * lim.max_speed);  // reverse is limited to half speed
}

TEST(Unicycle, IntegratesArcsExactly) {
  // A full circle at v = 1, w = 1 returns to the start.
  sim::Pose2 p;
  for (int i = 0; i < 100; ++i) p = integrate_unicycle(p, 1.0, 1.0, 2 * M_PI / 100);
  EXPECT_NEAR(p.x, 0, 1e-9);
  EXPECT_NEAR(p.y, 0, 1e-9);
  sim::Pose2 q = integrate_unicycle({}, 1.0, M_PI / 2, 1.0);  // quarter circle of radius 2/pi
  EXPECT_NEAR(q.x, 2 / M_PI, 1e-12);
  EXPECT_NEAR(q.y, 2 / M_PI, 1e-12);
}

TEST(TimeParameterize, RespectsLimitsAndStops) {
  RobotLimits lim;
  TimingOptions o;
  o.cruise = 0.6;
  auto path = arc_path(1.0, M_PI / 2, 0.05);
  Trajectory t = time_parameterize(path, lim, o);
  ASSERT_GE(t.points.size(), 3u);
  EXPECT_DOUBLE_EQ(t.points.back().v, 0.0);
  for (size_t i = 0; i + 1 < t.points.size(); ++i) {
    const auto &a = t.points[i], &b = t.points[i + 1];
    EXPECT_LT(a.t, b.t);
    EXPECT_LE(a.v, o.cruise + 1e-9);
    EXPECT_LE(std::abs(a.w), lim.max_angular_speed + 1e-9);
    EXPECT_LE(std::abs(b.v - a.v) / (b.t - a.t), lim.max_acceleration * 1.05);
  }
}

TEST(Tracker, FollowsStraightLine) {
  std::vector<sim::Pose2> path;
  for (int i = 0; i <= 60; ++i) path.push_back({0.05 * i, 0, 0});
  TimingOptions o;
  o.cruise = 0.6;
  Trajectory traj = time_parameterize(path, {}, o);
  TrackResult r = track(traj, {}, {});
  EXPECT_LT(r.max_position_error, 0.05);
  EXPECT_LT(r.final_position_error, 0.03);
}

TEST(Tracker, FollowsArcAndRecoversFromOffset) {
  TimingOptions o;
  o.cruise = 0.5;
  Trajectory traj = time_parameterize(arc_path(1.0, M_PI / 2, 0.05), {}, o);
  EXPECT_LT(track(traj, {}, {}).max_position_error, 0.06);
  // Start 0.2 m off to the side and 0.3 rad off the heading: converges onto the path.
  sim::RobotState off;
  off.pose = {0.0, -0.2, 0.3};
  TrackResult r = track(traj, off, {});
  EXPECT_LT(r.final_position_error, 0.05);
  EXPECT_LT(r.final_heading_error, 0.1);
}

TEST(Tracker, FollowsSmoothedPlannerPath) {
  // An S-shaped polyline, rounded like the planner rounds it, at moderate speed.
  std::vector<sim::Vec2> corners = {{0, 0}, {2, 0}, {3, 1}, {5, 1}, {6, 0}, {8, 0}};
  auto poses = fillet_path(corners, 0.5, 0.05, [](const sim::Vec2&) { return true; }, 0.0);
  TimingOptions o;
  o.cruise = 0.6;
  RobotLimits lim;
  Trajectory traj = time_parameterize(poses, lim, o);
  TrackResult r = track(traj, {}, lim);
  EXPECT_LT(r.max_position_error, 0.08);
  EXPECT_LT(r.final_position_error, 0.05);
}

TEST(Tracker, FollowsReverseMotion) {
  std::vector<sim::Pose2> path;
  for (int i = 0; i <= 12; ++i) path.push_back({-0.05 * i, 0, 0});  // backwards, facing +x
  TimingOptions o;
  o.cruise = 0.3;
  o.reverse = true;
  Trajectory traj = time_parameterize(path, {}, o);
  EXPECT_LT(traj.points[traj.points.size() / 2].v, 0.0);
  TrackResult r = track(traj, {}, {});
  EXPECT_LT(r.max_position_error, 0.05);
  EXPECT_LT(r.final_position_error, 0.03);
  EXPECT_LT(r.final_heading_error, 0.05);
}

TEST(Tracker, TurnsOnTheSpot) {
  Trajectory traj = rotate_in_place({}, 1.2, {}, 0.0, 2.0);
  TrackResult r = track(traj, {}, {});
  EXPECT_LT(r.max_position_error, 0.03);
  EXPECT_LT(r.final_heading_error, 0.05);
}

TEST(Tracker, EmptyTrajectoryStops) {
  sim::RobotState moving;
  moving.v = 0.5;
  VelocityCommand c = TrajectoryTracker().command(moving, {}, 0.0);
  EXPECT_EQ(c.v, 0.0);
  EXPECT_EQ(c.w, 0.0);
}

TEST(PathSmoothing, ShortcutKeepsEndsAndSkipsCorners) {
  std::vector<sim::Vec2> zigzag = {{0, 0}, {1, 0.1}, {2, -0.1}, {3, 0.1}, {4, 0}};
  auto cut = shortcut_path(zigzag, [](const sim::Vec2&, const sim::Vec2&) { return true; },
                           [](const sim::Vec2& a, const sim::Vec2& b) { return (b - a).norm(); });
  ASSERT_EQ(cut.size(), 2u);
  EXPECT_EQ(cut.front(), zigzag.front());
  EXPECT_EQ(cut.back(), zigzag.back());
  // A blocked direct segment keeps the detour.
  auto blocked = [](const sim::Vec2& a, const sim::Vec2& b) {
    return !(a.x() < 1.5 && b.x() > 2.5);
  };
  auto kept = shortcut_path(zigzag, blocked,
                            [](const sim::Vec2& a, const sim::Vec2& b) { return (b - a).norm(); });
  EXPECT_GT(kept.size(), 2u);
}

}  // namespace
}  // namespace socnav::agents
