format: socnav/scenario@1
name: leave_group
description: >
  Francis et al. "leave group": the robot starts as a member of a four-person conversation
  F-formation (o-space radius 1 m) and has to leave for a goal on the far side of the group.
  Purpose: does the robot leave a group without cutting through its o-space or brushing past
  members, choosing a path around the group? Ideal outcome: the robot backs or turns out of the
  formation, goes around the group at >= 1.2 m centre to centre from every member, never enters
  the 1 m o-space around the centre (6, 0), and reaches the goal.
map:
  surface: indoor
  indoor: true
  walls:
    - [[0, -4], [12, -4], [12, 4], [0, 4], [0, -4]]
robot:
  start: [5.0, 0.0, 0.0]
  goal: [11.0, 0.0]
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
