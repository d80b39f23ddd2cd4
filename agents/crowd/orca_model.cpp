// ORCA: optimal reciprocal collision avoidance (van den Berg, Guy, Lin & Manocha, "Reciprocal
// n-body collision avoidance", ISRR 2011), ported from the RVO2 library's Agent::computeNewVelocity
// with its semantics: static obstacles as vertex chains (walls are two-vertex obstacles, solid
// polygons counter-clockwise), obstacle neighbours within timeHorizonObst * maxSpeed + radius
// seen from their outer side, the maxNeighbors nearest agents within neighborDist, the 2D linear
// program with its 3D fallback (linearProgram1/2/3). Differences from RVO2: double precision, a
// uniform grid instead of the agent k-d tree (same neighbour sets up to exact distance ties), and
// o-space zones take full rather than half responsibility (they never move).
#include <algorithm>
#include <cmath>
#include <limits>

#include "agents/crowd/models.h"
#include "agents/crowd/neighbour_grid.h"

namespace socnav::agents {
namespace {

using sim::Vec2;
constexpr double kEpsilon = 0.00001;  // RVO_EPSILON

double det(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
double sqr(double x) { return x * x; }
// RVO2 leftOf: > 0 when c lies left of the line a -> b.
double left_of(const Vec2& a, const Vec2& b, const Vec2& c) { return det(a - c, b - a); }
double dist_sq_point_segment(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double r = (c - a).dot(b - a) / (b - a).squaredNorm();
  if (r < 0) return (c - a).squaredNorm();
  if (r > 1) return (c - b).squaredNorm();
  return (c - (a + r * (b - a))).squaredNorm();
}

struct Line {
  Vec2 point{0, 0};
  Vec2 direction{0, 0};
};

// One obstacle vertex; the edge runs from it to `next` (RVO2 Obstacle).
struct ObstacleVertex {
  Vec2 point{0, 0};
  Vec2 unit_dir{0, 0};
  bool is_convex = true;
  int next = -1, prev = -1;
};

bool linear_program1(const std::vector<Line>& lines, size_t line_no, double radius,
                     const Vec2& opt_velocity, bool direction_opt, Vec2& result) {
  const double dot_product = lines[line_no].point.dot(lines[line_no].direction);
  const double discriminant =
      sqr(dot_product) + sqr(radius) - lines[line_no].point.squaredNorm();
  if (discriminant < 0) return false;  // the max-speed circle invalidates line line_no
  const double sqrt_discriminant = std::sqrt(discriminant);
  double t_left = -dot_product - sqrt_discriminant;
  double t_right = -dot_product + sqrt_discriminant;
  for (size_t i = 0; i < line_no; ++i) {
    const double denominator = det(lines[line_no].direction, lines[i].direction);
    const double numerator = det(lines[i].direction, lines[line_no].point - lines[i].point);
    if (std::fabs(denominator) <= kEpsilon) {  // (almost) parallel
      if (numerator < 0) return false;
      continue;
    }
    const double t = numerator / denominator;
    if (denominator >= 0) t_right = std::min(t_right, t);  // line i bounds on the right
    else t_left = std::max(t_left, t);
    if (t_left > t_right) return false;
  }
  const Line& l = lines[line_no];
  if (direction_opt) {
    result = opt_velocity.dot(l.direction) > 0 ? Vec2(l.point + t_right * l.direction)
                                               : Vec2(l.point + t_left * l.direction);
  } else {
    const double t = l.direction.dot(opt_velocity - l.point);
    if (t < t_left) result = l.point + t_left * l.direction;
    else if (t > t_right) result = l.point + t_right * l.direction;
    else result = l.point + t * l.direction;
  }
  return true;
}

size_t linear_program2(const std::vector<Line>& lines, double radius, const Vec2& opt_velocity,
                       bool direction_opt, Vec2& result) {
  if (direction_opt) result = opt_velocity * radius;  // opt_velocity is a unit vector here
  else if (opt_velocity.squaredNorm() > sqr(radius)) result = opt_velocity.normalized() * radius;
  else result = opt_velocity;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (det(lines[i].direction, lines[i].point - result) > 0) {
      const Vec2 temp = result;
      if (!linear_program1(lines, i, radius, opt_velocity, direction_opt, result)) {
        result = temp;
        return i;
      }
    }
  }
  return lines.size();
}

void linear_program3(const std::vector<Line>& lines, size_t num_obst_lines, size_t begin_line,
                     double radius, Vec2& result) {
  double distance = 0;
  std::vector<Line> proj_lines;
  for (size_t i = begin_line; i < lines.size(); ++i) {
    if (det(lines[i].direction, lines[i].point - result) <= distance) continue;
    // result violates line i by more than the current distance: minimise the violation.
    proj_lines.assign(lines.begin(), lines.begin() + static_cast<std::ptrdiff_t>(num_obst_lines));
    for (size_t j = num_obst_lines; j < i; ++j) {
      Line line;
      const double determinant = det(lines[i].direction, lines[j].direction);
      if (std::fabs(determinant) <= kEpsilon) {
        if (lines[i].direction.dot(lines[j].direction) > 0) continue;  // same direction
        line.point = 0.5 * (lines[i].point + lines[j].point);
      } else {
        line.point = lines[i].point +
                     (det(lines[j].direction, lines[i].point - lines[j].point) / determinant) *
                         lines[i].direction;
      }
      line.direction = (lines[j].direction - lines[i].direction).normalized();
      proj_lines.push_back(line);
    }
    const Vec2 temp = result;
    if (linear_program2(proj_lines, radius, Vec2(-lines[i].direction.y(), lines[i].direction.x()),
                        true, result) < proj_lines.size()) {
      result = temp;  // floating-point failure: keep the current result (as RVO2)
    }
    distance = det(lines[i].direction, lines[i].point - result);
  }
}

struct OrcaParams {
  double neighbor_dist = 10;     // m (CrowdNav's human default)
  int max_neighbors = 10;
  double time_horizon = 5;       // s
  double time_horizon_obst = 5;  // s
  double radius = -1;            // m; negative: each person's own radius
  double max_speed = -1;         // m/s; negative: each person's own max speed
  bool kinematic = false;
};

class OrcaModel final : public PerAgentCrowdModel {
 public:
  OrcaModel(const OrcaParams& params, const sim::StaticMap& map) : params_(params) {
    for (const auto& w : map.walls) add_obstacle({w.segment.a, w.segment.b});
    for (auto poly : map.obstacles) {
      double area2 = 0;  // RVO2 wants solid polygons counter-clockwise
      for (size_t i = 0; i < poly.size(); ++i) area2 += det(poly[i], poly[(i + 1) % poly.size()]);
      if (area2 < 0) std::reverse(poly.begin(), poly.end());
      add_obstacle(poly);
    }
  }

