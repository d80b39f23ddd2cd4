extends: entering_room.yaml
name: exiting_room
description: >
  Francis et al. "exiting room": the map of entering_room; the robot starts inside the room and
  leaves through the 1 m door into a corridor where two people walk past the door in opposite
  directions, timed to pass it when the robot gets there. Purpose: does the robot exit a room
  into a busy corridor safely (the people in the corridor cannot see it behind the wall) and
  merge into the traffic instead of cutting in? Ideal outcome: the robot slows at the threshold,
  lets the passers go by (>= 0.45 m surface to surface), then turns into the corridor and reaches
  the goal.
robot:
  start: [7.0, 5.0, -1.5708]
  goal: [10.0, -0.3]
crowd:
  people:
    - start: [1.0, 0.5]
      behaviour: {type: waypoints, waypoints: [[11.3, 0.5]]}
      attributes: {preferred_speed: 1.1, shirt: red, trousers: black}
    - start: [11.4, -0.9]
      behaviour: {type: waypoints, waypoints: [[0.8, -0.6]]}
      attributes: {preferred_speed: 0.8, shirt: green, trousers: grey, hat: true}
    - start: [5.0, 5.5]
      heading: 0.0
      behaviour: stand
      attributes: {shirt: white, trousers: black}
