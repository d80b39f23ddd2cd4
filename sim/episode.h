#pragma once
// One closed-loop episode: the mutable EpisodeState built from an immutable Scenario and a seed,
// stepped through the stages of DESIGN.md §2. The step is split (MuJoCo mj_step1/mj_step2):
// sense() and decide() happen before the decision, act() runs the physics after it, so an
// external driver can sit in between.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "agents/crowd/crowd.h"
#include "agents/perception/perception.h"
#include "agents/planning/planner.h"
#include "agents/policies/policy.h"
#include "agents/robot/unicycle.h"
#include "scenarios/scenario.h"
#include "sim/core/episode_log.h"
#include "common/image.h"
#include "sim/core/world.h"

namespace socnav::sim {

// Draws the robot's egocentric frame for a snapshot; provided by render/ through the CLI.
using FrameRenderer = std::function<Image(const Snapshot&, const scenarios::Scenario&)>;
// Called after every decision with the frame the policy saw (may be empty) — video, frames.
using DecisionObserver = std::function<void(const Snapshot&, const agents::Decision&,
                                            const agents::Trajectory&, const Image&)>;

struct RunOptions {
  std::string policy;        // empty: the scenario's policy block
  std::uint64_t seed = 0;
  double max_time = 0;       // s; <= 0: the scenario's time limit
  std::string planner = agents::kDefaultPlanner;
  // Hard wall-clock budget per plan (ms); 0: none, so results never depend on machine load
  // (the planner's iteration cap bounds the work). A plan over budget is a safe stop.
  double planner_budget_ms = 0;
  agents::ModelSettings model;  // --model, --endpoint, --api-model (agents/policies/policy.h)
  FrameRenderer render_frame;   // required when the policy needs images
  DecisionObserver on_decision; // optional
  // Makes the episode's policy instead of the registry (an external driver's own policy, e.g.
  // python/'s Env, which hands over each action between the split step's halves).
  std::function<std::unique_ptr<agents::Policy>()> make_policy;
};

// Wall time per stage, summed over the episode (diagnostic; never part of the results).
struct StageProfile {
  std::map<std::string, double> total_ms;
  std::map<std::string, long> calls;
};

class Episode {
 public:
  Episode(const scenarios::Scenario& scenario, const RunOptions& options);
  ~Episode();

  bool done() const { return log_.outcome != Outcome::kRunning; }
  bool decision_due() const;
  // Split step: sense (render if needed) -> decide (policy + planner) -> act (one physics step).
  const Image& sense();
  void decide();
  void act();
  // One full step: sense and decide when a decision is due, then act.
  void step();

  Snapshot snapshot() const;
  const EpisodeLog& log() const { return log_; }
  const StageProfile& profile() const { return profile_; }
  const scenarios::Scenario& scenario() const { return scenario_; }
  const std::string& policy_name() const { return policy_name_; }
  const agents::Trajectory& trajectory() const { return trajectory_; }

 private:
  template <class F>
  void timed(const char* stage, F&& f);
  void stage_crowd_and_control(agents::CrowdCommand& crowd_cmd, agents::VelocityCommand& robot_cmd);
  void stage_physics(const agents::CrowdCommand& crowd_cmd, const agents::VelocityCommand& cmd);
  void stage_record();
  void stage_pending_decision();
  void execute(agents::Decision decision, size_t record, const Snapshot& snap, const Image& frame);
  double latency_of(const agents::Decision& d, double policy_ms) const;
  const Snapshot& perceived(const Snapshot& truth);
  std::vector<agents::PredictedPerson> predicted_people(bool describe);
  agents::VelocityCommand safety_layer(const agents::VelocityCommand& wanted);
  void stage_terminate();

  const scenarios::Scenario& scenario_;
  RunOptions options_;
  std::string policy_name_;
  double time_limit_;
  double t_ = 0;
  long step_index_ = 0;
  long next_decision_step_ = 0;

  std::unique_ptr<World> world_;
  std::unique_ptr<agents::Crowd> crowd_;
  std::unique_ptr<agents::Policy> policy_;
  std::unique_ptr<agents::Planner> planner_;
  std::unique_ptr<agents::PeopleDetector> perception_;  // null: privileged (the true state)
  Snapshot perceived_;
  long perceived_step_ = -1;
  agents::TrajectoryTracker tracker_;
  agents::RobotLimits limits_;
  agents::Trajectory trajectory_;
  agents::Decision last_decision_;
  // robot.safety: with a detector, the people of the last decision (perceived at
  // safety_people_t_) the safety layer predicts from; the map's walls.
  std::vector<agents::PredictedPerson> safety_people_;
  double safety_people_t_ = 0;
  std::vector<sim::Segment> walls_;
  // A decision made but not yet acted on (policy.latency): what, its DecisionRecord's index, the
  // snapshot and frame it saw and the step at which the robot starts acting on it.
  struct Pending {
    agents::Decision decision;
    size_t record = 0;
    Snapshot snap;
    Image frame;
    long step = 0;
  };
  std::optional<Pending> pending_;

  RobotState robot_;
  std::vector<PersonState> people_;
  Image frame_;
  EpisodeLog log_;
  StageProfile profile_;
};

struct EpisodeResult {
  EpisodeLog log;
  StageProfile profile;
  std::string policy;
  double wall_ms = 0;
};

EpisodeResult run_episode(const scenarios::Scenario& scenario, const RunOptions& options);

}  // namespace socnav::sim
