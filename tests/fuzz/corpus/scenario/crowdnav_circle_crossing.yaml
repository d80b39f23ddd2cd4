format: socnav/scenario@1
name: crowdnav_circle_crossing
description: >
  CrowdNav (Chen et al., ICRA 2019) "circle crossing", as CrowdNav's crowd_sim.py defines it:
  5 people (radius 0.3 m, preferred speed 1 m/s) start on a circle of radius 4 m around the
  origin, each position perturbed by up to +-0.5 m, and walk to the antipodal point of their
  start; the robot (radius 0.3 m, 1 m/s) goes from (0, -4) to (0, 4). People move with ORCA
  (RVO2 parameters of CrowdNav: neighbour distance 10 m, 10 neighbours, time horizons 5 s,
  kinematic integration) and do not react to the robot (CrowdNav's default invisible robot:
  reaction impassive). Success: within 0.3 m of the goal in 25 s; any collision ends the
  episode. Purpose: the standard benchmark of crowd-aware RL navigation, for comparing numbers
  with the CrowdNav literature. Ideal outcome: success without collision in well under 25 s
  (CrowdNav reports about 10-11 s for good policies) with few steps inside 0.2 m of a person
  (CrowdNav's discomfort distance). Start/goal positions are one fixed draw of CrowdNav's
  generator
  (Python random.Random(2020): the first seed from 2019 on that starts nobody within 1.5 m of
  the robot); the robot is a unicycle here, CrowdNav's default is holonomic.
robot:
  start: [0.0, -4.0, 1.5708]
  goal: [0.0, 4.0]
  goal_radius: 0.3
  radius: 0.3
  max_speed: 1.0
crowd:
  model:
    type: orca
    neighbor_dist: 10
    max_neighbors: 10
    time_horizon: 5
    time_horizon_obst: 5
    radius: 0.3
    max_speed: 1.0
    kinematic: true
  attributes:
    radius: 0.3
    preferred_speed: 1.0
    shirt: [red, blue, green, yellow, orange]
    trousers: [black, grey]
  people:
    - start: [-3.247, -2.464]
      behaviour: {type: waypoints, waypoints: [[3.247, 2.464]]}
      reaction: impassive
    - start: [3.744, -0.905]
      behaviour: {type: waypoints, waypoints: [[-3.744, 0.905]]}
      reaction: impassive
    - start: [-3.738, -1.109]
      behaviour: {type: waypoints, waypoints: [[3.738, 1.109]]}
      reaction: impassive
    - start: [-0.041, 4.162]
      behaviour: {type: waypoints, waypoints: [[0.041, -4.162]]}
      reaction: impassive
    - start: [-1.934, -3.133]
      behaviour: {type: waypoints, waypoints: [[1.934, 3.133]]}
      reaction: impassive
time_limit: 25
physics_dt: 0.05
decision_period: 0.25
stop_on_collision: true
policy:
  name: goal-straight
