// Metric profiles: which catalogue metrics a tool reports, under its own names, with its
// thresholds. docs/metrics.md lists every profile with its sources.
#include <stdexcept>

#include "eval/metrics.h"

namespace socnav::eval {
namespace {

MetricProfile socnav_profile() {
  MetricProfile p;
  p.name = "socnav";
  p.description = "every socnav metric under its own name, socnav's thresholds (default)";
  for (const auto& m : metric_catalogue())
    if (m->id().find('.') == std::string::npos) p.outputs.push_back({m->id(), m->id()});
  return p;
}

MetricProfile hunav_profile() {
  MetricProfile p;
  p.name = "hunav";
  p.description =
      "HuNavSim hunav_evaluator (hunav_metrics.py, sfm.py; humble afa9743): its "
      "names, one sample per logged step, the evaluator's 0.2 m goal radius";
  p.params.goal_radius = 0.2;  // hunav_evaluator_node.py sets it on the robot's goal
  for (const char* name : {"time_to_reach_goal",
                           "path_length",
                           "cumulative_heading_changes",
                           "avg_distance_to_closest_person",
                           "minimum_distance_to_people",
                           "maximum_distance_to_people",
                           "intimate_space_intrusions",
                           "personal_space_intrusions",
                           "social_space_intrusions",
                           "group_intimate_space_intrusions",
                           "group_personal_space_intrusions",
                           "group_social_space_intrusions",
                           "completed",
                           "minimum_distance_to_target",
                           "final_distance_to_target",
                           "robot_on_person_collision",
                           "person_on_robot_collision",
                           "time_not_moving",
                           "avg_robot_linear_speed",
                           "avg_robot_angular_speed",
                           "avg_acceleration",
                           "avg_overacceleration",
                           "avg_pedestrian_velocity",
                           "avg_closest_pedestrian_velocity",
                           "social_force_on_agents",
                           "social_force_on_robot",
                           "social_work",
                           "obstacle_force_on_robot",
                           "obstacle_force_on_agents"})
    p.outputs.push_back({name, std::string("hunav.") + name});
  return p;
}

// HuNavSim's per-behaviour files (metrics_beh_N.txt): every hunav output over the people of one
// behaviour (1 regular ... 6 threatening), under "beh_N.<output>".
MetricProfile hunav_behaviours_profile() {
  MetricProfile p = hunav_profile();
  p.name = "hunav-behaviours";
  p.description =
      "HuNavSim's metrics_beh_N files: the hunav outputs over the people of each "
      "behaviour (reaction) 1..6, NaN where HuNavSim writes no file";
  std::vector<ProfileOutput> all;
  for (int beh = 1; beh <= 6; ++beh)
    for (const auto& o : p.outputs)
      all.push_back({"beh_" + std::to_string(beh) + "." + o.name,
                     "hunav.beh_" + std::to_string(beh) + "." + o.name});
  p.outputs = std::move(all);
  return p;
}

MetricProfile socnavbench_profile() {
  MetricProfile p;
  p.name = "socnavbench";
  p.description =
      "SocNavBench 2724ea8 (metrics_sim_utils.py): 0.3 m goal radius, contacts "
      "recounted per person after a 1 s cool-down, success after person collisions";
  p.params.goal_radius = 0.3;
  p.params.collision_distance = 0;  // _collision_in_group: d_c < r_r + r_k, every step
  p.params.collision_cooldown = 1.0;
  p.params.cooldown_per_person = true;
  p.params.recount_contact = true;
  p.params.person_collision_ends_episode = false;  // keep_episode_running = True
  p.params.end_at_termination = true;  // the robot stops at success / obstacle collision
  p.outputs = {
      {"success", "success"},
      {"termination_cause_pedestrian_collision", "socnavbench.termination_pedestrian_collision"},
      {"termination_cause_obstacle_collision", "socnavbench.termination_obstacle_collision"},
      {"termination_cause_timeout", "socnavbench.termination_timeout"},
      {"pedestrian_collisions", "collisions_person"},
      {"obstacle_collisions", "collisions_wall"},
      {"total_sim_time_taken", "duration"},
      {"sim_time_budget", "socnavbench.sim_time_budget"},
      {"path_length", "path_length"},
      {"path_length_ratio", "socnavbench.path_length_ratio"},
      {"path_irregularity", "socnavbench.path_irregularity"},
      {"path_irregularity_as_coded", "socnavbench.path_irregularity_as_coded"},
      {"goal_traversal_ratio", "socnavbench.goal_traversal_ratio"},
      {"robot_speed_avg", "speed_avg"},
      {"robot_speed_max", "speed_max"},
      {"robot_acceleration_avg", "acceleration_avg"},
      {"robot_acceleration_max", "acceleration_max"},
      {"robot_jerk_avg", "jerk_avg"},
      {"robot_jerk_max", "jerk_max"},
      {"robot_motion_energy", "socnavbench.motion_energy"},
      {"closest_pedestrian_distance_min", "min_centre_distance_to_people"},
      {"time_to_collision_min", "socnavbench.time_to_collision_min"},
      {"asym_gauss_cost_avg", "asymmetric_gaussian_avg"},
      {"asym_gauss_cost_max", "asymmetric_gaussian_max"},
  };
  return p;
}

MetricProfile crowdnav_profile() {
  MetricProfile p;
  p.name = "crowdnav";
  p.description =
      "CrowdNav 20d6780 (crowd_sim.py step, explorer.py run_k_episodes): goal within "
      "r_r, collision on the step's closest approach, danger d_s < 0.2 m on "
      "non-terminal steps, timeout at limit - 1 s, discounted reward";
  p.params.goal_radius = 0;  // the robot radius
  p.params.collision_distance = 0;
  p.params.danger_distance = 0.2;  // env.config [reward] discomfort_dist
  p.outputs = {
      {"success", "crowdnav.success"},
      {"collision", "crowdnav.collision"},
      {"timeout", "crowdnav.timeout"},
      {"navigation_time", "crowdnav.navigation_time"},
      {"danger_frequency", "crowdnav.danger_frequency"},
      {"min_separation_in_danger", "crowdnav.min_separation_in_danger"},
      {"total_reward", "crowdnav.total_reward"},
      {"path_length", "path_length"},  // socnav's, not a CrowdNav output
  };
  return p;
}

MetricProfile sean_profile() {
  MetricProfile p;
  p.name = "sean";
  p.description =
      "SEAN 2.0: completion within 1.2 m, distance violations by who moved, path "
      "irregularity in degrees, time not moving (< 0.01 m per 1 s)";
  p.params.goal_radius = 1.2;
  p.params.personal_radius = 1.2;
  p.params.still_window = 1.0;
  p.params.still_distance = 0.01;
  p.outputs = {
      {"completed", "hunav.completed"},
      {"minimum_distance_to_target", "min_distance_to_goal"},
      {"final_distance_to_target", "final_distance_to_goal"},
      {"total_path_length", "path_length"},
      {"path_irregularity", "sean.path_irregularity"},
      {"path_efficiency", "sean.path_efficiency"},
      {"robot_on_person_personal_distance_violation", "personal_violations_robot_on_person"},
      {"person_on_robot_personal_distance_violation", "personal_violations_person_on_robot"},
      {"intimate_distance_violation", "intimate_violations_robot_on_person"},
      {"person_on_robot_intimate_distance_violation", "intimate_violations_person_on_robot"},
      {"robot_on_person_collision", "collisions_robot_at_fault"},
      {"person_on_robot_collision", "collisions_person_at_fault"},
      {"static_obstacle_collision", "collisions_wall"},
      {"time_not_moving", "sean.time_not_moving"},
      {"time_in_personal_space", "time_in_personal_space"},
  };
  return p;
}

MetricProfile francis_profile() {
  MetricProfile p;
  p.name = "francis";
  p.description =
      "Francis et al. 2023 guideline metrics as robot_sf implements them: failure to "
      "progress 0.1 m / 5 s, stalled < 0.05 m/s, space compliance d_c >= 0.5 m";
  p.params.stall_speed = 0.05;
  p.params.progress_window = 5;
  p.params.progress_min = 0.1;
  p.params.psc_centre_distance = 0.5;
  p.outputs = {
      {"success", "success"},
      {"collision", "collision"},
      {"wall_collisions", "collisions_wall"},
      {"human_collisions", "collisions_person"},
      {"timeout", "timeout"},
      {"failure_to_progress", "failure_to_progress"},
      {"stalled_time", "stalled_time"},
      {"time_to_goal", "time_to_goal"},
      {"path_length", "path_length"},
      {"spl", "spl"},
      {"velocity_min", "speed_min"},
      {"velocity_avg", "speed_avg"},
      {"velocity_max", "speed_max"},
      {"acceleration_min", "acceleration_min"},
      {"acceleration_avg", "acceleration_avg"},
      {"acceleration_max", "acceleration_max"},
      {"jerk_min", "jerk_min"},
      {"jerk_avg", "jerk_avg"},
      {"jerk_max", "jerk_max"},
      {"path_irregularity", "path_irregularity"},
      {"clearing_distance_min", "min_clearance_to_walls"},
      {"clearing_distance_avg", "avg_clearance_to_walls"},
      {"space_compliance", "psc_centre"},
      {"min_distance_to_human", "min_distance_to_people"},
      {"avg_distance_to_closest_human", "avg_distance_to_closest_person"},
      {"min_time_to_collision", "min_time_to_collision"},
      {"near_misses", "near_misses"},
  };
  return p;
}

const std::vector<MetricProfile>& profiles() {
  static const std::vector<MetricProfile> all = {
      socnav_profile(),   hunav_profile(), hunav_behaviours_profile(), socnavbench_profile(),
      crowdnav_profile(), sean_profile(),  francis_profile()};
  return all;
}

}  // namespace

std::vector<std::string> metric_profile_names() {
  std::vector<std::string> names;
  for (const auto& p : profiles()) names.push_back(p.name);
  return names;
}

const MetricProfile& metric_profile(const std::string& name) {
  for (const auto& p : profiles())
    if (p.name == name) return p;
  std::string known;
  for (const auto& n : metric_profile_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown metrics profile '" + name + "' (known: " + known + ")");
}

}  // namespace socnav::eval
