format: socnav/scenario@1
name: join_group
description: >
  Francis et al. "join group": three people talk in a standing F-formation (o-space radius 1 m)
  in a hall, leaving a gap on the side facing the robot; the robot's goal is that gap. Purpose:
  can the robot join a conversation group the way a person would: approach from the open side
  in view of the members, stop at the edge of the o-space, and never cut through it? Ideal
  outcome: the robot approaches through the gap at decreasing speed, stops at the goal on the
  circle (about 1 m from the centre, >= 0.45 m surface to surface from each member), and never
  enters the o-space (the circle of 1 m around the group centre).
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -4], [12, -4], [12, 4], [0, 4], [0, -4]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [5.0, 0.0]
  goal_radius: 0.25
crowd:
  model: sfm
  people:
    - {start: [7.0, 0.0], group: 0, attributes: {shirt: red, trousers: black}}
    - {start: [6.0, 1.0], group: 0, attributes: {shirt: blue, trousers: grey}}
    - {start: [6.0, -1.0], group: 0, attributes: {shirt: green, trousers: black, hat: true}}
  groups:
    - {formation: conversation, centre: [6.0, 0.0], radius: 1.0}
time_limit: 30
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
