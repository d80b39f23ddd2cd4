// The hunav profile against values worked out by hand from HuNavSim's own code
// (robotics-upo/hunav_sim humble afa9743, hunav_evaluator/hunav_metrics.py and sfm.py): a
// collision episode, a group episode and one where people spawn and leave. One HuNavSim sample
// per logged step; the start pose socnav prepends is not one.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/metrics.h"
#include "log_builder.h"

namespace socnav::eval {
namespace {

using sim::Vec2;
using test_logs::LogBuilder;
using test_logs::m;

// Robot driving +x into a person who stands facing it; it turns right while braking.
// Samples (x, theta, v, w): (1.0, 0, 0.5, 0), (1.2, -0.2, 0.3, -0.4), (1.26, -0.4, 0.005, -0.4),
// (1.26, -0.4, 0, 0); the person at x = 1.8: d_s = 0.25, 0.05, -0.01, -0.01.
LogBuilder collision_episode() {
  LogBuilder b(0.5);
  b.robot(1.0, 0, 0.0, 0.5, 0)
      .robot(1.2, 0, -0.2, 0.3, -0.4)
      .robot(1.26, 0, -0.4, 0.005, -0.4)
      .robot(1.26, 0, -0.4, 0.0, 0.0);
  b.person({1.8, 0}, {0, 0}, M_PI);
  b.info.start = {0, 0};
  b.info.goal = {1.4, 0};
  b.info.robot_radius = 0.3;
  b.log.outcome = sim::Outcome::kCollision;
  return b;
}

TEST(HunavProfile, CollisionEpisode) {
  MetricValues h = collision_episode().metrics("hunav");
  // Time and path between the first and the last sample: 1.5 s, 0.26 m (not from the start).
  EXPECT_DOUBLE_EQ(m(h, "time_to_reach_goal"), 1.5);
  EXPECT_NEAR(m(h, "path_length"), 0.26, 1e-12);
  EXPECT_NEAR(m(h, "cumulative_heading_changes"), 0.4, 1e-12);
  // Contacts (d_s < 0.02 m) in samples 3 and 4. The person faces the robot (alpha ~ 0); the
  // second angle, atan2(x, y) as written, is atan2(0.54 cos 0.4, 0.54 sin 0.4) ~ 1.17, so
  // alpha < alpha2: the robot's fault when the speeds differ (0.005 vs 0 in sample 3), nobody's
  // when they are equal (0 vs 0 in sample 4).
  EXPECT_EQ(m(h, "robot_on_person_collision"), 1);
  EXPECT_EQ(m(h, "person_on_robot_collision"), 0);
  EXPECT_EQ(m(h, "minimum_distance_to_people"), 0.0);                 // clamped
  EXPECT_NEAR(m(h, "maximum_distance_to_people"), 0.8 - 0.3, 1e-12);  // d_c - r_r
  EXPECT_NEAR(m(h, "avg_distance_to_closest_person"), (0.25 + 0.05) / 4, 1e-12);
  EXPECT_DOUBLE_EQ(m(h, "intimate_space_intrusions"), 100.0);
  // Not moving: v < 0.01 and w < 0.02 with w signed, so sample 3 (turning at w = -0.4) counts
  // with sample 4: 2 samples x (1.5 s / 4 samples).
  EXPECT_NEAR(m(h, "time_not_moving"), 2 * 1.5 / 4, 1e-12);
  EXPECT_NEAR(m(h, "avg_robot_linear_speed"), 0.805 / 4, 1e-12);
  EXPECT_NEAR(m(h, "avg_robot_angular_speed"), 0.8 / 4, 1e-12);  // mean |w|
  // |dv/dt| = 0.4, 0.59, 0.01 over 4 samples; over-acceleration divides by dt once more.
  EXPECT_NEAR(m(h, "avg_acceleration"), 1.0 / 4, 1e-12);
  EXPECT_NEAR(m(h, "avg_overacceleration"), 2.0 / 4, 1e-12);
  // The evaluator's goal radius is 0.2 m: 0.14 m from the goal at the end is completed.
  EXPECT_EQ(m(h, "completed"), 1.0);
  EXPECT_NEAR(m(h, "final_distance_to_target"), 0.14, 1e-12);
  EXPECT_NEAR(m(h, "minimum_distance_to_target"), 0.14, 1e-12);
  EXPECT_DOUBLE_EQ(m(h, "avg_pedestrian_velocity"), 0.0);
  EXPECT_EQ(m(h, "group_intimate_space_intrusions"), 0.0);  // no groups: HuNavSim's 0
}

// Two people in group 0 side by side facing +y, a third alone; the robot stands 1 m south of the
// group's o-space centre, then the group walks off and leaves.
TEST(HunavProfile, GroupEpisode) {
  LogBuilder b(1.0);
  b.robot(0, -0.5).robot(0, -0.5).robot(0, -0.5);
  b.person({-0.5, -1}, {0, 1}, M_PI / 2, 0).person({0.5, -1}, {0, 1}, M_PI / 2, 0);
  b.person({5, 0}, {1, 0}, 0);  // alone, 5 m east: never the nearest zone
  b.info.goal = {0, 5};
  // Centre = mean of each member's point 1.5 m ahead: (0, 0.5). Distance 1.0 - r_r = 0.7 m:
  // personal. Third sample: the group has moved 2 m north, centre (0, 2.5): 3.0 - 0.3 = 2.7 m.
  for (int k : {0, 1}) b.log.steps[2].people[k].position.y() += 2;
  MetricValues h = b.metrics("hunav");
  EXPECT_NEAR(m(h, "group_personal_space_intrusions"), 200.0 / 3, 1e-12);
  EXPECT_NEAR(m(h, "group_social_space_intrusions"), 100.0 / 3, 1e-12);
  EXPECT_NEAR(m(h, "group_intimate_space_intrusions"), 0.0, 1e-12);
  // The group's members leave in the last sample: HuNavSim divides by zero members (NaN).
  for (int k : {0, 1}) b.log.steps[2].people[k].active = false;
  MetricValues gone = b.metrics("hunav");
  EXPECT_TRUE(std::isnan(m(gone, "group_personal_space_intrusions")));
  // The closest person's speed, by centre distance: a member (1 m/s), then the lone walker.
  EXPECT_NEAR(m(gone, "avg_closest_pedestrian_velocity"), 1.0, 1e-12);
}

// Nobody at first, one person from the second sample, two from the third.
TEST(HunavProfile, SpawningEpisode) {
  LogBuilder b(0.5);
  b.robot(0, 0).robot(0, 0).robot(0, 0);
  b.person({2, 0}, {1, 0}).person({0, 3}, {0, 2});
  b.info.goal = {5, 0};
  b.log.steps[0].people[0].active = b.log.steps[0].people[1].active = false;
  b.log.steps[1].people[1].active = false;
  MetricValues h = b.metrics("hunav");
  // Summed over the samples with people, divided by all 3: (1.45 + 1.45) / 3.
  EXPECT_NEAR(m(h, "avg_distance_to_closest_person"), 2 * 1.45 / 3, 1e-12);
  EXPECT_NEAR(m(h, "minimum_distance_to_people"), 1.45, 1e-12);
  EXPECT_NEAR(m(h, "maximum_distance_to_people"), 3 - 0.3, 1e-12);
  // The empty first sample is public space: social (1.45 m) in 2 of 3.
  EXPECT_NEAR(m(h, "social_space_intrusions"), 200.0 / 3, 1e-12);
  // Closest person's speed: nobody (0), person 0 (1), person 0 (1).
  EXPECT_NEAR(m(h, "avg_closest_pedestrian_velocity"), 2.0 / 3, 1e-12);
  // HuNavSim divides by the people of each sample (zero in the first) and of the first sample.
  EXPECT_TRUE(std::isnan(m(h, "avg_pedestrian_velocity")));
  EXPECT_TRUE(std::isnan(m(h, "obstacle_force_on_agents")));
  // With someone in every sample the divisor is samples x people in the first sample: the
  // later arrival inflates it (1 + 1 + 1 + 2) / (3 x 1).
  b.log.steps[0].people[0].active = true;
  EXPECT_NEAR(m(b.metrics("hunav"), "avg_pedestrian_velocity"), 5.0 / 3, 1e-12);
}

// HuNavSim's metrics_beh_N files: the same outputs over the people of one behaviour, none when a
// sample has nobody of it.
TEST(HunavProfile, PerBehaviourOutputs) {
  LogBuilder b(0.5);
  b.robot(0, 0).robot(0.5, 0);
  b.person({2, 0}).person({0, 3});  // d_s at x = 0: 1.45 and 2.45 m; at x = 0.5: 0.95 and 2.49 m
  b.log.attributes[0].reaction = "scared";
  b.log.attributes[1].reaction = "regular";
  b.info.goal = {5, 0};
  MetricValues h = b.metrics("hunav-behaviours");
  EXPECT_NEAR(m(h, "beh_4.minimum_distance_to_people"), 1.5 - 0.55, 1e-12);  // scared only
  EXPECT_NEAR(m(h, "beh_1.minimum_distance_to_people"), 3 - 0.55, 1e-12);
  EXPECT_NEAR(m(h, "beh_1.path_length"), 0.5, 1e-12);  // the robot's outputs are the same
  EXPECT_TRUE(std::isnan(m(h, "beh_3.path_length")));   // nobody surprised: no file
  // The scared person leaves before the last sample: HuNavSim writes no beh_4 file.
  b.log.steps[1].people[0].active = false;
  EXPECT_TRUE(std::isnan(m(b.metrics("hunav-behaviours"), "beh_4.minimum_distance_to_people")));
}

}  // namespace
}  // namespace socnav::eval
