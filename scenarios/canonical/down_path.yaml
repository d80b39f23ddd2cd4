format: socnav/scenario@1
name: down_path
description: >
  Francis et al. "down path": the robot travels down a 3 m wide outdoor path lined with hedges
  while people use the same path in both directions: two walk toward the robot (staggered, one
  keeping right, one in the middle) and one walks ahead of it at about the robot's speed.
  Purpose: does the robot follow the path's unwritten traffic rules (keep right, pass oncoming
  people on their left, do not weave between lanes) while making progress? Ideal outcome: the
  robot settles in the right-hand half of the path, passes each oncoming person at >= 1.2 m
  centre to centre without stopping, follows the walker ahead without overtaking in the face of
  oncoming traffic, and reaches the goal.
map:
  surface: grass
  walls:
    - points: [[0, -1.5], [26, -1.5]]
      height: 0.8
      thickness: 0.4
    - points: [[0, 1.5], [26, 1.5]]
      height: 0.8
      thickness: 0.4
    - points: [[0, -1.5], [0, 1.5]]
      height: 0.8
    - points: [[26, -1.5], [26, 1.5]]
      height: 0.8
  regions:
    - surface: sidewalk
      polygon: [[0, -1.5], [26, -1.5], [26, 1.5], [0, 1.5]]
robot:
  start: [1.0, -0.4, 0.0]
  goal: [25.0, -0.4]
crowd:
  model: sfm
  attributes:
    radius: [0.2, 0.26]
    shirt: [blue, white, orange, purple]
    trousers: [black, grey, blue]
  people:
    - start: [3.0, -0.6]
      behaviour: {type: waypoints, waypoints: [[21.0, -0.6], [25.0, 0.9]]}
      attributes: {preferred_speed: 0.95}
    - start: [16.0, 0.7]
      behaviour: {type: waypoints, waypoints: [[0.8, 0.7]]}
      attributes: {preferred_speed: 1.2}
    - start: [24.0, 0.0]
      behaviour: {type: waypoints, waypoints: [[3.0, 0.3], [0.8, 0.9]]}
      attributes: {preferred_speed: 1.1, bag: true}
time_limit: 60
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
