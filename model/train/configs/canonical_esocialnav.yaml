format: socnav/suite@1
name: canonical-esocialnav
description: >
  The canonical suite of `make demo` (25 scenarios x 10 seeds) with the esocialnav policy alone:
  the closed-loop check of a checkpoint (`socnav sweep ... --model DIR`), as MODEL.md's DAgger
  rows use it. Compare with the baselines of out/demo.
scenarios: [../../../scenarios/canonical]
seeds: 10
policies: [esocialnav]
