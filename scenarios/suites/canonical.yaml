format: socnav/suite@1
name: canonical
description: >
  The 25 canonical Francis et al. scenarios (scenarios/canonical/) with the embedded E-SocialNav
  model (model/weights/esocialnav-tiny/) beside every baseline policy, 10 seeds each; what
  `make demo` runs.
scenarios: [../canonical]
seeds: 10
policies: [esocialnav, goal-straight, stop, oracle, social-force, orca]
