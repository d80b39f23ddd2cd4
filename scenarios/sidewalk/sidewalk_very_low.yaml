format: socnav/scenario@1
name: sidewalk_very_low
description: >
  SCAND/SNEI-like city sidewalk, very low density (2 people on 40 m): a 3.5 m walkway between a
  tree strip with a kerb to the road (south) and shop fronts (north), with trees, a bin, lamp
  posts and a bench. One person walks toward the robot, one stands at a shop window. This is
  the egocentric street scene E-SocialNav was trained on, at its easiest. Purpose: the baseline
  of the sidewalk density series (very low, low, medium, high): does the robot travel the
  sidewalk efficiently and keep to its right-hand side when it meets a single person? Ideal
  outcome: near straight-line progress at full speed on the walkway (never on the tree strip or
  in the road), passing the oncoming person on their left at >= 1.2 m centre to centre and the
  standing person without entering their personal space (0.45-1.2 m), goal reached in
  about 25 s at full speed.
map:
  surface: sidewalk
  walls:
    - points: [[-4, 0], [44, 0]]      # kerb: low, but people and the robot do not step over it
      height: 0.15
      thickness: 0.2
    - points: [[-4, 5.5], [44, 5.5]]  # shop fronts
      height: 8.0
      thickness: 0.3
  obstacles:
    - [[5.7, 0.2], [6.3, 0.2], [6.3, 0.8], [5.7, 0.8]]      # tree
    - [[15.7, 0.2], [16.3, 0.2], [16.3, 0.8], [15.7, 0.8]]  # tree
    - [[25.7, 0.2], [26.3, 0.2], [26.3, 0.8], [25.7, 0.8]]  # tree
    - [[35.7, 0.2], [36.3, 0.2], [36.3, 0.8], [35.7, 0.8]]  # tree
    - [[12.8, 0.3], [13.2, 0.3], [13.2, 0.7], [12.8, 0.7]]  # bin
    - [[10.9, 0.4], [11.1, 0.4], [11.1, 0.6], [10.9, 0.6]]  # lamp post
    - [[30.9, 0.4], [31.1, 0.4], [31.1, 0.6], [30.9, 0.6]]  # lamp post
    - [[19.0, 4.8], [21.0, 4.8], [21.0, 5.3], [19.0, 5.3]]  # bench against the shop front
  doors:
    - {from: [9.4, 5.5], to: [10.6, 5.5], height: 2.3}      # shop doors (frames on the facade)
    - {from: [29.4, 5.5], to: [30.6, 5.5], height: 2.3}
  regions:
    - surface: road
      polygon: [[-4, -8], [44, -8], [44, 0], [-4, 0]]
    - surface: grass
      polygon: [[-4, 0], [44, 0], [44, 1], [-4, 1]]
robot:
  start: [4.0, 2.5, 0.0]
  goal: [28.0, 2.5]
  goal_radius: 0.3
crowd:
  model: sfm
  attributes:
    radius: [0.2, 0.28]
    height: [1.5, 1.95]
    preferred_speed: [0.9, 1.5]
    shirt: [red, blue, green, yellow, white, black, grey, orange, purple, brown]
    trousers: [black, grey, blue, brown]
    hat_probability: 0.25
    bag_probability: 0.45
  people:
    - start: [30.0, 3.4]
      behaviour: {type: waypoints, waypoints: [[-2.0, 3.4]]}
    - start: [24.0, 4.8]
      heading: 1.5708
      behaviour: stand
      reaction: impassive
time_limit: 60
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
