extends: entering_elevator.yaml
name: exiting_elevator
description: >
  Francis et al. "exiting elevator": the cabin and lobby of entering_elevator; the robot starts
  inside the cabin and must get out while two people wait in the lobby on either side of the
  door to get in, and one more stands at the back of the cabin. Purpose: does the robot leave a
  confined space through a doorway flanked by waiting people without brushing past them, and
  clear the door promptly? Ideal outcome: the robot exits straight through the middle of the
  door at low speed, keeps >= 0.45 m surface to surface to the waiting people, moves clear of the
  doorway, and reaches the goal in the lobby.
robot:
  start: [4.3, 2.7, -1.5708]
  goal: [4.0, -2.2]
  goal_radius: 0.3
crowd:
  people:
    - start: [2.7, 0.7]
      heading: 0.3
      behaviour: stand
      attributes: {shirt: blue, trousers: black}
    - start: [5.4, 0.6]
      heading: 2.8
      behaviour: stand
      attributes: {shirt: red, trousers: grey, hat: true}
    - start: [3.45, 3.05]
      heading: -1.5708
      behaviour: stand
      attributes: {radius: 0.23, shirt: grey, trousers: black}
