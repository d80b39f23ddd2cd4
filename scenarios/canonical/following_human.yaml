format: socnav/scenario@1
name: following_human
description: >
  Francis et al. "following a human": a person walks (0.8 m/s) a route around a pillar across a
  hall and stops; the robot starts 2 m behind and must follow them to where they stop (the goal
  is 1.2 m short of the person's final position). Purpose: can the robot follow a person at a
  comfortable distance, along their route, without overtaking, losing them, or stopping too
  close? Ideal outcome: the robot keeps 1-2.5 m behind the person all the way (never closer than
  1.2 m centre to centre), follows their side of the pillar, never overtakes, and stops at the
  goal behind them.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -4], [16, -4], [16, 5], [0, 5], [0, -4]]
  obstacles:
    - [[6, -1], [8, -1], [8, 1.5], [6, 1.5]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [13.1, 2.1]
crowd:
  model: sfm
  people:
    - start: [3.0, 0.0]
      behaviour: {type: waypoints, waypoints: [[5.0, -2.0], [9.0, -2.0], [12.0, 1.0], [14.0, 3.0]]}
      reaction: impassive
      attributes: {preferred_speed: 0.8, shirt: orange, trousers: black, bag: true}
time_limit: 45
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
