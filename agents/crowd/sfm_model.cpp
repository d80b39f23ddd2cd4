// Social Force Model: Helbing & Molnar 1995 driving and obstacle forces with the Moussaid et al.
// 2009 anisotropic pedestrian interaction and the Moussaid et al. 2010 group forces (gaze,
// coherence, repulsion), in the form and with the default parameters of lightsfm, the SFM that
// HuNavSim uses (robotics-upo/lightsfm, sfm.hpp). Per step: v += F * dt, |v| limited to the
// person's desired speed (lightsfm's updatePosition). Differences from lightsfm, documented in
// docs/crowd.md: the behaviour's preferred velocity replaces lightsfm's goal list, neighbours
// beyond `neighbour_distance` are skipped (lightsfm sums over all agents; a grid keeps the cost
// linear), and the obstacle force comes from the nearest collider point (lightsfm's map mode).
#include <algorithm>
#include <cmath>

#include "agents/crowd/models.h"
#include "agents/crowd/neighbour_grid.h"

namespace socnav::agents {
namespace {

using sim::Vec2;

struct SfmParams {
  double desired_force_factor = 2.0;     // forceFactorDesired
  double obstacle_force_factor = 10.0;   // forceFactorObstacle, m/s^2
  double obstacle_sigma = 0.2;           // forceSigmaObstacle, m
  double social_force_factor = 2.1;      // forceFactorSocial, m/s^2
  double group_gaze_factor = 3.0;        // forceFactorGroupGaze
  double group_coherence_factor = 2.0;   // forceFactorGroupCoherence
  double group_repulsion_factor = 1.0;   // forceFactorGroupRepulsion
  double lambda = 2.0;                   // weight of relative velocity in the interaction vector
  double gamma = 0.35;                   // B = gamma * |D|
  double n = 2.0;                        // angular interaction range (angle force)
  double n_prime = 3.0;                  // angular interaction range (velocity force)
  double relaxation_time = 0.5;          // s
  double neighbour_distance = 5.0;       // m, people farther away exert no force
  double obstacle_distance = 3.0;        // m, colliders farther away exert no force
  double max_speed_factor = 1.0;         // |v| <= factor * desired speed (lightsfm: 1)
  bool paper_group_forces = false;       // lightsfm's _PAPER_VERSION_ gaze/coherence forms
  bool kinematic = false;
};

struct GroupInfo {
  Vec2 centre{0, 0};
  std::vector<size_t> members;
};

class SfmModel final : public PerAgentCrowdModel {
 public:
  SfmModel(const SfmParams& params, const sim::StaticMap& map)
      : params_(params), segments_(map.collision_segments()) {}

  bool kinematic() const override { return params_.kinematic; }

 private:
  void prepare(const std::vector<CrowdAgent>& agents) override {
    grid_.build(agents, params_.neighbour_distance);
    zones_.clear();
    for (size_t i = 0; i < agents.size(); ++i)
      if (agents[i].is_zone && agents[i].active) zones_.push_back(i);
    groups_.clear();
    group_of_.assign(agents.size(), -1);
    for (size_t i = 0; i < agents.size(); ++i) {
      const CrowdAgent& a = agents[i];
      if (!is_moved(a) || a.group < 0 || !a.group_forces) continue;
      size_t g = 0;
      while (g < groups_.size() && group_ids_[g] != a.group) ++g;
      if (g == groups_.size()) {
        groups_.emplace_back();
        if (group_ids_.size() < groups_.size()) group_ids_.resize(groups_.size());
        group_ids_[g] = a.group;
      }
      groups_[g].members.push_back(i);
      groups_[g].centre += a.position;
      group_of_[i] = static_cast<int>(g);
    }
    for (auto& g : groups_) g.centre /= static_cast<double>(g.members.size());
  }

  Vec2 new_velocity(const std::vector<CrowdAgent>& agents, size_t i, double dt) override {
    const CrowdAgent& self = agents[i];
    const SfmParams& p = params_;
    // Desired force (lightsfm computeDesiredForce): relax toward the preferred velocity; with no
    // wish to move, brake with the plain relaxation term.
    const double desired_speed = self.preferred_velocity.norm();
    Vec2 desired_direction(0, 0);
    Vec2 force;
    if (desired_speed > 1e-9) {
      desired_direction = self.preferred_velocity / desired_speed;
      force = p.desired_force_factor * (self.preferred_velocity - self.velocity) / p.relaxation_time;
    } else {
      force = -self.velocity / p.relaxation_time;
    }
    force += obstacle_force(self);
    force += zone_force(agents, i);
    force += social_force(agents, i);
    if (group_of_[i] >= 0 && self.group_forces) force += group_force(agents, i, desired_direction);

    Vec2 v = self.velocity + force * dt;
    const double limit = p.max_speed_factor * std::max(self.preferred_speed, desired_speed);
    const double speed = v.norm();
    if (speed > limit) v *= limit / speed;
    return v;
  }

