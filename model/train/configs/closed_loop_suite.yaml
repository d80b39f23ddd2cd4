format: socnav/suite@1
name: esocialnav-closed-loop
description: >
  The 25 canonical Francis et al. scenarios, one seed each, with the embedded E-SocialNav model
  beside the classical baselines and the oracle teacher: the closed-loop rows of
  model/weights/esocialnav-tiny/MODEL.md.
scenarios: [../../../scenarios/canonical]
seeds: 1
policies: [esocialnav, oracle, social-force, orca, goal-straight, stop]
