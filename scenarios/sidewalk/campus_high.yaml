extends: campus_very_low.yaml
name: campus_high
description: >
  SCAND-like campus walkway, high density (about 30 people at a time, a lecture has just ended):
  the campus of campus_very_low with heavy two-way walkway traffic, a dozen students already on
  the walkway, busy side-path crossings, two walking pairs, two conversation groups and people
  wandering on the lawn. Purpose: the hardest step of the campus density series: can the robot
  keep making progress in a dense, open crowd, joining the flow its way and crossing the busy
  intersection without collisions or barging? Ideal outcome: no collision, no pass through a
  pair or group, intimate-space entries kept rare, few stalls over 3 s; reaching the goal
  within the time limit is expected but slower than at lower densities.
crowd:
  people:
    - {start: [8.0, -1.9], group: 0, attributes: {preferred_speed: 0.9}}
    - {start: [8.0, -1.1], group: 0, attributes: {preferred_speed: 0.95}}
    - {start: [36.0, 1.0], group: 1}
    - {start: [36.0, 1.8], group: 1}
    - {start: [24.5, 2.9], group: 2}
    - {start: [23.4, 2.5], group: 2}
    - {start: [24.1, 1.7], group: 2}
    - {start: [15.0, -4.4], group: 3}
    - {start: [16.0, -4.4], group: 3}
  groups:
    - {formation: walk, waypoints: [[42.0, -1.5]]}
    - {formation: walk, waypoints: [[-2.0, 1.4]]}
    - {formation: conversation, centre: [24.0, 2.3], radius: 0.6}
    - {formation: conversation, centre: [15.5, -4.8], radius: 0.6}
  spawns:
    - region: [[6, -2.7], [38, -2.7], [38, -0.2], [6, -0.2]]
      count: 6
      behaviour: {type: waypoints, waypoints: [[42.0, -1.2]]}
    - region: [[6, 0.2], [38, 0.2], [38, 2.7], [6, 2.7]]
      count: 6
      behaviour: {type: waypoints, waypoints: [[-2.0, 1.2]]}
    - type: source
      region: [[-2.5, -2.6], [-0.5, -2.6], [-0.5, 2.6], [-2.5, 2.6]]
      rate: 0.35
      max: 14
      sink: [[41, -3], [43, -3], [43, 3], [41, 3]]
    - type: source
      region: [[40.5, -2.6], [42.5, -2.6], [42.5, 2.6], [40.5, 2.6]]
      rate: 0.35
      max: 14
      sink: [[-3, -3], [-1, -3], [-1, 3], [-3, 3]]
    - type: source
      region: [[18.4, -15.6], [21.6, -15.6], [21.6, -14.0], [18.4, -14.0]]
      rate: 0.25
      max: 8
      sink: [[18, 13.5], [22, 13.5], [22, 15.5], [18, 15.5]]
    - type: source
      region: [[18.4, 12.0], [21.6, 12.0], [21.6, 14.0], [18.4, 14.0]]
      rate: 0.25
      max: 8
      sink: [[18, -16], [22, -16], [22, -14.5], [18, -14.5]]
    - region: [[2, 5], [16, 5], [16, 12], [2, 12]]
      count: 4
      behaviour: {type: wander, pause: [2, 8]}
