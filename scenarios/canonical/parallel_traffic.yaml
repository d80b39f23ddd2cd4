format: socnav/scenario@1
name: parallel_traffic
description: >
  Francis et al. "parallel traffic": a 30 m long, 5 m wide concourse with two-way pedestrian
  flow: people circulate on a loop, walking east in the southern lane and west in the northern
  lane (right-hand traffic); the robot travels east. Purpose: does the robot join the flow going
  its way (southern lane, matching the walkers' speed) instead of fighting the oncoming lane or
  weaving? Ideal outcome: the robot stays in the southern lane, moves with the flow without
  tailgating (>= 1.2 m centre to centre behind walkers), passes slower walkers only when the
  lane allows, and reaches the goal with no collision.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -2.5], [30, -2.5], [30, 2.5], [0, 2.5], [0, -2.5]]
robot:
  start: [4.0, -1.2, 0.0]
  goal: [26.0, -1.2]
crowd:
  model: sfm
  attributes:
    radius: [0.2, 0.26]
    preferred_speed: [0.9, 1.3]
    shirt: [red, blue, green, white, black, grey, orange]
    trousers: [black, grey, blue]
    bag_probability: 0.4
  spawns:
    - region: [[5, -2.2], [26, -2.2], [26, -0.4], [5, -0.4]]
      count: 5
      behaviour:
        type: waypoints
        waypoints: [[29.0, -1.3], [29.0, 1.3], [1.0, 1.3], [1.0, -1.3]]
        loop: true
    - region: [[3, 0.4], [26, 0.4], [26, 2.2], [3, 2.2]]
      count: 6
      behaviour:
        type: waypoints
        waypoints: [[1.0, 1.3], [1.0, -1.3], [29.0, -1.3], [29.0, 1.3]]
        loop: true
time_limit: 60
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
