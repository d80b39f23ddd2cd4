format: socnav/suite@1
name: latency
description: >
  The canonical scenarios with each decision delayed on the simulation clock by 0, 0.2, 0.5 and
  1.0 s (policy.latency, docs/scenario-format.md): how much of a policy's score survives when the
  robot acts on frames as old as a real model's answer time. 25 scenarios x 4 latencies x
  2 seeds x 3 policies = 600 episodes.
scenarios: [../canonical]
seeds: 2
policies: [goal-straight, oracle, esocialnav]
vary:
  policy.latency: [0, 0.2, 0.5, 1.0]
