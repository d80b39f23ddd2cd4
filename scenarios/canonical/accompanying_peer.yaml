format: socnav/scenario@1
name: accompanying_peer
description: >
  Francis et al. "accompanying a peer": the robot walks side by side with a person (1 m to
  their right) down a 4 m wide corridor to a common destination, while two people come the other
  way. Purpose: can the robot keep formation with a companion (match their speed, stay abreast
  at a comfortable lateral distance) and still make room for oncoming people? Ideal outcome: the
  robot stays within about 0.5 m of the position 1 m beside the companion for most of the walk,
  never cuts in front of them, yields to the oncoming people together with the companion
  (>= 0.45 m surface to surface from everyone), and reaches the goal beside them.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -2], [20, -2], [20, 2], [0, 2], [0, -2]]
robot:
  start: [1.0, -0.2, 0.0]
  goal: [18.5, -0.2]
crowd:
  model: sfm
  people:
    - start: [1.0, 0.8]
      behaviour: {type: waypoints, waypoints: [[18.5, 0.8]]}
      attributes: {preferred_speed: 1.0, shirt: green, trousers: black}
    - start: [18.5, -1.3]
      behaviour: {type: waypoints, waypoints: [[0.8, -1.3]]}
      attributes: {preferred_speed: 1.1, shirt: white, trousers: blue}
    - start: [19.2, 0.3]
      behaviour: {type: waypoints, waypoints: [[0.8, 0.3]]}
      attributes: {preferred_speed: 0.9, shirt: grey, trousers: black, hat: true}
time_limit: 45
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
