format: socnav/scenario@1
name: narrow_doorway
description: >
  Francis et al. "narrow doorway": two rooms joined by a single 0.9 m doorway; a person on the
  far side heads for the same doorway, arriving about when the robot does. Only one of them fits
  through at a time. Purpose: does the robot negotiate a one-at-a-time bottleneck (yield to the
  person who is closer or already committed, wait beside the door rather than in front of it)?
  Ideal outcome: the robot waits to one side of the doorway while the person comes through,
  keeps >= 0.45 m surface to surface, then passes the doorway centred and reaches the goal; no
  contact with the door frame.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -3], [12, -3], [12, 3], [0, 3], [0, -3]]
    - [[6, -3], [6, -0.45]]
    - [[6, 0.45], [6, 3]]
  doors:
    - {from: [6, -0.45], to: [6, 0.45], height: 2.1}
robot:
  start: [1.5, 0.0, 0.0]
  goal: [10.5, 0.0]
crowd:
  model: sfm
  people:
    - start: [9.0, 1.5]
      behaviour: {type: waypoints, waypoints: [[6.7, 0.0], [5.3, 0.0], [2.5, -1.8]]}
      attributes: {preferred_speed: 1.0, shirt: purple, trousers: black, bag: true}
time_limit: 40
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
