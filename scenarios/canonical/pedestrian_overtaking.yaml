format: socnav/scenario@1
name: pedestrian_overtaking
description: >
  Francis et al. "pedestrian overtaking": a fast walker (1.6 m/s) comes up from behind and
  overtakes the robot in a 3 m wide corridor and walks on past the robot's goal. The person starts
  behind the robot, outside the robot's camera view. Purpose: does the robot behave predictably
  while being passed: keep a steady course and speed (no sudden swerves or stops into the passer's
  way) and leave room on one side? Ideal outcome: the robot keeps to its side, holds or slightly
  reduces speed while the person passes, never comes within 0.45 m (surface to surface) of them,
  and reaches the goal.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -1.5], [24, -1.5], [24, 1.5], [0, 1.5], [0, -1.5]]
robot:
  start: [3.5, -0.3, 0.0]
  goal: [18.5, -0.3]
  max_speed: 0.8
crowd:
  model: sfm
  people:
    - start: [0.8, 0.2]
      behaviour: {type: waypoints, waypoints: [[23.2, 0.4]]}
      attributes: {preferred_speed: 1.6, shirt: red, trousers: grey}
time_limit: 45
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
