extends: sidewalk_very_low.yaml
name: sidewalk_medium
description: >
  SCAND/SNEI-like city sidewalk, medium density (about 14 people on 40 m at a time): the street
  of sidewalk_very_low with continuous two-way foot traffic (sources at both ends of the block,
  one person every 5-7 s each way), a walking pair, a three-person conversation group standing
  near the shop fronts, and people waiting at the kerb and at a window. Purpose: the third step
  of the sidewalk density series: can the robot flow with ordinary street traffic, keep right,
  and go around a standing group rather than through it? Ideal outcome: no collision, never
  inside the group's o-space, few entries into intimate space (< 0.45 m surface to surface),
  progress without long stalls, goal reached in under about 50 s.
crowd:
  people:
    - {start: [10.0, 2.2], group: 0, attributes: {preferred_speed: 0.9}}
    - {start: [10.0, 3.0], group: 0, attributes: {preferred_speed: 1.0}}
    - {start: [16.0, 4.6], group: 1}
    - {start: [14.9, 4.3], group: 1}
    - {start: [15.6, 3.5], group: 1}
    - start: [27.0, 1.4]
      heading: -1.5708
      behaviour: stand
    - start: [24.0, 4.8]
      heading: 1.5708
      behaviour: stand
      reaction: impassive
  groups:
    - {formation: walk, waypoints: [[43.0, 2.6]]}
    - {formation: conversation, centre: [15.5, 4.1], radius: 0.6}
  spawns:
    - type: source
      region: [[-3.5, 1.3], [-1.0, 1.3], [-1.0, 4.3], [-3.5, 4.3]]
      rate: 0.16
      max: 8
      sink: [[41.5, 1.0], [44, 1.0], [44, 5.0], [41.5, 5.0]]
    - type: source
      region: [[41.0, 1.3], [43.5, 1.3], [43.5, 4.3], [41.0, 4.3]]
      rate: 0.18
      max: 8
      sink: [[-4, 1.0], [-1.5, 1.0], [-1.5, 5.0], [-4, 5.0]]
