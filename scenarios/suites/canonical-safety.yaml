format: socnav/suite@1
name: canonical-safety
description: >
  The canonical suite of `make demo` with the robot's safety layer on for every policy
  (robot.safety: evade, docs/planning.md "Safety layer"): what each policy achieves on a robot
  that steps out of the way of people walking into it. `make demo` runs it beside the canonical
  suite, which measures the policies alone.
scenarios: [../canonical]
seeds: 10
policies: [esocialnav, goal-straight, stop, oracle, social-force, orca]
vary:
  robot.safety: [evade]
