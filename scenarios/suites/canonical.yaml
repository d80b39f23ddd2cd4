format: socnav/suite@1
name: canonical
description: >
  The canonical Francis et al. scenarios with every baseline policy; what `make demo` runs.
scenarios: [../canonical]
seeds: 3
policies: [goal-straight, stop]
