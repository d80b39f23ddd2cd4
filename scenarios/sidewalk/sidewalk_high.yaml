extends: sidewalk_very_low.yaml
name: sidewalk_high
description: >
  SCAND/SNEI-like city sidewalk, high density (about 30 people on 40 m at a time, rush hour):
  the street of sidewalk_very_low with heavy two-way foot traffic from both ends of the block
  (about one person every 2.5 s each way), a dozen people already walking the block, two walking
  pairs, a conversation group and people standing at the kerb and the shop fronts. Purpose: the
  hardest step of the sidewalk density series: can the robot still make progress in a dense,
  mostly oncoming crowd without collisions, by joining the flow going its way instead of
  cutting across it? Ideal outcome: no collision, no pass through a pair or group, intimate
  space entries kept rare, steady progress (few stalls over 3 s); reaching the goal within the
  time limit is expected but slower than at lower densities.
crowd:
  people:
    - {start: [7.0, 2.2], group: 0, attributes: {preferred_speed: 0.9}}
    - {start: [7.0, 3.0], group: 0, attributes: {preferred_speed: 1.0}}
    - {start: [33.0, 3.0], group: 1}
    - {start: [33.0, 3.8], group: 1}
    - {start: [23.0, 4.6], group: 2}
    - {start: [21.9, 4.2], group: 2}
    - {start: [22.6, 3.5], group: 2}
    - start: [27.0, 1.4]
      heading: -1.5708
      behaviour: stand
    - start: [12.0, 4.8]
      heading: 1.5708
      behaviour: stand
      reaction: impassive
  groups:
    - {formation: walk, waypoints: [[43.0, 2.6]]}
    - {formation: walk, waypoints: [[-3.0, 3.4]]}
    - {formation: conversation, centre: [22.5, 4.1], radius: 0.6}
  spawns:
    - region: [[6.0, 1.3], [38.0, 1.3], [38.0, 2.6], [6.0, 2.6]]
      count: 6
      behaviour: {type: waypoints, waypoints: [[43.0, 1.9]]}
    - region: [[6.0, 3.0], [38.0, 3.0], [38.0, 4.3], [6.0, 4.3]]
      count: 6
      behaviour: {type: waypoints, waypoints: [[-3.0, 3.6]]}
    - type: source
      region: [[-3.5, 1.3], [-1.0, 1.3], [-1.0, 4.3], [-3.5, 4.3]]
      rate: 0.4
      max: 14
      sink: [[41.5, 1.0], [44, 1.0], [44, 5.0], [41.5, 5.0]]
    - type: source
      region: [[41.0, 1.3], [43.5, 1.3], [43.5, 4.3], [41.0, 4.3]]
      rate: 0.4
      max: 14
      sink: [[-4, 1.0], [-1.5, 1.0], [-1.5, 5.0], [-4, 5.0]]
