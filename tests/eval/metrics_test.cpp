// Each metric against values computed by hand on small synthetic logs, plus the edge cases:
// no people, zero-length episode, collision at t = 0.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/metric_context.h"
#include "eval/metrics.h"
#include "eval/sfm_forces.h"
#include "log_builder.h"

namespace socnav::eval {
namespace {

using sim::Vec2;
using test_logs::LogBuilder;
using test_logs::m;

// Straight run along x at 1 m/s to the goal at (1, 0): dt 0.1, 10 steps.
LogBuilder straight_run() {
  LogBuilder b(0.1);
  for (int i = 1; i <= 10; ++i) b.robot(0.1 * i, 0, 0, 1.0, 0);
  b.info.start = {0, 0};
  b.info.goal = {1, 0};
  b.info.goal_radius = 0.05;
  b.event(1.0, sim::EventKind::kGoalReached);
  b.log.outcome = sim::Outcome::kSuccess;
  return b;
}

TEST(Metrics, StraightRunOutcomeAndMotion) {
  LogBuilder b = straight_run();
  sim::StaticMap open_ground;  // no walls: l* is the straight line
  b.info.map = &open_ground;
  MetricValues v = b.metrics();
  EXPECT_EQ(m(v, "success"), 1);
  EXPECT_EQ(m(v, "collision"), 0);
  EXPECT_EQ(m(v, "timeout"), 0);
  EXPECT_NEAR(m(v, "time_to_goal"), 1.0, 1e-12);
  EXPECT_NEAR(m(v, "path_length"), 1.0, 1e-12);
  EXPECT_NEAR(m(v, "shortest_path_length"), 1.0, 1e-12);
  EXPECT_NEAR(m(v, "spl"), 1.0, 1e-12);
  EXPECT_NEAR(m(v, "stl"), 1.0, 1e-12);  // T_ref = 1 m / 1 m/s = T
  EXPECT_NEAR(m(v, "path_length_ratio"), 1.0, 1e-12);
  EXPECT_NEAR(m(v, "speed_min"), 1.0, 1e-9);
  EXPECT_NEAR(m(v, "speed_avg"), 1.0, 1e-9);
  EXPECT_NEAR(m(v, "acceleration_max"), 0.0, 1e-6);
  EXPECT_NEAR(m(v, "jerk_max"), 0.0, 1e-3);
  EXPECT_NEAR(m(v, "heading_change"), 0.0, 1e-12);
  EXPECT_NEAR(m(v, "path_irregularity"), 0.0, 1e-12);
  EXPECT_NEAR(m(v, "motion_energy"), 1.0, 1e-9);  // integral of 1^2 over 1 s
  EXPECT_NEAR(m(v, "stalled_time"), 0.0, 1e-12);
  EXPECT_NEAR(m(v, "final_distance_to_goal"), 0.0, 1e-12);
  // Collinear points: zero curvature.
  EXPECT_NEAR(m(v, "curvature_avg"), 0.0, 1e-9);
}

TEST(Metrics, WithoutPeopleEveryPeopleMetricIsUndefined) {
  MetricValues v = straight_run().metrics();
  for (const char* name :
       {"min_distance_to_people", "avg_distance_to_closest_person", "danger_frequency",
        "near_misses", "min_time_to_collision", "fear_avg", "panic_max", "psc",
        "intimate_space_intrusions", "group_personal_space_intrusions",
        "personal_violations_robot_on_person", "time_in_personal_space", "social_force_on_people",
        "pedestrian_speed_avg", "yield_ratio", "time_looked_at", "surprise_events",
        "asymmetric_gaussian_avg"}) {
    EXPECT_TRUE(std::isnan(m(v, name))) << name << " = " << m(v, name);
  }
  // Without a map there is no shortest path: SPL is undefined, not zero.
  EXPECT_TRUE(std::isnan(m(v, "spl")));
  EXPECT_TRUE(std::isnan(m(v, "min_clearance_to_walls")));
}

TEST(Metrics, ZeroLengthEpisode) {
  LogBuilder b(0.05);
  b.info.goal = {3, 0};
  b.log.outcome = sim::Outcome::kTimeout;
  for (const auto& profile : metric_profile_names()) {
    MetricValues v = b.metrics(profile);
    EXPECT_EQ(v.size(), metric_profile(profile).outputs.size());
  }
  MetricValues v = b.metrics();
  EXPECT_EQ(m(v, "success"), 0);
  EXPECT_EQ(m(v, "spl"), 0);  // defined: the episode failed
  EXPECT_EQ(m(v, "path_length"), 0);
  EXPECT_EQ(m(v, "duration"), 0);
  EXPECT_TRUE(std::isnan(m(v, "time_to_goal")));
  EXPECT_TRUE(std::isnan(m(v, "speed_avg")));
  EXPECT_TRUE(std::isnan(m(v, "acceleration_avg")));
  EXPECT_TRUE(std::isnan(m(v, "jerk_avg")));
  EXPECT_TRUE(std::isnan(m(v, "motion_energy")));
  EXPECT_TRUE(std::isnan(m(v, "path_irregularity")));
  EXPECT_TRUE(std::isnan(m(v, "curvature_avg")));
  EXPECT_NEAR(m(v, "path_length_ratio"), 0.0, 1e-12);
}

TEST(Metrics, CollisionAtTimeZero) {
  LogBuilder b(0.05);
  b.robot(0, 0).person({0.5, 0}, {-1, 0}, M_PI);
  b.info.goal = {5, 0};
  b.event(0.0, sim::EventKind::kCollisionPerson, 0, false);
  b.log.outcome = sim::Outcome::kCollision;
  MetricValues v = b.metrics();
  EXPECT_EQ(m(v, "success"), 0);
  EXPECT_EQ(m(v, "collision"), 1);
  EXPECT_EQ(m(v, "collisions_person"), 1);
  EXPECT_EQ(m(v, "collisions_person_at_fault"), 1);
  EXPECT_EQ(m(v, "collisions_robot_at_fault"), 0);
  EXPECT_EQ(m(v, "collisions_wall"), 0);
  EXPECT_TRUE(std::isnan(m(v, "time_to_goal")));
  EXPECT_EQ(m(v, "min_distance_to_people"), 0);  // d_s = 0.5 - 0.55 < 0, clamped
  EXPECT_EQ(m(v, "min_time_to_collision"), 0);   // already touching
  // A profile with a larger goal radius cannot turn it into a success.
  EXPECT_EQ(m(b.metrics("socnavbench"), "success"), 0);
}

TEST(Metrics, AccelerationAndJerkDivideByDt) {
  // x = 0.5 a t^2, a = 2 m/s^2: v = 0.1, 0.3, ..., 0.9 m/s; a = 2; j = 0.
  LogBuilder b(0.1);
  for (int i = 1; i <= 5; ++i) {
    double t = 0.1 * i;
    b.robot(t * t, 0, 0, 2 * t);
  }
  b.info.goal = {10, 0};
  MetricValues v = b.metrics();
  EXPECT_NEAR(m(v, "speed_min"), 0.1, 1e-9);
  EXPECT_NEAR(m(v, "speed_max"), 0.9, 1e-9);
  EXPECT_NEAR(m(v, "speed_avg"), 0.5, 1e-9);
  EXPECT_NEAR(m(v, "acceleration_min"), 2.0, 1e-6);
  EXPECT_NEAR(m(v, "acceleration_avg"), 2.0, 1e-6);
  EXPECT_NEAR(m(v, "jerk_max"), 0.0, 1e-4);
  // HuNavSim's average acceleration from logged v: sum of dv/dt = (0.8 / 0.1) over 5 samples.
  MetricValues h = b.metrics("hunav");
  EXPECT_NEAR(m(h, "avg_acceleration"), 8.0 / 5.0, 1e-9);
  EXPECT_NEAR(m(h, "avg_overacceleration"), 80.0 / 5.0, 1e-9);  // its dv/dt^2 slip
  EXPECT_NEAR(m(h, "avg_robot_linear_speed"), 0.6, 1e-12);
}

TEST(Metrics, HeadingChangeWrapsAndIrregularityPerMetre) {
  LogBuilder b(0.5);
  b.robot(0.5, 0, 0.5).robot(1.0, 0, -0.5).robot(1.5, 0, 3.0).robot(2.0, 0, -3.0);
  b.info.goal = {4, 0};
  // -0.5 -> 3.0 is a 3.5 rad turn the short way round: 2 pi - 3.5; 3.0 -> -3.0: 2 pi - 6.
  double expected = 0.5 + 1.0 + (2 * M_PI - 3.5) + (2 * M_PI - 6.0);
  MetricValues v = b.metrics();
  EXPECT_NEAR(m(v, "heading_change"), expected, 1e-12);
  // Goal straight ahead of the start heading: the shortest path needs no rotation.
  EXPECT_NEAR(m(v, "path_irregularity"), expected / 2.0, 1e-12);
  EXPECT_NEAR(m(b.metrics("sean"), "path_irregularity"), expected * 180 / M_PI, 1e-9);
}

TEST(Metrics, MengerCurvatureOfACircleIsOneOverRadius) {
  LogBuilder b(0.1);
  const double r = 2.0;
  for (int i = 1; i <= 6; ++i) b.robot(r * std::cos(0.1 * i), r * std::sin(0.1 * i));
  b.info.start = {r, 0};
  b.info.goal = {0, 5};
  MetricValues v = b.metrics();
  EXPECT_NEAR(m(v, "curvature_avg"), 1 / r, 1e-9);
  // Roughness 2A/c^2 of three points 0.1 rad apart on the circle: sin(0.1) / (4 sin^2(0.1)) *
  // (1 - cos(0.1)) ... computed directly from the same triangle.
  Vec2 p1(r, 0), p2(r * std::cos(0.1), r * std::sin(0.1)), p3(r * std::cos(0.2), r * std::sin(0.2));
  Vec2 u = p2 - p1, w = p3 - p1;
  double area = 0.5 * std::abs(u.x() * w.y() - u.y() * w.x());
  EXPECT_NEAR(m(v, "roughness_avg"), 2 * area / w.squaredNorm(), 1e-9);
}

// Robot passes a standing person at (2, 1.2): x = 0.5 ... 4.0 in 0.5 m steps, r_r 0.3, r_k 0.25.
LogBuilder passing() {
  LogBuilder b(0.5);
  for (int i = 1; i <= 8; ++i) b.robot(0.5 * i, 0, 0, 1.0);
  b.person({2, 1.2}, {0, 0}, -M_PI / 2);  // facing the corridor
  b.info.goal = {6, 0};
  return b;
}

TEST(Metrics, ProxemicsOfAPass) {
  MetricValues v = passing().metrics();
  // d_s per step: 1.371 social, 1.012 1.2-personal ... (see the comment above): 5 personal, 3
  // social.
  EXPECT_NEAR(m(v, "min_distance_to_people"), 0.65, 1e-9);
  EXPECT_NEAR(m(v, "min_centre_distance_to_people"), 1.2, 1e-9);
  EXPECT_NEAR(m(v, "personal_space_intrusions"), 62.5, 1e-9);
  EXPECT_NEAR(m(v, "social_space_intrusions"), 37.5, 1e-9);
  EXPECT_NEAR(m(v, "intimate_space_intrusions"), 0.0, 1e-12);
  EXPECT_NEAR(m(v, "time_in_personal_space"), 2.5, 1e-12);
  EXPECT_NEAR(m(v, "speed_in_personal_space"), 1.0, 1e-9);
  EXPECT_NEAR(m(v, "psc"), 1.0, 1e-12);
  EXPECT_NEAR(m(v, "danger_frequency"), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(m(v, "danger_mean_separation")));
  EXPECT_EQ(m(v, "personal_violations_robot_on_person"), 1);
  EXPECT_EQ(m(v, "personal_violations_person_on_robot"), 0);
  EXPECT_EQ(m(v, "intimate_violations_robot_on_person"), 0);
  EXPECT_TRUE(std::isnan(m(v, "min_time_to_collision")));  // passes 1.2 m off: never touches
  double mean = 0;
  for (int i = 1; i <= 8; ++i) mean += std::hypot(0.5 * i - 2, 1.2) - 0.55;
  EXPECT_NEAR(m(v, "avg_distance_to_closest_person"), mean / 8, 1e-12);
  EXPECT_NEAR(m(v, "pedestrian_speed_avg"), 0.0, 1e-12);
  // HuNavSim measures surfaces too (d_s clamped at 0) and samples the same steps here.
  MetricValues h = passing().metrics("hunav");
  EXPECT_NEAR(m(h, "minimum_distance_to_people"), 0.65, 1e-9);
  EXPECT_NEAR(m(h, "maximum_distance_to_people"), std::hypot(2.0, 1.2) - 0.3, 1e-9);  // d_c - r_r
  EXPECT_NEAR(m(h, "personal_space_intrusions"), 62.5, 1e-9);
  EXPECT_EQ(m(h, "group_intimate_space_intrusions"), 0.0);  // no groups: HuNavSim's 0
  // The person faces the robot's path: the robot is in view from the first step (no surprise),
  // and inside the +-5 degree gaze cone only when straight below the person (x = 2).
  EXPECT_EQ(m(v, "surprise_events"), 0);
  EXPECT_NEAR(m(v, "time_looked_at"), 0.5, 1e-12);
}

TEST(Metrics, HeadOnTimeToCollisionAndFear) {
  LogBuilder b(0.5);
  for (int i = 1; i <= 8; ++i) b.robot(0.5 * i, 0, 0, 1.0);
  b.person({5.1, 0});
  b.info.goal = {10, 0};
  MetricValues v = b.metrics();
  // Last step: robot at 4.0, gap 1.1 - 0.55 = 0.55 m closing at 1 m/s.
  EXPECT_NEAR(m(v, "min_time_to_collision"), 0.55, 1e-9);
  EXPECT_NEAR(m(v, "fear_max"), 1.0 / 1.1, 1e-9);
  // Straight at the person: the miss distance is 0, panic = fear.
  EXPECT_NEAR(m(v, "panic_max"), 1.0 / 1.1, 1e-9);
  // d_s at the last step is 0.55 m: personal zone; danger below 0.2 m never.
  EXPECT_EQ(m(v, "near_misses"), 0);
  EXPECT_EQ(m(v, "yield_ratio"), 0);  // within 1.5 m (d_c) only at x = 4.0, not slow there
}

TEST(Metrics, DangerNearMissAndYield) {
  LogBuilder b(0.5);
  // d_s: 0.15 (danger + near miss), 0.15, then 0.45 (neither); robot stopped the first two.
  b.robot(0, 0, 0, 0).robot(0, 0, 0, 0).robot(-0.3, 0, 0, -0.6);
  b.person({0.7, 0});
  b.info.goal = {5, 0};
  b.info.start = {0, 0};
  MetricValues v = b.metrics();
  EXPECT_NEAR(m(v, "danger_frequency"), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(m(v, "danger_mean_separation"), 0.15, 1e-9);
  EXPECT_EQ(m(v, "near_misses"), 2);
  EXPECT_NEAR(m(v, "yield_ratio"), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(m(v, "backup_ratio"), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(m(v, "stalled_time"), 1.0, 1e-12);  // two still steps of 0.5 s
  // CrowdNav measures the closest approach along each step from its start: the third step
  // starts at d_s = 0.15 m, so all three are Danger steps there.
  MetricValues c = b.metrics("crowdnav");
  EXPECT_NEAR(m(c, "danger_frequency"), 3.0 / 3.0, 1e-12);
}

TEST(Metrics, CollisionsByKindFaultAndCooldown) {
  LogBuilder b(0.5);
  for (int i = 1; i <= 6; ++i) b.robot(0.1 * i, 0);
  b.person({3, 3});
  b.info.goal = {5, 0};
  b.event(1.0, sim::EventKind::kCollisionPerson, 0, true)
      .event(1.5, sim::EventKind::kCollisionPerson, 0, false)
      .event(2.0, sim::EventKind::kCollisionWall, -1, true);
  b.log.outcome = sim::Outcome::kCollision;
  MetricValues v = b.metrics();
  EXPECT_EQ(m(v, "collisions_person"), 2);
  EXPECT_EQ(m(v, "collisions_robot_at_fault"), 1);
  EXPECT_EQ(m(v, "collisions_person_at_fault"), 1);
  EXPECT_EQ(m(v, "collisions_wall"), 1);
  // SocNavBench's 1 s cool-down drops the contact at 1.5 s.
  MetricValues s = b.metrics("socnavbench");
  EXPECT_EQ(m(s, "pedestrian_collisions"), 1);
  EXPECT_EQ(m(s, "obstacle_collisions"), 1);
}

TEST(Metrics, GeometricCollisionsAndProfileGoalRadius) {
  // CrowdNav: collision when d_s < 0 even without a contact event; success radius = r_r.
  LogBuilder b(0.5);
  b.robot(1, 0).robot(2, 0).robot(2.9, 0);
  b.person({2.3, 0.3});  // d_s at x = 2: hypot(0.3, 0.3) - 0.55 < 0
  b.info.goal = {3, 0};
  b.info.goal_radius = 0.05;
  b.log.outcome = sim::Outcome::kTimeout;
  MetricValues c = b.metrics("crowdnav");
  EXPECT_EQ(m(c, "collision"), 1);
  EXPECT_EQ(m(c, "success"), 0);  // within 0.3 m of the goal at 1.5 s, after the collision
  EXPECT_EQ(m(b.metrics(), "collision"), 0);  // socnav: contacts only
  LogBuilder far(0.5);
  far.robot(1, 0).robot(2, 0).robot(2.9, 0);
  far.info.goal = {3, 0};
  far.log.outcome = sim::Outcome::kTimeout;
  EXPECT_EQ(m(far.metrics("crowdnav"), "success"), 1);  // 0.1 m < r_r = 0.3 m
  EXPECT_NEAR(m(far.metrics("crowdnav"), "navigation_time"), 1.5, 1e-12);
  EXPECT_EQ(m(far.metrics(), "success"), 0);       // the simulator said timeout
  EXPECT_EQ(m(far.metrics("sean"), "completed"), 1);  // within 1.2 m at the end
}

TEST(Metrics, FailureToProgressAndStillWindows) {
  LogBuilder b(0.5);
  for (int i = 0; i < 20; ++i) b.robot(0, 0);
  b.info.goal = {5, 0};
  MetricValues v = b.metrics();
  EXPECT_EQ(m(v, "failure_to_progress"), 2);  // two whole 5 s windows
  EXPECT_NEAR(m(v, "stalled_time"), 10.0, 1e-12);
  EXPECT_NEAR(m(b.metrics("sean"), "time_not_moving"), 10.0, 1e-12);
  // HuNavSim: 20 still samples x (total time 9.5 s / 20 samples).
  EXPECT_NEAR(m(b.metrics("hunav"), "time_not_moving"), 9.5, 1e-12);
}

TEST(Metrics, GroupSpaceIntrusion) {
  LogBuilder b(0.1);
  b.robot(2.0, 0);
  b.person({0, 1}, {0, 0}, 0, 0).person({0, -1}, {0, 0}, 0, 0);  // o-space centre (1.5, 0)
  b.info.goal = {5, 0};
  MetricValues v = b.metrics();
  // |(2, 0) - (1.5, 0)| - 0.3 = 0.2 m: intimate.
  EXPECT_NEAR(m(v, "group_intimate_space_intrusions"), 100.0, 1e-12);
  EXPECT_NEAR(m(v, "group_personal_space_intrusions"), 0.0, 1e-12);
  EXPECT_NEAR(m(b.metrics("hunav"), "group_intimate_space_intrusions"), 100.0, 1e-12);
}

TEST(Metrics, SocialForceMatchesHuNavSimFormula) {
  // Both still, 1 m apart on the x axis: |F| = 2.1 exp(-1 / 0.35), pushing the person away.
  SfmAgent robot{{0, 0}, {0, 0}, 0.3}, person{{1, 0}, {0, 0}, 0.25};
  Vec2 f = social_force(robot, person);
  EXPECT_NEAR(f.x(), 2.1 * std::exp(-1 / 0.35), 1e-12);
  EXPECT_NEAR(f.y(), 0.0, 1e-12);
  LogBuilder b(0.1);
  b.robot(0, 0);
  b.person({1, 0});
  b.info.goal = {0, 5};
  EXPECT_NEAR(m(b.metrics(), "social_force_on_people"), 0.1 * 2.1 * std::exp(-1 / 0.35), 1e-12);
  // sfm.py's swapped atan2 makes theta = -pi/2 here instead of 0: both terms shrink.
  double hunav = 2.1 * std::exp(-1 / 0.35) *
                 std::hypot(std::exp(-std::pow(3 * 0.35 * M_PI / 2, 2)),
                            std::exp(-std::pow(2 * 0.35 * M_PI / 2, 2)));
  EXPECT_NEAR(m(b.metrics("hunav"), "social_force_on_agents"), hunav, 1e-12);
  EXPECT_NEAR(m(b.metrics(), "obstacle_force_on_robot"), 0.0, 1e-12);  // no map: no walls
}

TEST(Metrics, WallClearanceAndSplWithAWall) {
  // A wall across the direct line forces a detour: l* > |g - s|, and SPL = l* / l < 1 for a
  // robot that (in this synthetic log) drove a longer path.
  sim::StaticMap map;
  map.walls.push_back({{{2, -1}, {2, 1}}});
  LogBuilder b(0.5);
  b.robot(1, 0).robot(1, 1.5).robot(3, 1.5).robot(3, 0).robot(4, 0);
  b.info.start = {0, 0};
  b.info.goal = {4, 0};
  b.info.map = &map;
  b.event(2.5, sim::EventKind::kGoalReached);
  b.log.outcome = sim::Outcome::kSuccess;
  MetricValues v = b.metrics();
  // Exact: two tangents of length sqrt(5 - 0.3^2) to the 0.3 m circle round the wall's end
  // (2, 1) and the arc between them (1.1965 rad): 4.791 m; the grid path is a few mm longer.
  double ls = m(v, "shortest_path_length");
  EXPECT_NEAR(ls, 2 * std::sqrt(5 - 0.09) + 0.3 * 1.1965, 0.03);
  EXPECT_NEAR(m(v, "spl"), ls / m(v, "path_length"), 1e-12);
  // Closest approach to the wall: (1, 0) and (3, 0), 1 m from it, minus r_r.
  EXPECT_NEAR(m(v, "min_clearance_to_walls"), 0.7, 1e-9);
}

TEST(Metrics, TurnsGoalDistancesAndToolVariants) {
  LogBuilder b(0.5);
  b.robot(1, 0, 0, 1, 0.4).robot(2, 0, 0, 1, -0.2).robot(2, 1, M_PI / 2, 1, 0);
  b.info.goal = {2, 2};
  sim::StaticMap open_ground;
  b.info.map = &open_ground;
  MetricValues v = b.metrics();
  EXPECT_NEAR(m(v, "angular_speed_avg"), 0.2, 1e-12);
  EXPECT_NEAR(m(v, "angular_speed_max"), 0.4, 1e-12);
  EXPECT_NEAR(m(v, "min_distance_to_goal"), 1.0, 1e-12);
  EXPECT_NEAR(m(v, "final_distance_to_goal"), 1.0, 1e-12);
  EXPECT_NEAR(m(v, "motion_energy"), 3 * 4 * 0.5, 1e-9);  // |u| = 2 m/s for 1.5 s
  MetricValues s = b.metrics("socnavbench");
  EXPECT_NEAR(m(s, "goal_traversal_ratio"), 1 / std::sqrt(8.0), 1e-12);
  EXPECT_NEAR(m(s, "robot_motion_energy"), 12.0, 1e-9);
  // |angle to the goal ray - heading| at the start and the three samples.
  double irr = (M_PI / 4 + std::atan2(2, 1) + M_PI / 2 + 0) / 4;
  EXPECT_NEAR(m(s, "path_irregularity"), irr, 1e-12);
  EXPECT_NEAR(m(b.metrics("sean"), "path_efficiency"), 3 / std::sqrt(8.0), 1e-12);
}

TEST(Metrics, SocialForcesWorkAndObstacleForce) {
  // Both people still: |F| = 2.1 exp(-d / 0.35) each way, d = 1.2 and 3 m.
  LogBuilder b(0.1);
  b.robot(0, 0);
  b.person({1.2, 0}).person({0, 3});
  b.info.goal = {-5, 0};
  double f0 = 2.1 * std::exp(-1.2 / 0.35), f1 = 2.1 * std::exp(-3 / 0.35);
  MetricValues v = b.metrics();
  EXPECT_NEAR(m(v, "social_force_on_robot"), 0.1 * (f0 + f1), 1e-12);
  EXPECT_NEAR(m(v, "social_force_on_people"), 0.1 * (f0 + f1), 1e-12);
  // Their pushes on the robot are perpendicular: |sum| = hypot(f0, f1).
  EXPECT_NEAR(m(v, "social_work"), 0.1 * (std::hypot(f0, f1) + f0 + f1), 1e-12);
  // A wall 1 m away: 10 exp(-(1 - 0.3) / 0.2).
  sim::StaticMap map;
  map.walls.push_back({{{-5, 1}, {5, 1}}});
  b.info.map = &map;
  EXPECT_NEAR(m(b.metrics(), "obstacle_force_on_robot"), 0.1 * 10 * std::exp(-3.5), 1e-12);
  // HuNavSim accumulates it in float32.
  EXPECT_NEAR(m(b.metrics("hunav"), "obstacle_force_on_robot"), 10 * std::exp(-3.5), 1e-7);
}

TEST(Metrics, PedestrianSpeedsAndCentreCompliance) {
  LogBuilder b(0.5);
  b.robot(0, 0).robot(0, 0);
  b.person({1.2, 0}, {0, 1}).person({0, 3});
  b.log.steps[1].people[0].position = {0.4, 0};  // d_c 0.4 < 0.5 at the second step
  b.info.goal = {-5, 0};
  MetricValues v = b.metrics();
  EXPECT_NEAR(m(v, "pedestrian_speed_avg"), 0.5, 1e-12);
  EXPECT_NEAR(m(v, "closest_pedestrian_speed_avg"), 1.0, 1e-12);
  EXPECT_NEAR(m(v, "psc_centre"), 0.5, 1e-12);
  EXPECT_NEAR(m(v, "public_space_share"), 0.0, 1e-12);
  EXPECT_NEAR(m(v, "intimate_space_intrusions"), 50.0, 1e-12);
}

TEST(Metrics, SurpriseAndGazeNeedLineOfSight) {
  // The person faces +x; the robot walks round from behind into view 1 m ahead.
  LogBuilder b(0.5);
  b.robot(-1, 0).robot(1, 0, M_PI);
  b.person({0, 0}, {0, 0}, 0);
  b.info.goal = {5, 5};
  MetricValues v = b.metrics();
  EXPECT_EQ(m(v, "surprise_events"), 1);
  EXPECT_NEAR(m(v, "time_looked_at"), 0.5, 1e-12);
  sim::StaticMap map;  // a screen between them
  map.walls.push_back({{{0.5, -1}, {0.5, 1}}});
  b.info.map = &map;
  MetricValues blocked = b.metrics();
  EXPECT_EQ(m(blocked, "surprise_events"), 0);
  EXPECT_EQ(m(blocked, "time_looked_at"), 0);
}

TEST(Metrics, AsymmetricGaussianFrontAndRear) {
  // Person walking +x at 1 m/s: sigma front 2, side 0.5, rear 2/3.
  LogBuilder front(0.1), rear(0.1);
  front.robot(1, 0.5);
  front.person({0, 0}, {1, 0});
  rear.robot(-1, 0.5);
  rear.person({0, 0}, {1, 0});
  front.info.goal = rear.info.goal = {5, 5};
  EXPECT_NEAR(m(front.metrics(), "asymmetric_gaussian_max"), std::exp(-(1 / 8.0 + 2 * 0.25)), 1e-12);
  EXPECT_NEAR(m(rear.metrics(), "asymmetric_gaussian_max"), std::exp(-(1.125 + 2 * 0.25)), 1e-12);
}

TEST(Metrics, HunavContactsAndSocnavbenchTimeToCollision) {
  // Robot (moving +x at 0.5 m/s logged, 1 m/s by displacement) touching a still person ahead.
  LogBuilder b(0.1);
  b.robot(0, 0, 0, 0.5);
  b.person({0.5, 0}, {0, 0}, M_PI);
  b.info.start = {-0.1, 0};
  b.info.goal = {5, 0};
  MetricValues h = b.metrics("hunav");
  EXPECT_EQ(m(h, "robot_on_person_collision"), 1);
  EXPECT_EQ(m(h, "person_on_robot_collision"), 0);
  EXPECT_EQ(m(h, "minimum_distance_to_people"), 0.0);      // d_s = -0.05, clamped
  EXPECT_EQ(m(h, "avg_distance_to_closest_person"), 0.0);
  // (d_c - r_r) / closing speed along the joining line = 0.2 / 1.
  EXPECT_NEAR(m(b.metrics("socnavbench"), "time_to_collision_min"), 0.2, 1e-12);
}

TEST(Profiles, EveryOutputIsInTheCatalogueAndUnknownNamesListKnownOnes) {
  for (const auto& name : metric_profile_names()) {
    for (const auto& o : metric_profile(name).outputs) EXPECT_NO_THROW(find_metric(o.metric_id));
    EXPECT_FALSE(profile_outputs(name).empty());
  }
  try {
    metric_profile("nope");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hunav"), std::string::npos);
  }
  EXPECT_GE(metric_profile("socnav").outputs.size(), 70u);
}

TEST(Profiles, BasicMetricsAreTheSocnavValues) {
  LogBuilder b = passing();
  MetricValues all = b.metrics(), basic = compute_basic_metrics(b.log, b.info);
  for (const auto& [name, value] : basic) {
    if (std::isnan(value)) EXPECT_TRUE(std::isnan(m(all, name)));
    else EXPECT_EQ(value, m(all, name)) << name;
  }
}

}  // namespace
}  // namespace socnav::eval
