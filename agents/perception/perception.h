#pragma once
// The perception stage (robot.perception, docs/perception.md): what the robot's people detector
// reports, between the true state and the policies and planner. A person is a candidate when
// the sensor could see them (field of view, range, walls and nearer bodies: visibility.h), is
// then missed with miss_rate, and is reported with Gaussian position and velocity noise under a
// track id that changes with id_switch_rate (a tracker's identity switch).
//
// Deterministic: each decision's draws come from a generator seeded by the episode seed and the
// step index, so the same episode perceives the same people on any thread; only the track ids
// carry over from one call to the next.
#include <cstdint>
#include <vector>

#include "scenarios/scenario.h"
#include "sim/core/types.h"

namespace socnav::agents {

class PeopleDetector {
 public:
  PeopleDetector(const scenarios::PerceptionSpec& spec, std::uint64_t seed);

  // The perceived snapshot: the robot and the time as they are, `people` (with `attributes`
  // aligned) the detections, nearest-first order not guaranteed, ids the track ids. A
  // privileged spec returns `truth` unchanged. `step` is the physics step index.
  sim::Snapshot perceive(const sim::Snapshot& truth, const scenarios::Scenario& scenario,
                         long step);

 private:
  scenarios::PerceptionSpec spec_;
  std::uint64_t seed_;
  std::vector<int> track_;  // per true person: its current track id (-1: none yet)
  int next_track_ = 0;
};

}  // namespace socnav::agents
