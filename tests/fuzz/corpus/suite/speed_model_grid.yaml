format: socnav/suite@1
name: speed_model_grid
description: >
  A full-grid sweep example: three crowd scenarios x robot top speed (3 values) x crowd model
  (SFM or ORCA) x 2 seeds x 1 policy = 36 episodes. Variation labels read
  "robot.max_speed=0.5,crowd.model=orca"; the report's heatmaps are drawn over these axes.
scenarios:
  - ../canonical/crowd_navigation.yaml
  - ../canonical/circular_crossing.yaml
  - ../canonical/perpendicular_traffic.yaml
seeds: 2
policies: [goal-straight]
vary:
  robot.max_speed: [0.5, 0.8, 1.2]
  crowd.model: [sfm, orca]
