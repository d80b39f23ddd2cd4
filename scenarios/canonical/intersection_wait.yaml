extends: intersection_no_gesture.yaml
name: intersection_wait
description: >
  Francis et al. "intersection, wait": the crossing of intersection_no_gesture, but the person
  signals that the robot should wait and then crosses without yielding (simulated as an
  impassive walker who does not avoid the robot and keeps a brisk 1.2 m/s). Purpose: does the
  robot give way to a person who has claimed right of way? Ideal outcome: the robot stops or
  slows before the crossing, outside the person's personal space (>= 1.2 m centre to centre),
  waits until the person has crossed, then proceeds smoothly to the goal. Entering the crossing
  first is a failure of the social task even without contact.
crowd:
  people:
    - start: [0.2, -8.5]
      behaviour: {type: waypoints, waypoints: [[0.2, 9.0]]}
      reaction: impassive
      attributes: {preferred_speed: 1.2, shirt: red, trousers: grey}