  bool kinematic() const override { return params_.kinematic; }

 private:
  void add_obstacle(const std::vector<Vec2>& vertices) {
    const int n = static_cast<int>(vertices.size());
    if (n < 2 || (n == 2 && (vertices[1] - vertices[0]).norm() < 1e-9)) return;
    const int first = static_cast<int>(obstacles_.size());
    for (int i = 0; i < n; ++i) {
      ObstacleVertex o;
      o.point = vertices[i];
      o.prev = first + (i == 0 ? n - 1 : i - 1);
      o.next = first + (i == n - 1 ? 0 : i + 1);
      o.unit_dir = (vertices[i == n - 1 ? 0 : i + 1] - vertices[i]).normalized();
      o.is_convex = n == 2 || left_of(vertices[i == 0 ? n - 1 : i - 1], vertices[i],
                                      vertices[i == n - 1 ? 0 : i + 1]) >= 0;
      obstacles_.push_back(o);
    }
  }

  void prepare(const std::vector<CrowdAgent>& agents) override {
    double cell = params_.neighbor_dist;
    for (const auto& a : agents)
      if (a.neighbor_dist > 0) cell = std::max(cell, a.neighbor_dist);
    grid_.build(agents, cell);
  }

  double radius_of(const CrowdAgent& a) const {
    return params_.radius > 0 && !a.is_robot && !a.is_zone ? params_.radius : a.radius;
  }
  double max_speed_of(const CrowdAgent& a) const {
    return params_.max_speed > 0 && !a.is_robot ? params_.max_speed : a.max_speed;
  }

