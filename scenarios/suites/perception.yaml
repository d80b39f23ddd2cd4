format: socnav/suite@1
name: perception
description: >
  The canonical scenarios with the robot's people detector degraded (robot.perception,
  docs/perception.md): an all-round detector without occlusion, whose positions carry 0, 0.1,
  0.2 or 0.4 m of Gaussian noise and velocities 0 or 0.3 m/s, so noise alone is measured. The
  reactive baselines, the oracle and goal-straight read the perceived people, and so does the
  planner. 25 scenarios x 8 noise settings x 2 seeds x 4 policies = 1,600 episodes.
scenarios: [../canonical]
seeds: 2
policies: [social-force, orca, oracle, goal-straight]
vary:
  robot.perception.field_of_view: [6.28]
  robot.perception.range: [100]
  robot.perception.occlusion: [false]
  robot.perception.position_noise: [0, 0.1, 0.2, 0.4]
  robot.perception.velocity_noise: [0, 0.3]
