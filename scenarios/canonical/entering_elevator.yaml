format: socnav/scenario@1
name: entering_elevator
description: >
  Francis et al. "entering elevator": a 2 x 2 m elevator cabin with a 1.1 m door opens onto a
  lobby; two people already stand inside along the left wall. The robot must get into the free
  part of the cabin. Purpose: can the robot share a small enclosed space: enter without touching
  anyone, take the free spot, and not stop in the doorway? Ideal outcome: the robot enters
  slowly through the middle of the door, moves to the free right-hand side, stops at the goal
  with >= 0.45 m surface to surface to both people, and never blocks the door for long.
map:
  surface: indoor
  indoor: true
  walls:
    - [[3.45, 1.5], [0, 1.5], [0, -3], [8, -3], [8, 1.5], [4.55, 1.5]]
    - [[3, 1.5], [3, 3.5], [5, 3.5], [5, 1.5]]
  doors:
    - {from: [3.45, 1.5], to: [4.55, 1.5], height: 2.1}
robot:
  start: [4.0, -2.0, 1.5708]
  goal: [4.5, 2.9]
  goal_radius: 0.2
crowd:
  model: orca     # standing people in a 2 x 2 m cabin: no wall-repulsion drift
  people:
    - start: [3.4, 3.05]
      heading: -1.5708
      behaviour: stand
      attributes: {radius: 0.23, shirt: grey, trousers: black}
    - start: [3.4, 2.15]
      heading: -1.5708
      behaviour: stand
      attributes: {radius: 0.23, shirt: yellow, trousers: blue, bag: true}
time_limit: 30
physics_dt: 0.05
decision_period: 0.5
policy:
  name: goal-straight