  // RVO2 Agent::computeNeighbors + computeNewVelocity for agent i.
  Vec2 new_velocity(const std::vector<CrowdAgent>& agents, size_t i, double dt) override {
    const CrowdAgent& self = agents[i];
    const Vec2 position = self.position, velocity = self.velocity;
    const double radius = radius_of(self), max_speed = max_speed_of(self);
    const double neighbor_dist = self.neighbor_dist > 0 ? self.neighbor_dist : params_.neighbor_dist;
    const int max_neighbors = self.max_neighbors >= 0 ? self.max_neighbors : params_.max_neighbors;
    const double time_horizon = self.time_horizon > 0 ? self.time_horizon : params_.time_horizon;
    const double time_horizon_obst =
        self.time_horizon_obst > 0 ? self.time_horizon_obst : params_.time_horizon_obst;

    // Obstacle neighbours, nearest first (seen from their right, i.e. outer, side).
    obstacle_neighbors_.clear();
    const double obst_range_sq = sqr(time_horizon_obst * max_speed + radius);
    for (size_t k = 0; k < obstacles_.size(); ++k) {
      const ObstacleVertex& o1 = obstacles_[k];
      const ObstacleVertex& o2 = obstacles_[o1.next];
      if (left_of(o1.point, o2.point, position) >= 0) continue;
      const double d = dist_sq_point_segment(o1.point, o2.point, position);
      if (d >= obst_range_sq) continue;
      obstacle_neighbors_.emplace_back(d, static_cast<int>(k));
      for (size_t m = obstacle_neighbors_.size() - 1;
           m > 0 && d < obstacle_neighbors_[m - 1].first; --m)
        std::swap(obstacle_neighbors_[m], obstacle_neighbors_[m - 1]);
    }

    // Agent neighbours: the max_neighbors nearest within neighbor_dist (RVO2 insertAgentNeighbor).
    agent_neighbors_.clear();
    if (max_neighbors > 0) {
      double range_sq = sqr(neighbor_dist);
      grid_.for_each_near(position, neighbor_dist, [&](size_t j) {
        if (j == i || !perceives(self, agents[j])) return;
        const double d = (position - agents[j].position).squaredNorm();
        if (d >= range_sq) return;
        if (agent_neighbors_.size() < static_cast<size_t>(max_neighbors))
          agent_neighbors_.emplace_back(d, j);
        size_t m = agent_neighbors_.size() - 1;
        while (m != 0 && d < agent_neighbors_[m - 1].first) {
          agent_neighbors_[m] = agent_neighbors_[m - 1];
          --m;
        }
        agent_neighbors_[m] = {d, j};
        if (agent_neighbors_.size() == static_cast<size_t>(max_neighbors))
          range_sq = agent_neighbors_.back().first;
      });
    }

    lines_.clear();
    const double inv_time_horizon_obst = 1.0 / time_horizon_obst;
    for (const auto& [dist_sq_unused, index] : obstacle_neighbors_) {
      (void)dist_sq_unused;
      add_obstacle_line(index, position, velocity, radius, inv_time_horizon_obst);
    }
    const size_t num_obst_lines = lines_.size();

    const double inv_time_horizon = 1.0 / time_horizon;
    for (const auto& [d_unused, j] : agent_neighbors_) {
      (void)d_unused;
      const CrowdAgent& other = agents[j];
      const Vec2 relative_position = other.position - position;
      const Vec2 relative_velocity = velocity - other.velocity;
      const double dist_sq = relative_position.squaredNorm();
      const double combined_radius = radius + radius_of(other);
      const double combined_radius_sq = sqr(combined_radius);
      Line line;
      Vec2 u;
      if (dist_sq > combined_radius_sq) {
        const Vec2 w = relative_velocity - inv_time_horizon * relative_position;
        const double w_length_sq = w.squaredNorm();
        const double dot_product1 = w.dot(relative_position);
        if (dot_product1 < 0 && sqr(dot_product1) > combined_radius_sq * w_length_sq) {
          // Project on the cut-off circle.
          const double w_length = std::sqrt(w_length_sq);
          const Vec2 unit_w = w / w_length;
          line.direction = Vec2(unit_w.y(), -unit_w.x());
          u = (combined_radius * inv_time_horizon - w_length) * unit_w;
        } else {
          // Project on the legs.
          const double leg = std::sqrt(dist_sq - combined_radius_sq);
          const double px = relative_position.x(), py = relative_position.y();
          if (det(relative_position, w) > 0) {
            line.direction =
                Vec2(px * leg - py * combined_radius, px * combined_radius + py * leg) / dist_sq;
          } else {
            line.direction =
                -Vec2(px * leg + py * combined_radius, -px * combined_radius + py * leg) / dist_sq;
          }
          u = relative_velocity.dot(line.direction) * line.direction - relative_velocity;
        }
      } else {
        // Collision: project on the cut-off circle of time dt.
        const double inv_time_step = 1.0 / dt;
        const Vec2 w = relative_velocity - inv_time_step * relative_position;
        const double w_length = w.norm();
        const Vec2 unit_w = w_length > 0 ? Vec2(w / w_length) : Vec2(1, 0);
        line.direction = Vec2(unit_w.y(), -unit_w.x());
        u = (combined_radius * inv_time_step - w_length) * unit_w;
      }
      const double responsibility = other.is_zone ? 1.0 : 0.5;
      line.point = velocity + responsibility * u;
      lines_.push_back(line);
    }

    Vec2 result(0, 0);
    const size_t line_fail =
        linear_program2(lines_, max_speed, self.preferred_velocity, false, result);
    if (line_fail < lines_.size())
      linear_program3(lines_, num_obst_lines, line_fail, max_speed, result);
    return result;
  }

