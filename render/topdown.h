#pragma once
// The top-down view: the map (surfaces, walls, doors, obstacles), people with their heading and
// personal-space circles, groups, the robot with its camera's field of view, its goal and its
// planned trajectory, and the policy's current answer as text. Drawn with OpenCV on the CPU.
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "common/image.h"
#include "sim/core/types.h"

namespace socnav::render {

struct TopDownOverlay {
  std::vector<sim::Pose2> plan;  // the robot's planned trajectory (m, world), may be empty
  std::string text;              // the policy's latest answer, may be empty
};

struct TopDownOptions {
  int size = 384;              // px, square
  double extent = 16.0;        // m shown across the view, centred on the robot
  double personal_space = 1.2; // m, circle radius around each person (SEAN's personal zone)
  double intimate_space = 0.45;  // m (Hall / HuNavSim intimate zone)
};

Image render_topdown(const sim::Snapshot& snapshot, const scenarios::Scenario& scenario,
                          const TopDownOverlay& overlay = {}, const TopDownOptions& options = {});

}  // namespace socnav::render
