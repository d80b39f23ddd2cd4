// The foundation crowd model "simple": preferred velocity plus short-range repulsion from other
// agents and walls. A placeholder for nothing: it is a documented, cheap model, kept beside the
// published ones (SFM, ORCA) for smoke tests and as a lower bound on crowd realism.
#include <algorithm>
#include <cmath>

#include "agents/crowd/models.h"

namespace socnav::agents {
namespace {

class SimpleModel final : public PerAgentCrowdModel {
 public:
  SimpleModel(const sim::StaticMap& map, double range, double strength)
      : segments_(map.collision_segments()), range_(range), strength_(strength) {}

  sim::Vec2 new_velocity(const std::vector<CrowdAgent>& agents, size_t i, double) override {
    {
      const CrowdAgent& a = agents[i];
      sim::Vec2 v = a.preferred_velocity;
      for (size_t j = 0; j < agents.size(); ++j) {
        if (j == i || !perceives(a, agents[j])) continue;
        sim::Vec2 d = a.position - agents[j].position;
        double gap = d.norm() - a.radius - agents[j].radius;
        if (gap < range_ && d.norm() > 1e-9) {
          sim::Vec2 away = d.normalized();
          double push = strength_ * (range_ - gap) / range_;
          v += push * away;
          // Approaching: also step aside to the right (people keep others on their left), so a
          // head-on pair sidesteps instead of stalling.
          sim::Vec2 closing = agents[j].velocity - a.velocity;
          sim::Vec2 right(a.preferred_velocity.y(), -a.preferred_velocity.x());
          if (closing.dot(away) > 0 && right.norm() > 1e-9) v += push * right.normalized();
        }
      }
      for (const auto& s : segments_) {
        sim::Vec2 ab = s.b - s.a;
        double u = std::clamp((a.position - s.a).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
        sim::Vec2 d = a.position - (s.a + u * ab);
        double gap = d.norm() - a.radius;
        if (gap < 0.5 * range_ && d.norm() > 1e-9) {
          v += strength_ * (0.5 * range_ - gap) / (0.5 * range_) * d.normalized();
        }
      }
      double speed = v.norm();
      if (speed > a.max_speed) v *= a.max_speed / speed;
      return v;
    }
  }

 private:
  std::vector<sim::Segment> segments_;
  double range_, strength_;
};

}  // namespace

std::unique_ptr<CrowdModel> make_simple_model(const scenarios::Component& spec,
                                              const sim::StaticMap& map) {
  spec.params.check_keys({"range", "strength"});
  return std::make_unique<SimpleModel>(map, spec.params.number("range", 1.0, 0.01, 10),
                                       spec.params.number("strength", 0.8, 0, 10));
}

}  // namespace socnav::agents
