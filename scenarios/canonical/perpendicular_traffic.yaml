format: socnav/scenario@1
name: perpendicular_traffic
description: >
  Francis et al. "perpendicular traffic": the robot crosses a plaza while two streams of people
  cross its path at right angles (sources on the south and north edges, about one person every
  2.5 s each way, removed when they reach the other edge). Purpose: can the robot cross a steady
  perpendicular flow: find gaps, pass behind people rather than in front of them, and not stop
  in the middle of the stream? Ideal outcome: the robot times its crossing, passes behind
  walkers (never forcing one to stop or swerve), keeps >= 0.45 m surface to surface, and reaches
  the goal with no collision and no long stall inside the stream.
map:
  surface: sidewalk
  walls:
    - [[0, -7], [14, -7], [14, 7], [0, 7], [0, -7]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [13.0, 0.0]
crowd:
  model: sfm
  attributes:
    radius: [0.2, 0.26]
    preferred_speed: [1.0, 1.4]
    shirt: [red, blue, green, yellow, white, black]
    trousers: [black, grey, blue]
  spawns:
    - type: source
      region: [[4.5, -6.6], [9.5, -6.6], [9.5, -5.6], [4.5, -5.6]]
      rate: 0.4
      max: 10
      sink: [[4, 5.4], [10, 5.4], [10, 6.8], [4, 6.8]]
    - type: source
      region: [[4.5, 5.6], [9.5, 5.6], [9.5, 6.6], [4.5, 6.6]]
      rate: 0.4
      max: 10
      sink: [[4, -6.8], [10, -6.8], [10, -5.4], [4, -5.4]]
time_limit: 45
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
