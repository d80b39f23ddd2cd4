#pragma once
// The Box2D 2.4 world behind one small interface: static walls as edge fixtures, the robot and
// every pedestrian as circle bodies whose velocities the crowd model and controller set before
// each step. Box2D resolves contacts; the world reports which contacts began.
#include <memory>
#include <vector>

#include "sim/core/map.h"
#include "sim/core/types.h"

class b2World;
class b2Body;

namespace socnav::sim {

struct WorldContact {
  enum class Kind { kRobotPerson, kRobotWall } kind;
  int person = -1;  // person index for kRobotPerson
};

class World {
 public:
  World(const StaticMap& map, Vec2 robot_position, double robot_radius);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Adds a pedestrian disc; returns its index (creation order, used as person id).
  int add_person(Vec2 position, double radius);
  // An inactive person has no collider (not yet spawned, or removed by a sink).
  void set_person_active(int index, bool active);
  // Moves a person without physics (kinematic crowd modes, trajectory replay, spawning).
  void teleport_person(int index, Vec2 position);

  void set_robot_velocity(Vec2 v);
  void set_person_velocity(int index, Vec2 v);

  // One fixed physics step (dt in s). Contacts that began are appended to the pending list.
  void step(double dt);
  std::vector<WorldContact> take_contacts();

  Vec2 robot_position() const;
  Vec2 robot_velocity() const;
  Vec2 person_position(int index) const;
  Vec2 person_velocity(int index) const;
  int person_count() const { return static_cast<int>(people_.size()); }

 private:
  class ContactListener;
  std::unique_ptr<b2World> world_;
  std::unique_ptr<ContactListener> listener_;
  b2Body* robot_ = nullptr;
  std::vector<b2Body*> people_;
};

}  // namespace socnav::sim
