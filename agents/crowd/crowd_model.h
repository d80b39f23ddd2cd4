#pragma once
// Crowd models turn every pedestrian's preferred velocity into a new velocity, given the others
// and the static obstacles. Two-phase (RVO2/Menge): compute() reads one snapshot for all agents
// and writes all new velocities; the caller applies them afterwards, so results never depend on
// iteration order or thread count.
//
// Models: "simple" (cheap repulsion), "sfm" (Helbing & Molnar 1995 with the Moussaid et al.
// 2009/2010 interaction and group forces, lightsfm/HuNavSim defaults), "orca" (van den Berg et
// al. 2011, RVO2 semantics). Robot policies reuse them: velocity_for() computes one agent's
// velocity given all agents (docs/crowd.md).
#include <memory>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "sim/core/map.h"
#include "sim/core/types.h"

namespace socnav::agents {

struct CrowdAgent {
  sim::Vec2 position{0, 0};            // m
  sim::Vec2 velocity{0, 0};            // m/s
  sim::Vec2 preferred_velocity{0, 0};  // m/s, from the behaviour
  double radius = 0.25;                // m
  double max_speed = 1.5;              // m/s, hard limit (ORCA's maxSpeed)
  double preferred_speed = 1.2;        // m/s, nominal walking speed (SFM's speed limit)
  int group = -1;                      // crowd group index, -1 when alone
  bool group_forces = true;            // SFM group forces (walking groups, not conversations)
  bool active = true;
  bool is_robot = false;       // the robot: others avoid it; compute() never moves it
  bool ignores_robot = false;  // "impassive" people do not react to the robot at all
  // A static disc that everyone but the members of `group` avoids (a conversation group's
  // o-space); compute() never moves it.
  bool is_zone = false;
  // Per-agent ORCA settings (RVO2 addAgent arguments); negative: the model's value.
  double neighbor_dist = -1;      // m
  int max_neighbors = -1;
  double time_horizon = -1;       // s
  double time_horizon_obst = -1;  // s
};

// Whether `self` takes `other` into account at all (inactive people, the robot for impassive
// people and a group's own o-space are ignored).
inline bool perceives(const CrowdAgent& self, const CrowdAgent& other) {
  if (!other.active) return false;
  if (other.is_robot && self.ignores_robot) return false;
  if (other.is_zone && other.group >= 0 && other.group == self.group) return false;
  return true;
}

// Agents compute() moves: active people (not the robot, not zones).
inline bool is_moved(const CrowdAgent& a) { return a.active && !a.is_robot && !a.is_zone; }

class CrowdModel {
 public:
  virtual ~CrowdModel() = default;
  // new_velocities gets one entry per agent: the new velocity (m/s) of every agent is_moved()
  // accepts, zero for the others.
  virtual void compute(const std::vector<CrowdAgent>& agents, double dt,
                       std::vector<sim::Vec2>& new_velocities) = 0;
  // The new velocity of agent `index` alone (it may be the robot: a robot policy that moves like
  // the crowd). Same result as compute() gives that agent.
  virtual sim::Vec2 velocity_for(const std::vector<CrowdAgent>& agents, size_t index,
                                 double dt) = 0;
  // True when positions are integrated directly (no Box2D contact response), e.g. for exact
  // comparison with RVO2.
  virtual bool kinematic() const { return false; }
};

// A model whose agents are independent given one snapshot (SFM, ORCA, simple): prepare() once
// per call (neighbour grid ...), then new_velocity() per agent, so compute() and velocity_for()
// agree by construction.
class PerAgentCrowdModel : public CrowdModel {
 public:
  void compute(const std::vector<CrowdAgent>& agents, double dt,
               std::vector<sim::Vec2>& new_velocities) final {
    prepare(agents);
    new_velocities.assign(agents.size(), sim::Vec2(0, 0));
    for (size_t i = 0; i < agents.size(); ++i)
      if (is_moved(agents[i])) new_velocities[i] = new_velocity(agents, i, dt);
  }
  sim::Vec2 velocity_for(const std::vector<CrowdAgent>& agents, size_t index, double dt) final {
    prepare(agents);
    return new_velocity(agents, index, dt);
  }

 protected:
  virtual void prepare(const std::vector<CrowdAgent>& /*agents*/) {}
  virtual sim::Vec2 new_velocity(const std::vector<CrowdAgent>& agents, size_t index,
                                 double dt) = 0;
};

// Registry keyed by the YAML name (`crowd.model.type`); an unknown name lists the known ones as
// an InputError at the spec's location, and every parameter is checked at its YAML location.
std::unique_ptr<CrowdModel> make_crowd_model(const scenarios::Component& spec,
                                             const sim::StaticMap& map);
std::vector<std::string> crowd_model_names();

}  // namespace socnav::agents