  // lightsfm map mode: repulsion from the nearest collider point.
  Vec2 obstacle_force(const CrowdAgent& self) const {
    double best = params_.obstacle_distance + self.radius;
    Vec2 nearest(0, 0);
    bool found = false;
    for (const auto& s : segments_) {
      const Vec2 ab = s.b - s.a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((self.position - s.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const Vec2 q = s.a + t * ab;
      const double d = (self.position - q).norm();
      if (d < best) {
        best = d;
        nearest = q;
        found = true;
      }
    }
    if (!found || best < 1e-9) return Vec2(0, 0);
    const Vec2 diff = self.position - nearest;
    const double distance = best - self.radius;
    return params_.obstacle_force_factor * std::exp(-distance / params_.obstacle_sigma) * diff / best;
  }

  // A conversation's o-space is static: it repels like an obstacle, from its edge.
  Vec2 zone_force(const std::vector<CrowdAgent>& agents, size_t i) const {
    const CrowdAgent& self = agents[i];
    Vec2 total(0, 0);
    for (size_t z : zones_) {
      if (!perceives(self, agents[z])) continue;
      const Vec2 diff = self.position - agents[z].position;
      const double centre_distance = diff.norm();
      const double distance = centre_distance - agents[z].radius - self.radius;
      if (centre_distance < 1e-9 || distance > params_.obstacle_distance) continue;
      total += params_.obstacle_force_factor * std::exp(-distance / params_.obstacle_sigma) *
               diff / centre_distance;
    }
    return total;
  }

  // Moussaid et al. 2009 (lightsfm computeSocialForce).
  Vec2 social_force(const std::vector<CrowdAgent>& agents, size_t i) const {
    const CrowdAgent& self = agents[i];
    const SfmParams& p = params_;
    const double range_sq = p.neighbour_distance * p.neighbour_distance;
    Vec2 total(0, 0);
    grid_.for_each_near(self.position, p.neighbour_distance, [&](size_t j) {
      if (j == i || !perceives(self, agents[j]) || agents[j].is_zone) return;
      const CrowdAgent& other = agents[j];
      const Vec2 diff = other.position - self.position;
      const double dist_sq = diff.squaredNorm();
      if (dist_sq >= range_sq || dist_sq < 1e-18) return;
      const double distance = std::sqrt(dist_sq);
      const Vec2 diff_direction = diff / distance;
      const Vec2 interaction = p.lambda * (self.velocity - other.velocity) + diff_direction;
      const double interaction_length = interaction.norm();
      if (interaction_length < 1e-12) return;
      const Vec2 t = interaction / interaction_length;
      // theta: angle from the interaction direction to the direction toward the other.
      const double theta = std::atan2(t.x() * diff_direction.y() - t.y() * diff_direction.x(),
                                      t.dot(diff_direction));
      const double b = p.gamma * interaction_length;
      const double base = -distance / b;
      const double nv = p.n_prime * b * theta, na = p.n * b * theta;
      const double velocity_amount = -std::exp(base - nv * nv);
      const double sign = theta > 0 ? 1.0 : (theta < 0 ? -1.0 : 0.0);
      const double angle_amount = -sign * std::exp(base - na * na);
      const Vec2 left_normal(-t.y(), t.x());
      total += p.social_force_factor * (velocity_amount * t + angle_amount * left_normal);
    });
    return total;
  }

  // Moussaid et al. 2010 group forces (lightsfm computeGroupForce).
  Vec2 group_force(const std::vector<CrowdAgent>& agents, size_t i,
                   const Vec2& desired_direction) const {
    const GroupInfo& group = groups_[group_of_[i]];
    const size_t m = group.members.size();
    if (m < 2) return Vec2(0, 0);
    const CrowdAgent& self = agents[i];
    const SfmParams& p = params_;
    Vec2 gaze(0, 0), coherence(0, 0), repulsion(0, 0);

    // Gaze: turn so the others' centre of mass stays within a 90 degree half-angle of view.
    const Vec2 com = (static_cast<double>(m) * group.centre - self.position) / static_cast<double>(m - 1);
    const Vec2 relative_com = com - self.position;
    const double norms = desired_direction.norm() * relative_com.norm();
    if (norms > 1e-12) {
      const double element_product = desired_direction.dot(relative_com);
      const double com_angle = std::acos(std::clamp(element_product / norms, -1.0, 1.0));
      const double vision_angle = M_PI / 2;
      if (com_angle > vision_angle) {
        if (p.paper_group_forces) {
          gaze = -(com_angle - vision_angle) * desired_direction;
        } else {
          gaze = element_product / desired_direction.squaredNorm() * desired_direction;
        }
        gaze *= p.group_gaze_factor;
      }
    }

    // Coherence: stay near the group's centre.
    const Vec2 to_centre = group.centre - self.position;
    const double distance = to_centre.norm();
    const double max_distance = (static_cast<double>(m) - 1) / 2;
    if (p.paper_group_forces) {
      if (distance >= max_distance && distance > 1e-12)
        coherence = p.group_coherence_factor * to_centre / distance;
    } else {
      coherence = p.group_coherence_factor * (std::tanh(distance - max_distance) + 1) / 2 * to_centre;
    }

    // Repulsion: members do not overlap.
    for (size_t j : group.members) {
      if (j == i) continue;
      const Vec2 diff = self.position - agents[j].position;
      if (diff.norm() < self.radius + agents[j].radius) repulsion += diff;
    }
    repulsion *= p.group_repulsion_factor;
    return gaze + coherence + repulsion;
  }

  SfmParams params_;
  std::vector<sim::Segment> segments_;
  NeighbourGrid grid_;
  std::vector<size_t> zones_;  // indices of o-space zones
  std::vector<GroupInfo> groups_;
  std::vector<int> group_ids_;  // crowd group index of groups_[g]
  std::vector<int> group_of_;   // (n_agents) index into groups_, -1 when alone
};

}  // namespace

std::unique_ptr<CrowdModel> make_sfm_model(const scenarios::Component& spec,
                                           const sim::StaticMap& map) {
  const scenarios::Value& v = spec.params;
  v.check_keys({"desired_force_factor", "obstacle_force_factor", "obstacle_sigma",
                "social_force_factor", "group_gaze_factor", "group_coherence_factor",
                "group_repulsion_factor", "lambda", "gamma", "n", "n_prime", "relaxation_time",
                "neighbour_distance", "obstacle_distance", "max_speed_factor",
                "paper_group_forces", "kinematic"});
  SfmParams p;
  p.desired_force_factor = v.number("desired_force_factor", p.desired_force_factor, 0, 100);
  p.obstacle_force_factor = v.number("obstacle_force_factor", p.obstacle_force_factor, 0, 1000);
  p.obstacle_sigma = v.number("obstacle_sigma", p.obstacle_sigma, 0.001, 10);
  p.social_force_factor = v.number("social_force_factor", p.social_force_factor, 0, 1000);
  p.group_gaze_factor = v.number("group_gaze_factor", p.group_gaze_factor, 0, 100);
  p.group_coherence_factor = v.number("group_coherence_factor", p.group_coherence_factor, 0, 100);
  p.group_repulsion_factor = v.number("group_repulsion_factor", p.group_repulsion_factor, 0, 100);
  p.lambda = v.number("lambda", p.lambda, 0, 100);
  p.gamma = v.number("gamma", p.gamma, 0.001, 100);
  p.n = v.number("n", p.n, 0, 100);
  p.n_prime = v.number("n_prime", p.n_prime, 0, 100);
  p.relaxation_time = v.number("relaxation_time", p.relaxation_time, 0.01, 100);
  p.neighbour_distance = v.number("neighbour_distance", p.neighbour_distance, 0.1, 100);
  p.obstacle_distance = v.number("obstacle_distance", p.obstacle_distance, 0.1, 100);
  p.max_speed_factor = v.number("max_speed_factor", p.max_speed_factor, 0.1, 10);
  p.paper_group_forces = v.boolean("paper_group_forces", p.paper_group_forces);
  p.kinematic = v.boolean("kinematic", p.kinematic);
  return std::make_unique<SfmModel>(p, map);
}

}  // namespace socnav::agents