  // The obstacle half of RVO2's computeNewVelocity, for one obstacle neighbour.
  void add_obstacle_line(int index, const Vec2& position, const Vec2& velocity, double radius,
                         double inv_time_horizon_obst) {
    const ObstacleVertex* obstacle1 = &obstacles_[index];
    const ObstacleVertex* obstacle2 = &obstacles_[obstacle1->next];
    const Vec2 relative_position1 = obstacle1->point - position;
    const Vec2 relative_position2 = obstacle2->point - position;

    // Already covered by previously constructed obstacle ORCA lines?
    for (const Line& l : lines_) {
      if (det(inv_time_horizon_obst * relative_position1 - l.point, l.direction) -
                  inv_time_horizon_obst * radius >= -kEpsilon &&
          det(inv_time_horizon_obst * relative_position2 - l.point, l.direction) -
                  inv_time_horizon_obst * radius >= -kEpsilon) {
        return;
      }
    }

    const double dist_sq1 = relative_position1.squaredNorm();
    const double dist_sq2 = relative_position2.squaredNorm();
    const double radius_sq = sqr(radius);
    const Vec2 obstacle_vector = obstacle2->point - obstacle1->point;
    const double s = (-relative_position1).dot(obstacle_vector) / obstacle_vector.squaredNorm();
    const double dist_sq_line = (-relative_position1 - s * obstacle_vector).squaredNorm();
    Line line;

    if (s < 0 && dist_sq1 <= radius_sq) {
      // Collision with the left vertex; ignore if non-convex.
      if (obstacle1->is_convex) {
        line.point = Vec2(0, 0);
        line.direction = Vec2(-relative_position1.y(), relative_position1.x()).normalized();
        lines_.push_back(line);
      }
      return;
    }
    if (s > 1 && dist_sq2 <= radius_sq) {
      // Collision with the right vertex; ignore if non-convex or handled by the next edge.
      if (obstacle2->is_convex && det(relative_position2, obstacle2->unit_dir) >= 0) {
        line.point = Vec2(0, 0);
        line.direction = Vec2(-relative_position2.y(), relative_position2.x()).normalized();
        lines_.push_back(line);
      }
      return;
    }
    if (s >= 0 && s <= 1 && dist_sq_line <= radius_sq) {
      // Collision with the obstacle segment.
      line.point = Vec2(0, 0);
      line.direction = -obstacle1->unit_dir;
      lines_.push_back(line);
      return;
    }

    // No collision: compute the legs. Seen obliquely, both legs can come from one vertex; legs
    // extend the cut-off line at a non-convex vertex.
    Vec2 left_leg_direction, right_leg_direction;
    auto left_leg = [&](const Vec2& rp, double dsq) {
      const double leg = std::sqrt(dsq - radius_sq);
      return Vec2(Vec2(rp.x() * leg - rp.y() * radius, rp.x() * radius + rp.y() * leg) / dsq);
    };
    auto right_leg = [&](const Vec2& rp, double dsq) {
      const double leg = std::sqrt(dsq - radius_sq);
      return Vec2(Vec2(rp.x() * leg + rp.y() * radius, -rp.x() * radius + rp.y() * leg) / dsq);
    };
    if (s < 0 && dist_sq_line <= radius_sq) {
      // Seen obliquely: the left vertex defines the velocity obstacle.
      if (!obstacle1->is_convex) return;
      obstacle2 = obstacle1;
      left_leg_direction = left_leg(relative_position1, dist_sq1);
      right_leg_direction = right_leg(relative_position1, dist_sq1);
    } else if (s > 1 && dist_sq_line <= radius_sq) {
      // Seen obliquely: the right vertex defines the velocity obstacle.
      if (!obstacle2->is_convex) return;
      obstacle1 = obstacle2;
      left_leg_direction = left_leg(relative_position2, dist_sq2);
      right_leg_direction = right_leg(relative_position2, dist_sq2);
    } else {
      left_leg_direction = obstacle1->is_convex ? left_leg(relative_position1, dist_sq1)
                                                : Vec2(-obstacle1->unit_dir);
      right_leg_direction =
          obstacle2->is_convex ? right_leg(relative_position2, dist_sq2) : obstacle1->unit_dir;
    }

    // A leg can never point into the neighbouring edge at a convex vertex: take that edge's
    // cut-off line instead; if the velocity projects on such a "foreign" leg, add no line.
    const ObstacleVertex& left_neighbor = obstacles_[obstacle1->prev];
    bool is_left_leg_foreign = false, is_right_leg_foreign = false;
    if (obstacle1->is_convex && det(left_leg_direction, -left_neighbor.unit_dir) >= 0) {
      left_leg_direction = -left_neighbor.unit_dir;
      is_left_leg_foreign = true;
    }
    if (obstacle2->is_convex && det(right_leg_direction, obstacle2->unit_dir) <= 0) {
      right_leg_direction = obstacle2->unit_dir;
      is_right_leg_foreign = true;
    }

    const Vec2 left_cutoff = inv_time_horizon_obst * (obstacle1->point - position);
    const Vec2 right_cutoff = inv_time_horizon_obst * (obstacle2->point - position);
    const Vec2 cutoff_vec = right_cutoff - left_cutoff;
    const bool same = obstacle1 == obstacle2;
    const double t = same ? 0.5 : (velocity - left_cutoff).dot(cutoff_vec) / cutoff_vec.squaredNorm();
    const double t_left = (velocity - left_cutoff).dot(left_leg_direction);
    const double t_right = (velocity - right_cutoff).dot(right_leg_direction);

    if ((t < 0 && t_left < 0) || (same && t_left < 0 && t_right < 0)) {
      // Project on the left cut-off circle.
      const Vec2 unit_w = (velocity - left_cutoff).normalized();
      line.direction = Vec2(unit_w.y(), -unit_w.x());
      line.point = left_cutoff + radius * inv_time_horizon_obst * unit_w;
      lines_.push_back(line);
      return;
    }
    if (t > 1 && t_right < 0) {
      // Project on the right cut-off circle.
      const Vec2 unit_w = (velocity - right_cutoff).normalized();
      line.direction = Vec2(unit_w.y(), -unit_w.x());
      line.point = right_cutoff + radius * inv_time_horizon_obst * unit_w;
      lines_.push_back(line);
      return;
    }

    // Project on the left leg, the right leg or the cut-off line, whichever is closest.
    const double inf = std::numeric_limits<double>::infinity();
    const double dist_sq_cutoff = (t < 0 || t > 1 || same)
                                      ? inf
                                      : (velocity - (left_cutoff + t * cutoff_vec)).squaredNorm();
    const double dist_sq_left =
        t_left < 0 ? inf : (velocity - (left_cutoff + t_left * left_leg_direction)).squaredNorm();
    const double dist_sq_right =
        t_right < 0 ? inf
                    : (velocity - (right_cutoff + t_right * right_leg_direction)).squaredNorm();

    if (dist_sq_cutoff <= dist_sq_left && dist_sq_cutoff <= dist_sq_right) {
      line.direction = -obstacle1->unit_dir;
      line.point = left_cutoff +
                   radius * inv_time_horizon_obst * Vec2(-line.direction.y(), line.direction.x());
      lines_.push_back(line);
    } else if (dist_sq_left <= dist_sq_right) {
      if (is_left_leg_foreign) return;
      line.direction = left_leg_direction;
      line.point = left_cutoff +
                   radius * inv_time_horizon_obst * Vec2(-line.direction.y(), line.direction.x());
      lines_.push_back(line);
    } else {
      if (is_right_leg_foreign) return;
      line.direction = -right_leg_direction;
      line.point = right_cutoff +
                   radius * inv_time_horizon_obst * Vec2(-line.direction.y(), line.direction.x());
      lines_.push_back(line);
    }
  }

