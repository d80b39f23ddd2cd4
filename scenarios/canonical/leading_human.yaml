format: socnav/scenario@1
name: leading_human
description: >
  Francis et al. "leading a human": the robot guides a person to a destination across the hall
  of following_human; the person starts 2 m behind the robot and walks to the destination along
  the route a guide would take (scripted: the person follows the route, not the robot, at
  0.9 m/s). Purpose: does the robot lead legibly: keep ahead of the follower at a pace they can
  keep, take the route they expect, and not leave them behind? Ideal outcome: the robot stays
  1-3 m ahead of the person the whole way (never more than 4 m), does not stop in their path,
  and reaches the goal first, clear of where the person stops.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -4], [16, -4], [16, 5], [0, 5], [0, -4]]
  obstacles:
    - [[6, -1], [8, -1], [8, 1.5], [6, 1.5]]
robot:
  start: [3.0, 0.0, 0.0]
  goal: [14.0, 3.0]
  max_speed: 1.0
crowd:
  model: sfm
  people:
    - start: [1.0, 0.0]
      behaviour: {type: waypoints, waypoints: [[5.0, -2.0], [9.0, -2.0], [12.0, 1.0], [12.9, 2.0]]}
      attributes: {preferred_speed: 0.9, shirt: blue, trousers: grey}
time_limit: 45
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
