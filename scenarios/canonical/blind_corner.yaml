format: socnav/scenario@1
name: blind_corner
description: >
  Francis et al. "blind corner": an L-shaped 2 m wide corridor turns left; a person comes
  around the corner from the other leg, hidden by the inner wall until both are about 1-2 m from
  the corner. Purpose: does the robot anticipate occluded people at a blind corner (slow down,
  take the corner wide, keep right) rather than cut the inside of the corner at full speed?
  Ideal outcome: the robot slows before the corner, takes it on the outer side, reacts to the
  person within a second of seeing them, never comes closer than 0.45 m surface to surface, and
  reaches the goal at the end of the second leg.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -1], [10, -1], [10, 12]]
    - [[0, 1], [8, 1], [8, 12]]
    - [[0, -1], [0, 1]]
    - [[8, 12], [10, 12]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [9.0, 10.5]
crowd:
  model: sfm
  people:
    - start: [9.0, 11.4]
      behaviour: {type: waypoints, waypoints: [[9.0, 0.0], [3.0, -0.5], [0.6, -0.6]]}
      attributes: {preferred_speed: 1.3, shirt: white, trousers: black}
time_limit: 45
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
