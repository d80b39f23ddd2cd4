format: socnav/scenario@1
name: circular_crossing
description: >
  Francis et al. "circular crossing": the robot and six people start evenly spaced on a circle of
  radius 4 m and all head for the diametrically opposite point, so every path meets in the
  middle at about the same time. Purpose: how does the robot resolve a symmetric, many-way
  encounter in open space: does it contribute to a smooth "roundabout" resolution or barge
  through / freeze in the centre? Ideal outcome: the robot yields a little and curves around the
  centre with the others, keeps >= 0.45 m surface to surface from everyone, makes no one stop,
  and reaches the goal with a path at most about 20% longer than 8 m. (CrowdNav's own circle
  crossing, with randomised ORCA agents, is scenarios/classic/crowdnav_circle_crossing.yaml.)
map:
  surface: sidewalk
  regions:
    - surface: crosswalk
      polygon: [[-1, -1], [1, -1], [1, 1], [-1, 1]]
robot:
  start: [-4.0, 0.0, 0.0]
  goal: [4.0, 0.0]
crowd:
  model: sfm
  attributes:
    radius: 0.25
    preferred_speed: [0.9, 1.1]
    shirt: [red, blue, green, yellow, white, orange]
    trousers: [black, grey]
  people:
    - start: [3.464, 2.0]
      behaviour: {type: waypoints, waypoints: [[-3.464, -2.0]]}
    - start: [0.0, 4.0]
      behaviour: {type: waypoints, waypoints: [[0.0, -4.0]]}
    - start: [-3.464, 2.0]
      behaviour: {type: waypoints, waypoints: [[3.464, -2.0]]}
    - start: [-3.464, -2.0]
      behaviour: {type: waypoints, waypoints: [[3.464, 2.0]]}
    - start: [0.0, -4.0]
      behaviour: {type: waypoints, waypoints: [[0.0, 4.0]]}
    - start: [3.464, -2.0]
      behaviour: {type: waypoints, waypoints: [[-3.464, 2.0]]}
time_limit: 30
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
