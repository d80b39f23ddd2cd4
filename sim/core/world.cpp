#include "sim/core/world.h"

#include <box2d/box2d.h>

namespace socnav::sim {
namespace {

// Body tags stored in Box2D user data: 0 = static map, 1 = robot, 2 + i = person i.
constexpr uintptr_t kTagMap = 0, kTagRobot = 1, kTagFirstPerson = 2;

b2Vec2 to_b2(const Vec2& v) { return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())); }
Vec2 from_b2(const b2Vec2& v) { return Vec2(v.x, v.y); }

b2Body* make_disc(b2World& world, Vec2 position, double radius, double density, uintptr_t tag) {
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position = to_b2(position);
  def.fixedRotation = true;  // headings are owned by the agents, not by contact torques
  def.linearDamping = 0.0f;
  def.userData.pointer = tag;
  b2Body* body = world.CreateBody(&def);
  b2CircleShape shape;
  shape.m_radius = static_cast<float>(radius);
  b2FixtureDef fixture;
  fixture.shape = &shape;
  fixture.density = static_cast<float>(density);
  fixture.friction = 0.0f;
  fixture.restitution = 0.0f;
  body->CreateFixture(&fixture);
  return body;
}

}  // namespace

class World::ContactListener : public b2ContactListener {
 public:
  void BeginContact(b2Contact* contact) override {
    uintptr_t a = contact->GetFixtureA()->GetBody()->GetUserData().pointer;
    uintptr_t b = contact->GetFixtureB()->GetBody()->GetUserData().pointer;
    if (b == kTagRobot) std::swap(a, b);
    if (a != kTagRobot) return;
    if (b == kTagMap) pending.push_back({WorldContact::Kind::kRobotWall, -1});
    else pending.push_back({WorldContact::Kind::kRobotPerson, static_cast<int>(b - kTagFirstPerson)});
  }
  std::vector<WorldContact> pending;
};

World::World(const StaticMap& map, Vec2 robot_position, double robot_radius)
    : world_(std::make_unique<b2World>(b2Vec2(0.0f, 0.0f))),
      listener_(std::make_unique<ContactListener>()) {
  world_->SetContactListener(listener_.get());
  b2BodyDef ground_def;
  ground_def.userData.pointer = kTagMap;
  b2Body* ground = world_->CreateBody(&ground_def);
  for (const auto& s : map.collision_segments()) {
    if ((s.b - s.a).norm() < 1e-6) continue;
    b2EdgeShape edge;
    edge.SetTwoSided(to_b2(s.a), to_b2(s.b));
    ground->CreateFixture(&edge, 0.0f);
  }
  // The robot is much heavier than a person: people do not shove it around.
  robot_ = make_disc(*world_, robot_position, robot_radius, 20.0, kTagRobot);
}

World::~World() = default;

int World::add_person(Vec2 position, double radius) {
  int index = static_cast<int>(people_.size());
  people_.push_back(make_disc(*world_, position, radius, 1.0, kTagFirstPerson + index));
  return index;
}

void World::set_person_active(int index, bool active) { people_.at(index)->SetEnabled(active); }

void World::teleport_person(int index, Vec2 position) {
  people_.at(index)->SetTransform(to_b2(position), 0.0f);
}

void World::set_robot_velocity(Vec2 v) { robot_->SetLinearVelocity(to_b2(v)); }
void World::set_person_velocity(int index, Vec2 v) { people_.at(index)->SetLinearVelocity(to_b2(v)); }

void World::step(double dt) { world_->Step(static_cast<float>(dt), 8, 3); }

std::vector<WorldContact> World::take_contacts() {
  std::vector<WorldContact> out;
  out.swap(listener_->pending);
  return out;
}

Vec2 World::robot_position() const { return from_b2(robot_->GetPosition()); }
Vec2 World::robot_velocity() const { return from_b2(robot_->GetLinearVelocity()); }
Vec2 World::person_position(int index) const { return from_b2(people_.at(index)->GetPosition()); }
Vec2 World::person_velocity(int index) const {
  return from_b2(people_.at(index)->GetLinearVelocity());
}

}  // namespace socnav::sim
