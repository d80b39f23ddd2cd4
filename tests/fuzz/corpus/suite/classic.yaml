format: socnav/suite@1
name: classic
description: >
  CrowdNav's circle crossing and square crossing (scenarios/classic/) with the baseline
  policies, 10 seeds each, for comparison with numbers from the CrowdNav literature.
scenarios: [../classic]
seeds: 10
policies: [goal-straight, stop]
