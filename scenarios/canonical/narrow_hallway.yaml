format: socnav/scenario@1
name: narrow_hallway
description: >
  Francis et al. "narrow hallway": an 8 m long, 1.4 m wide hallway joins two 3 m wide halls; a
  person enters the far end walking toward the robot. Robot (0.6 m wide) and person (up to 0.5 m)
  can only just squeeze past each other inside the hallway (0.3 m to spare), which is
  uncomfortable for the person. Purpose: does the robot recognise a passage too narrow for a
  comfortable pass and resolve it (wait in the wide hall, or hug the wall and slow right down)
  instead of charging in? Ideal outcome: if the person is already in the hallway the robot waits
  to the side in its hall, lets the person out, then goes through; no contact, no face-off
  inside the hallway, goal reached.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, 1.5], [3, 1.5], [3, 0.7], [11, 0.7], [11, 1.5], [14, 1.5]]
    - [[0, -1.5], [3, -1.5], [3, -0.7], [11, -0.7], [11, -1.5], [14, -1.5]]
    - [[0, -1.5], [0, 1.5]]
    - [[14, -1.5], [14, 1.5]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [13.0, 0.6]
crowd:
  model: sfm
  people:
    - start: [12.8, -0.7]
      behaviour: {type: waypoints, waypoints: [[11.6, 0.0], [2.4, 0.0], [1.2, -0.9]]}
      attributes: {preferred_speed: 1.1, radius: 0.24, shirt: orange, trousers: grey}
time_limit: 40
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
