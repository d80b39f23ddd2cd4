format: socnav/suite@1
name: canonical-fresh-seeds
description: >
  The canonical suite of `make demo` on ten other seeds (10-19), with the embedded model's
  teacher and the baseline it must beat: a second, independent look at a checkpoint
  (`socnav sweep ... --model DIR`), as MODEL.md's paired comparisons over 500 episodes use it.
  canonical_fresh_seeds_safety.yaml is the same with the robot's safety layer.
scenarios: [../../../scenarios/canonical]
seeds: [10, 11, 12, 13, 14, 15, 16, 17, 18, 19]
policies: [esocialnav, goal-straight, oracle]
