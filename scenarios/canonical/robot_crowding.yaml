format: socnav/scenario@1
name: robot_crowding
description: >
  Francis et al. "robot crowding": curious people in a lobby notice the robot, walk up to it and
  stop around it (HuNavSim "curious" reaction: approach to 1.5 m and stop), hemming it in on its
  way across the lobby. Purpose: can the robot make its way out of a crowd that gathers around
  it, gently and without pushing through anyone, rather than freezing indefinitely or barging
  out? Ideal outcome: the robot slows and keeps its distance while people gather, then finds and
  uses a gap, keeping >= 0.45 m surface to surface, and reaches the goal well within the time
  limit with no collision.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -5], [14, -5], [14, 5], [0, 5], [0, -5]]
robot:
  start: [1.5, 0.0, 0.0]
  goal: [12.5, 0.0]
crowd:
  model: sfm
  attributes:
    radius: [0.2, 0.26]
    preferred_speed: [0.8, 1.2]
    shirt: [red, blue, green, yellow, white, black, orange, purple]
    trousers: [black, grey, blue]
    hat_probability: 0.3
  people:
    - {start: [5.0, 2.0], behaviour: stand, reaction: curious}
    - {start: [5.5, -2.2], behaviour: stand, reaction: curious}
    - {start: [7.0, 0.8], behaviour: stand, reaction: curious}
    - {start: [7.5, -1.0], behaviour: stand, reaction: curious}
    - {start: [8.5, 2.6], behaviour: stand, reaction: curious}
    - {start: [9.0, -2.8], behaviour: stand, reaction: curious}
    - start: [11.0, 3.5]
      behaviour: {type: wander, region: [[9, 1], [13, 1], [13, 4.5], [9, 4.5]]}
      reaction: curious
    - start: [11.0, -3.5]
      behaviour: {type: wander, region: [[9, -4.5], [13, -4.5], [13, -1], [9, -1]]}
      reaction: curious
time_limit: 45
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
