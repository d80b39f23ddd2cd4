format: socnav/scenario@1
name: crowdnav_square_crossing
description: >
  CrowdNav (Chen et al., ICRA 2019) "square crossing", as CrowdNav's crowd_sim.py defines it:
  5 people (radius 0.3 m, preferred speed 1 m/s) start at random points in one half (left or
  right) of a 10 x 10 m square centred on the origin and walk to a random point in the other
  half, so most paths cross the robot's; the robot (radius 0.3 m, 1 m/s) goes from (0, -4) to
  (0, 4). People move with ORCA (CrowdNav's RVO2 parameters, kinematic integration) and do not
  react to the robot (CrowdNav's default invisible robot: reaction impassive). Success: within
  0.3 m of the goal in 25 s; any collision ends the episode. Purpose: CrowdNav's second standard
  test, with less symmetric, more varied encounters than circle crossing. Ideal outcome: success
  without collision in well under 25 s, few steps inside 0.2 m of a person. Positions are one
  fixed draw of CrowdNav's generator
  (Python random.Random(2020): the first seed from 2019 on that starts nobody within 1.5 m of
  the robot); the robot is a unicycle here.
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
    - start: [-2.378, -4.591]
      behaviour: {type: waypoints, waypoints: [[4.623, -2.830]]}
      reaction: impassive
    - start: [-3.463, -4.065]
      behaviour: {type: waypoints, waypoints: [[4.789, -4.737]]}
      reaction: impassive
    - start: [-2.320, -1.928]
      behaviour: {type: waypoints, waypoints: [[3.206, -0.402]]}
      reaction: impassive
    - start: [-3.082, 0.224]
      behaviour: {type: waypoints, waypoints: [[3.382, 2.339]]}
      reaction: impassive
    - start: [-4.385, 4.111]
      behaviour: {type: waypoints, waypoints: [[4.214, 2.254]]}
      reaction: impassive
time_limit: 25
physics_dt: 0.05
decision_period: 0.25
stop_on_collision: true
policy:
  name: goal-straight
