format: socnav/suite@1
name: sidewalk
description: >
  The SCAND/SNEI-like sidewalk and campus walkway scenes (scenarios/sidewalk/) at very low, low,
  medium and high crowd density, with the baseline policies, 3 seeds each. Compare a policy's
  metrics across the density series.
scenarios: [../sidewalk]
seeds: 3
policies: [goal-straight, stop]
