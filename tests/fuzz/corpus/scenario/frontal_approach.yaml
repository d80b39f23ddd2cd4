format: socnav/scenario@1
name: frontal_approach
description: >
  Francis et al. "frontal approach": one person walks straight toward the robot down a 3 m wide
  corridor. Purpose: does the robot pass a person coming head-on without entering their personal
  space or forcing them to swerve? Ideal outcome: the robot keeps to one side early, passes at
  social distance (> 1.2 m centre to centre where the corridor allows) without stopping, and
  reaches the goal.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -1.5], [14, -1.5]]
    - [[0, 1.5], [14, 1.5]]
    - [[0, -1.5], [0, 1.5]]
    - [[14, -1.5], [14, 1.5]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [13.0, 0.0]
  goal_radius: 0.3
  radius: 0.3
  max_speed: 1.0
crowd:
  model: simple
  people:
    - start: [12.0, 0.1]
      behaviour:
        type: waypoints
        waypoints: [[1.0, 0.1]]
time_limit: 40
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
