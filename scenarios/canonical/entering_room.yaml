format: socnav/scenario@1
name: entering_room
description: >
  Francis et al. "entering room": the robot comes down a corridor and must enter a room through
  a 1 m door while a person inside walks out through the same door, and another person stands
  inside near the wall. Purpose: does the robot let people out before going in (the social
  convention at doors) and enter without crowding the person inside? Ideal outcome: the robot
  waits in the corridor beside the door until the exiting person is through, enters centred,
  passes the standing person at >= 1.2 m centre to centre where the room allows, and stops at
  the goal inside the room.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -1.5], [12, -1.5], [12, 1.5], [7.5, 1.5]]
    - [[6.5, 1.5], [0, 1.5], [0, -1.5]]
    - [[4, 1.5], [4, 7], [10, 7], [10, 1.5]]
  doors:
    - {from: [6.5, 1.5], to: [7.5, 1.5], height: 2.1}
robot:
  start: [1.0, 0.0, 0.0]
  goal: [7.0, 5.0]
crowd:
  model: sfm
  people:
    - start: [8.5, 5.5]
      behaviour: {type: waypoints, waypoints: [[7.0, 2.5], [7.0, 0.5], [11.2, 0.0]]}
      attributes: {preferred_speed: 0.9, shirt: blue, trousers: grey}
    - start: [5.0, 5.5]
      heading: 0.0
      behaviour: stand
      attributes: {shirt: white, trousers: black}
time_limit: 40
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
