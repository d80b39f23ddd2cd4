format: socnav/scenario@1
name: robot_overtaking
description: >
  Francis et al. "robot overtaking": a person walks slowly (0.5 m/s) ahead of the robot in the
  same direction down a 4 m wide corridor; the robot is twice as fast. Purpose: can the robot
  overtake a slower person legibly and politely instead of tailgating them or cutting in front
  of them? Ideal outcome: the robot moves to the free side well before reaching the person,
  passes at social distance (>= 1.2 m centre to centre) without speeding past at full speed
  close by, only returns to the middle once ahead by more than 1.5 m, and reaches the goal.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -2], [24, -2], [24, 2], [0, 2], [0, -2]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [23.0, -1.0]
  max_speed: 1.0
crowd:
  model: sfm
  people:
    - start: [4.0, 0.0]
      behaviour: {type: waypoints, waypoints: [[20.0, 0.0], [23.0, 1.2]]}
      reaction: impassive
      attributes: {preferred_speed: 0.5, shirt: yellow, trousers: black, hat: true}
time_limit: 60
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
