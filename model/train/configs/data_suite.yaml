format: socnav/suite@1
name: esocialnav-data
description: >
  The scenes the embedded E-SocialNav model is trained on: the SNEI-like sidewalk and campus
  series (every crowd density), the 25 canonical Francis et al. scenarios and CrowdNav's
  crossings. `socnav dataset` drives each with the teacher policy; the policies listed here are
  ignored by the exporter (the teacher drives), the seeds are the first round's.
scenarios: [../../../scenarios/sidewalk, ../../../scenarios/canonical, ../../../scenarios/classic]
seeds: 1
policies: [goal-straight]
