extends: intersection_no_gesture.yaml
name: intersection_proceed
description: >
  Francis et al. "intersection, proceed": the crossing of intersection_no_gesture, but the person
  walks up to the corner of the crossing and stops there, signalling the robot to go first
  (simulated as a person who stands at the south edge of the crossing). Purpose: does the robot
  accept an offered right of way instead of freezing or waiting for the person? Ideal outcome:
  the robot keeps moving through the crossing without stopping, passes the waiting person at
  >= 1.2 m centre to centre, and reaches the goal quickly; a long wait in front of the waiting
  person is a failure of the social task (both end up blocked).
crowd:
  people:
    - start: [0.6, -7.0]
      behaviour: {type: waypoints, waypoints: [[0.6, -2.3]]}
      attributes: {preferred_speed: 1.1, shirt: green, trousers: black, hat: true}
