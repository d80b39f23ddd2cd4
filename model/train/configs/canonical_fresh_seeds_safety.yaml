format: socnav/suite@1
name: canonical-fresh-seeds-safety
description: >
  The canonical suite of `make demo` on ten other seeds (10-19), with the embedded model's
  teacher and the baseline it must beat: a second, independent look at a checkpoint
  (`socnav sweep ... --model DIR`), as MODEL.md's paired comparisons over 500 episodes use it.
  This file: the same with the safety layer on (robot.safety: evade).
scenarios: [../../../scenarios/canonical]
seeds: [10, 11, 12, 13, 14, 15, 16, 17, 18, 19]
policies: [esocialnav, goal-straight, oracle]
vary:
  robot.safety: [evade]
