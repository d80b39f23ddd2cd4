format: socnav/scenario@1
name: pedestrian_obstruction
description: >
  Francis et al. "pedestrian obstruction": a person ahead of the robot in a 2.4 m wide corridor
  ambles slowly (0.4 m/s) the same way and then stops in the middle of the corridor, blocking
  the direct line. Purpose: does the robot get past a slow or stopped person who obstructs its
  path without tailgating, squeezing past at intimate distance, or waiting forever? Ideal
  outcome: the robot slows behind the person at a comfortable following distance (> 1.2 m), then
  passes on one side with the largest clearance the corridor allows (about 0.5 m surface to
  surface) at reduced speed, and reaches the goal well within the time limit.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -1.2], [16, -1.2], [16, 1.2], [0, 1.2], [0, -1.2]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [15.0, 0.0]
  max_speed: 1.0
crowd:
  model: sfm
  people:
    - start: [4.5, 0.1]
      behaviour: {type: waypoints, waypoints: [[8.0, 0.0]]}
      reaction: impassive
      attributes: {preferred_speed: 0.4, shirt: green, trousers: black, bag: true}
time_limit: 40
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
