extends: sidewalk_very_low.yaml
name: sidewalk_low
description: >
  SCAND/SNEI-like city sidewalk, low density (6 people on 40 m): the street of
  sidewalk_very_low with a couple walking side by side ahead of the robot at a leisurely pace,
  two people coming the other way, one waiting by the bench and one at a shop window. Purpose:
  the second step of the sidewalk density series: does the robot handle a walking pair (never
  split them), overtake slow walkers only where the walkway allows, and keep right for oncoming
  people? Ideal outcome: no collision and no pass between the two members of the pair, passes at
  >= 1.2 m centre to centre where the 3.5 m walkway allows, little time in anyone's personal
  space, goal reached in under about 45 s at moderate speed.
crowd:
  people:
    - {start: [8.0, 2.2], group: 0, attributes: {preferred_speed: 0.8}}
    - {start: [8.0, 3.0], group: 0, attributes: {preferred_speed: 0.9}}
    - start: [30.0, 3.4]
      behaviour: {type: waypoints, waypoints: [[-2.0, 3.4]]}
    - start: [37.0, 1.8]
      behaviour: {type: waypoints, waypoints: [[-2.0, 2.0]]}
    - start: [24.0, 4.8]
      heading: 1.5708
      behaviour: stand
      reaction: impassive
    - start: [20.0, 4.3]
      heading: -1.5708
      behaviour: stand
  groups:
    - {formation: walk, waypoints: [[43.0, 2.6]]}
