#include "agents/perception/visibility.h"

#include <cmath>

namespace socnav::agents {

using sim::PersonState;
using sim::Pose2;
using sim::Snapshot;
using sim::Vec2;
using sim::wrap_angle;

std::vector<VisiblePerson> visible_by_geometry(const Snapshot& snapshot,
                                               const scenarios::Scenario& scenario,
                                               const VisibilityOptions& options) {
  const Pose2& pose = snapshot.robot.pose;
  const Vec2 eye = pose.position();
  const double half_fov =
      0.5 * (options.field_of_view > 0 ? options.field_of_view : scenario.robot.camera.hfov);
  const bool all_round = half_fov >= M_PI - 1e-9;
  std::vector<VisiblePerson> out;
  for (size_t i = 0; i < snapshot.people.size(); ++i) {
    const PersonState& p = snapshot.people[i];
    if (!p.active) continue;
    const Vec2 rel = p.position - eye;
    const double distance = rel.norm();
    if (distance > options.max_range || distance < 1e-6) continue;
    const double radius = snapshot.attributes[i].radius;
    const double bearing = wrap_angle(std::atan2(rel.y(), rel.x()) - pose.theta);
    const double angular_radius = std::asin(std::min(1.0, radius / distance));
    if (!all_round && std::abs(bearing) > half_fov + angular_radius) continue;
    if (options.occlusion && !sim::line_of_sight(eye, p.position, scenario.map)) continue;
    bool occluded = false;
    for (size_t j = 0; j < snapshot.people.size() && options.occlusion && !occluded; ++j) {
      const PersonState& q = snapshot.people[j];
      if (j == i || !q.active) continue;
      const Vec2 qrel = q.position - eye;
      const double along = qrel.dot(rel) / distance;  // m along the ray to person i
      if (along <= 0 || along >= distance) continue;
      const double off_ray = std::abs(qrel.x() * rel.y() - qrel.y() * rel.x()) / distance;
      // The nearer body hides the centre of this one: the annotator would describe a person the
      // image shows only as an edge at best.
      if (off_ray < snapshot.attributes[j].radius) occluded = true;
    }
    if (!occluded) out.push_back({p.id, 0});
  }
  return out;
}

std::vector<bool> visible_mask(const Snapshot& snapshot, const scenarios::Scenario& scenario,
                               const VisibilityOptions& options) {
  std::vector<bool> mask(snapshot.people.size(), false);
  const std::vector<VisiblePerson> visible = visible_by_geometry(snapshot, scenario, options);
  size_t k = 0;  // both lists are in snapshot order
  for (size_t i = 0; i < snapshot.people.size() && k < visible.size(); ++i)
    if (snapshot.people[i].id == visible[k].id) {
      mask[i] = true;
      ++k;
    }
  return mask;
}

std::vector<VisiblePerson> visible_from_pixel_counts(const Snapshot& snapshot,
                                                     const std::vector<int>& pixels_per_person,
                                                     const VisibilityOptions& options) {
  std::vector<VisiblePerson> out;
  const Vec2 eye = snapshot.robot.pose.position();
  for (size_t i = 0; i < snapshot.people.size() && i < pixels_per_person.size(); ++i) {
    const PersonState& p = snapshot.people[i];
    if (!p.active || pixels_per_person[i] < options.min_pixels) continue;
    if ((p.position - eye).norm() > options.max_range) continue;
    out.push_back({p.id, pixels_per_person[i]});
  }
  return out;
}

}  // namespace socnav::agents
