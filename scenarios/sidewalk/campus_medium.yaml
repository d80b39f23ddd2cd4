extends: campus_very_low.yaml
name: campus_medium
description: >
  SCAND-like campus walkway, medium density (about 14 people at a time, between lectures):
  the campus of campus_very_low with steady two-way traffic on the walkway (sources at both
  ends), students crossing on the side path in both directions, a walking pair, a conversation
  group on the walkway's edge by the library path and a few people wandering on the lawn.
  Purpose: the third step of the campus density series: can the robot flow with the traffic,
  pass the conversation group without entering its o-space, and cross the busy intersection
  without cutting off people on the side path? Ideal outcome: no collision, never inside the
  group's o-space, few entries into intimate space, no long stalls, goal reached in under
  about 50 s.
crowd:
  people:
    - {start: [8.0, -1.9], group: 0, attributes: {preferred_speed: 0.9}}
    - {start: [8.0, -1.1], group: 0, attributes: {preferred_speed: 0.95}}
    - {start: [24.5, 2.9], group: 1}
    - {start: [23.4, 2.5], group: 1}
    - {start: [24.1, 1.7], group: 1}
  groups:
    - {formation: walk, waypoints: [[42.0, -1.5]]}
    - {formation: conversation, centre: [24.0, 2.3], radius: 0.6}
  spawns:
    - type: source
      region: [[-2.5, -2.6], [-0.5, -2.6], [-0.5, 2.6], [-2.5, 2.6]]
      rate: 0.15
      max: 8
      sink: [[41, -3], [43, -3], [43, 3], [41, 3]]
    - type: source
      region: [[40.5, -2.6], [42.5, -2.6], [42.5, 2.6], [40.5, 2.6]]
      rate: 0.15
      max: 8
      sink: [[-3, -3], [-1, -3], [-1, 3], [-3, 3]]
    - type: source
      region: [[18.4, -15.6], [21.6, -15.6], [21.6, -14.0], [18.4, -14.0]]
      rate: 0.1
      max: 5
      sink: [[18, 13.5], [22, 13.5], [22, 15.5], [18, 15.5]]
    - type: source
      region: [[18.4, 12.0], [21.6, 12.0], [21.6, 14.0], [18.4, 14.0]]
      rate: 0.1
      max: 5
      sink: [[18, -16], [22, -16], [22, -14.5], [18, -14.5]]
    - region: [[2, 5], [16, 5], [16, 12], [2, 12]]
      count: 3
      behaviour: {type: wander, pause: [2, 8]}
