format: socnav/suite@1
name: density_samples
description: >
  A random-sample sweep example: crowd navigation at four crowd sizes (grid) x 3 random draws of
  the crowd's walking speed and the robot's goal radius (seeded, so the same draws every run) x
  2 seeds x 2 policies = 48 episodes. Shows list-index key paths (crowd.spawns[0].count) and
  random axes.
scenarios: [../canonical/crowd_navigation.yaml]
seeds: 2
policies: [goal-straight, stop]
vary:
  crowd.spawns[0].count: [5, 10, 20, 30]
  crowd.attributes.preferred_speed: {uniform: [0.7, 1.5]}
  robot.goal_radius: {choice: [0.2, 0.3, 0.5]}
  samples: 3
  seed: 11
