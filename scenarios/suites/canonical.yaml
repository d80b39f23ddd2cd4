format: socnav/suite@1
name: canonical
description: >
  The 25 canonical Francis et al. scenarios (scenarios/canonical/) with every baseline policy,
  3 seeds each; what `make demo` runs.
scenarios: [../canonical]
seeds: 3
policies: [goal-straight, stop]
