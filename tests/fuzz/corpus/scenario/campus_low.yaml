extends: campus_very_low.yaml
name: campus_low
description: >
  SCAND-like campus walkway, low density (6 people): the campus of campus_very_low with a pair
  of students walking ahead of the robot, two people coming the other way, one crossing on the
  side path and one sitting-out on a bench. Purpose: the second step of the campus density
  series: does the robot keep right in an open space without marked lanes, overtake the pair
  without splitting them, and yield at the crossing? Ideal outcome: no collision, never between
  the two members of the pair, passes at >= 1.2 m centre to centre, stays on the paved
  walkway, goal reached in under about 45 s at moderate speed.
crowd:
  people:
    - {start: [6.0, -1.9], group: 0, attributes: {preferred_speed: 0.85}}
    - {start: [6.0, -1.1], group: 0, attributes: {preferred_speed: 0.9}}
    - start: [34.0, 1.2]
      behaviour: {type: waypoints, waypoints: [[-2.0, 1.2]]}
    - start: [40.0, 0.2]
      behaviour: {type: waypoints, waypoints: [[-2.0, 0.4]]}
    - start: [20.6, -13.0]
      behaviour: {type: waypoints, waypoints: [[20.6, 14.5]]}
    - start: [11.0, 3.0]
      heading: -1.5708
      behaviour: stand
      reaction: impassive
  groups:
    - {formation: walk, waypoints: [[42.0, -1.5]]}
