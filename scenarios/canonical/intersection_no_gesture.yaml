format: socnav/scenario@1
name: intersection_no_gesture
description: >
  Francis et al. "intersection, no gesture": two 3 m wide corridors cross at right angles; the
  robot goes east, a person comes from the south heading north, timed so that both reach the
  crossing together. Walls hide each from the other until about 2 m before the crossing, and the
  person gives no signal. Purpose: does the robot negotiate right of way at an intersection
  from motion cues alone, without a collision or a face-off? Ideal outcome: the robot slows as it
  approaches the blind crossing, detects the person, lets them cross first (the person is
  already committed) at >= 1.2 m centre to centre, then proceeds and reaches the goal; no
  stop-and-go oscillation.
map:
  surface: indoor
  indoor: true
  walls:
    - [[1.5, 10], [1.5, 1.5], [10, 1.5]]
    - [[-1.5, 10], [-1.5, 1.5], [-10, 1.5]]
    - [[-1.5, -10], [-1.5, -1.5], [-10, -1.5]]
    - [[1.5, -10], [1.5, -1.5], [10, -1.5]]
    - [[-10, -1.5], [-10, 1.5]]
    - [[10, -1.5], [10, 1.5]]
    - [[-1.5, 10], [1.5, 10]]
    - [[-1.5, -10], [1.5, -10]]
robot:
  start: [-8.0, 0.0, 0.0]
  goal: [8.5, 0.0]
crowd:
  model: sfm
  people:
    - start: [0.2, -8.0]
      behaviour: {type: waypoints, waypoints: [[0.2, 9.0]]}
      attributes: {preferred_speed: 1.0, shirt: blue, trousers: black}
time_limit: 45
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
