#pragma once
// Crowd models turn every pedestrian's preferred velocity into a new velocity, given the others
// and the static obstacles. Two-phase (RVO2/Menge): compute() reads one snapshot for all agents
// and writes all new velocities; the caller applies them afterwards, so results never depend on
// iteration order or thread count.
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
  double max_speed = 1.5;              // m/s
  int group = -1;
  bool active = true;
  bool is_robot = false;  // the robot is passed in as an agent others avoid, never moved
};

class CrowdModel {
 public:
  virtual ~CrowdModel() = default;
  // new_velocities has one entry per agent (robot entries are ignored by the caller).
  virtual void compute(const std::vector<CrowdAgent>& agents, double dt,
                       std::vector<sim::Vec2>& new_velocities) = 0;
  // True when positions are integrated directly (no Box2D contact response), e.g. for exact
  // comparison with RVO2.
  virtual bool kinematic() const { return false; }
};

// Registry keyed by the YAML name (`crowd.model.type`); an unknown name lists the known ones as
// an InputError at the spec's location.
std::unique_ptr<CrowdModel> make_crowd_model(const scenarios::Component& spec,
                                             const sim::StaticMap& map);
std::vector<std::string> crowd_model_names();

}  // namespace socnav::agents
