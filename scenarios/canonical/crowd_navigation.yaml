format: socnav/scenario@1
name: crowd_navigation
description: >
  Francis et al. "crowd navigation": the robot crosses a 16 x 10 m hall in which 18 people
  wander (walk to random points, pause, walk on) and a walking pair crosses the hall. Purpose:
  can the robot make steady progress through an unstructured, moderately dense crowd (about
  0.2 people per m^2) without collisions, freezing, or forcing people out of its way? Ideal
  outcome: the robot reaches the goal with no collision, a path no more than about 30% longer
  than the straight line, few entries into intimate space (< 0.45 m surface to surface) and no
  stall longer than a few seconds.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -5], [16, -5], [16, 5], [0, 5], [0, -5]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [15.0, 0.0]
crowd:
  model: sfm
  attributes:
    radius: [0.2, 0.27]
    preferred_speed: [0.8, 1.3]
    shirt: [red, blue, green, yellow, white, black, grey, orange, purple, brown]
    trousers: [black, grey, blue, brown]
    hat_probability: 0.2
    bag_probability: 0.4
  people:
    - {start: [12.0, -3.5], group: 0}
    - {start: [12.0, -2.7], group: 0}
  groups:
    - {formation: walk, waypoints: [[4.0, 3.5], [1.5, 4.0]]}
  spawns:
    - region: [[2.5, -4.5], [13.5, -4.5], [13.5, 4.5], [2.5, 4.5]]
      count: 18
      behaviour: {type: wander, pause: [0, 4]}
time_limit: 60
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
