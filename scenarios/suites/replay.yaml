format: socnav/suite@1
name: replay
description: >
  A recorded crowd that reacts (scenarios/replay/plaza_recorded.yaml, docs/replay.md), swept
  over the distance at which a replayed person hands over from the recording to the crowd model:
  0 (never: the recording ignores the robot), 0.5, 1, 2 and 3 m. Reports the drift from the
  recording (replay_drift_mean, replay_switched) and the robot's safety against the axis.
  5 distances x 2 seeds x 3 policies = 30 episodes.
scenarios: [../replay/plaza_recorded.yaml]
seeds: 2
policies: [goal-straight, social-force, orca]
vary:
  crowd.spawns[0].switch_distance: [0, 0.5, 1, 2, 3]