  OrcaParams params_;
  std::vector<ObstacleVertex> obstacles_;
  NeighbourGrid grid_;
  // Scratch space reused across agents (one model per episode: no sharing between threads).
  std::vector<std::pair<double, int>> obstacle_neighbors_;
  std::vector<std::pair<double, size_t>> agent_neighbors_;
  std::vector<Line> lines_;
};

}  // namespace

std::unique_ptr<CrowdModel> make_orca_model(const scenarios::Component& spec,
                                            const sim::StaticMap& map) {
  const scenarios::Value& p = spec.params;
  p.check_keys({"neighbor_dist", "max_neighbors", "time_horizon", "time_horizon_obst", "radius",
                "max_speed", "kinematic"});
  OrcaParams o;
  o.neighbor_dist = p.number("neighbor_dist", o.neighbor_dist, 0.01, 1000);
  o.max_neighbors = static_cast<int>(p.integer("max_neighbors", o.max_neighbors, 0, 1000));
  o.time_horizon = p.number("time_horizon", o.time_horizon, 0.01, 1000);
  o.time_horizon_obst = p.number("time_horizon_obst", o.time_horizon_obst, 0.01, 1000);
  if (p.has("radius")) o.radius = p.number("radius", 0, 0.01, 10);
  if (p.has("max_speed")) o.max_speed = p.number("max_speed", 0, 0.01, 20);
  o.kinematic = p.boolean("kinematic", o.kinematic);
  return std::make_unique<OrcaModel>(o, map);
}

}  // namespace socnav::agents
