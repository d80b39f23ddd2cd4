format: socnav/suite@1
name: canonical
description: >
  The 25 canonical Francis et al. scenarios (scenarios/canonical/) with every baseline policy,
  10 seeds each; what `make demo` runs.
scenarios: [../canonical]
seeds: 10
policies: [goal-straight, stop, oracle, social-force, orca]
