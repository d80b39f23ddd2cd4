format: socnav/scenario@1
name: campus_very_low
description: >
  SCAND-like campus walkway, very low density (2 people): a 6 m wide paved walkway crosses an
  open lawn, with a 4 m path crossing it at right angles in the middle, trees and lamp posts on
  the lawn, benches along the walkway and a library facade to the north. One student walks
  toward the robot, one crosses on the side path. Nothing but the trees, posts and benches is a
  barrier: people and the robot may step onto the grass. Purpose: the baseline of the campus
  density series (very low, low, medium, high) in an open, unstructured setting where lanes
  are implicit. Ideal outcome: the robot stays on the paved walkway, keeps right, passes people
  at >= 1.2 m centre to centre, yields to the crossing student at the intersection if they meet,
  and reaches the goal in about 25 s at full speed.
map:
  surface: grass
  walls:
    - points: [[6, 16], [34, 16]]   # library facade
      height: 12.0
      thickness: 0.5
  obstacles:
    - [[7.6, 5.6], [8.4, 5.6], [8.4, 6.4], [7.6, 6.4]]        # tree
    - [[13.6, -6.4], [14.4, -6.4], [14.4, -5.6], [13.6, -5.6]]  # tree
    - [[27.6, 5.6], [28.4, 5.6], [28.4, 6.4], [27.6, 6.4]]      # tree
    - [[33.6, -7.4], [34.4, -7.4], [34.4, -6.6], [33.6, -6.6]]  # tree
    - [[10.0, 3.4], [12.0, 3.4], [12.0, 3.9], [10.0, 3.9]]      # bench
    - [[28.0, -3.9], [30.0, -3.9], [30.0, -3.4], [28.0, -3.4]]  # bench
    - [[5.9, -3.5], [6.1, -3.5], [6.1, -3.3], [5.9, -3.3]]      # lamp post
    - [[25.9, 3.3], [26.1, 3.3], [26.1, 3.5], [25.9, 3.5]]      # lamp post
  regions:
    - surface: sidewalk
      polygon: [[-3, -3], [43, -3], [43, 3], [-3, 3]]
    - surface: sidewalk
      polygon: [[18, -16], [22, -16], [22, 15.8], [18, 15.8]]
robot:
  start: [4.0, -1.0, 0.0]
  goal: [28.0, -1.0]
crowd:
  model: sfm
  attributes:
    radius: [0.2, 0.27]
    height: [1.55, 1.95]
    preferred_speed: [1.0, 1.5]
    shirt: [red, blue, green, yellow, white, black, grey, orange, purple, brown]
    trousers: [black, grey, blue, brown]
    hat_probability: 0.3
    bag_probability: 0.7
  people:
    - start: [34.0, 1.2]
      behaviour: {type: waypoints, waypoints: [[-2.0, 1.2]]}
    - start: [20.6, -13.0]
      behaviour: {type: waypoints, waypoints: [[20.6, 14.5]]}
time_limit: 60
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
