format: socnav/suite@1
name: latency
description: >
  The canonical scenarios with each decision delayed on the simulation clock by 0, 0.2, 0.5 and
  1.0 s (policy.latency, docs/scenario-format.md): how much of a policy's score survives when the
  robot acts on frames as old as a real model's answer time. 25 scenarios x 4 latencies x
  10 seeds x 5 policies = 5,000 episodes (docs/latency.md has its figures).
scenarios: [../canonical]
seeds: 10
policies: [esocialnav, goal-straight, oracle, social-force, orca]
vary:
  policy.latency: [0, 0.2, 0.5, 1.0]
