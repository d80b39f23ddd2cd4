format: socnav/scenario@1
name: plaza_recorded
description: >
  A recorded crowd that reacts (docs/replay.md): 14 people replay plaza_tracks.txt, a synthetic
  recording in the ETH/UCY layout (frames 10 apart at 0.4 s, so frame_period 0.04 s per frame
  unit), while the robot crosses the plaza through them. Each person keeps the recording exactly
  until the robot comes within switch_distance (or a collision is switch_ttc away), then walks
  on under the ORCA model toward their recorded exit. Purpose: how far does the robot
  push a real crowd off its recorded paths (replay_drift_mean, replay_switched), and does it
  reach the goal without collisions? Ideal outcome: the goal within 25 s, no collision, and
  little drift: few people need to leave their recording for the robot.
map:
  surface: sidewalk
  walls:
    - [[-10, -7], [10, -7], [10, 7], [-10, 7], [-10, -7]]
robot:
  start: [-8.0, 0.0, 0.0]
  goal: [8.0, 0.0]
crowd:
  model: orca
  spawns:
    - type: replay
      file: plaza_tracks.txt
      frame_period: 0.04
      switch_distance: 1.5
      switch_ttc: 0
time_limit: 40
physics_dt: 0.05
decision_period: 0.5
stop_on_collision: false
policy:
  name: goal-straight
