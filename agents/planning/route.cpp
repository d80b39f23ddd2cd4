#include "agents/planning/route.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace socnav::agents {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using OpenSet = std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>,
                                    std::greater<std::pair<double, int>>>;

// Dijkstra on the 8-connected grid (nx columns, cell size h) from the cells queued in `open`:
// `enterable(x, y)` says which cells may get a lower cost, `passable(x, y)` which cells a
// diagonal move may brush (diagonals never cut a blocked corner).
template <class Enterable, class Passable>
void expand(OpenSet& open, std::vector<double>& cost, int nx, double h, Enterable enterable,
            Passable passable) {
  const int dx8[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  const int dy8[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    auto [c, cell] = open.top();
    open.pop();
    if (c > cost[cell]) continue;
    const int x = cell % nx, y = cell / nx;
    for (int k = 0; k < 8; ++k) {
      const int u = x + dx8[k], v = y + dy8[k];
      if (!enterable(u, v)) continue;
      if (k >= 4 && (!passable(u, y) || !passable(x, v))) continue;
      const int n = v * nx + u;
      const double nc = c + (k < 4 ? h : h * M_SQRT2);
      if (nc < cost[n]) {
        cost[n] = nc;
        open.push({nc, n});
      }
    }
  }
}

double segment_distance(const sim::Segment& s, const sim::Segment& t) {
  if (sim::segments_intersect(s, t)) return 0.0;
  return std::min({sim::distance_to_segment(s.a, t), sim::distance_to_segment(s.b, t),
                   sim::distance_to_segment(t.a, s), sim::distance_to_segment(t.b, s)});
}

}  // namespace

RouteField::RouteField(const sim::StaticMap& map, sim::Vec2 goal, double clearance,
                       const std::vector<sim::Vec2>& include)
    : segments_(map.collision_segments()), obstacles_(map.obstacles), goal_(goal),
      clearance_(clearance) {
  auto b = map.bounds();
  double min_x = std::min(b[0], goal.x()), min_y = std::min(b[1], goal.y());
  double max_x = std::max(b[2], goal.x()), max_y = std::max(b[3], goal.y());
  for (const auto& p : include) {
    min_x = std::min(min_x, p.x());
    min_y = std::min(min_y, p.y());
    max_x = std::max(max_x, p.x());
    max_y = std::max(max_y, p.y());
  }
  // An open map (no walls): a generous box around the goal and the included points.
  double margin = segments_.empty() ? 10.0 : 1.0;
  min_x -= margin;
  min_y -= margin;
  max_x += margin;
  max_y += margin;
  while ((max_x - min_x) / h_ * (max_y - min_y) / h_ > 1.0e6) h_ *= 1.5;
  x0_ = min_x;
  y0_ = min_y;
  nx_ = static_cast<int>(std::ceil((max_x - min_x) / h_));
  ny_ = static_cast<int>(std::ceil((max_y - min_y) / h_));
  std::vector<std::uint8_t> free(static_cast<size_t>(nx_) * ny_, 1);

  // Block cells near each collider edge (only the edge's bounding box is visited).
  auto clamp_x = [&](double x) { return std::clamp(static_cast<int>((x - x0_) / h_), 0, nx_ - 1); };
  auto clamp_y = [&](double y) { return std::clamp(static_cast<int>((y - y0_) / h_), 0, ny_ - 1); };
  for (const auto& s : segments_) {
    int ix0 = clamp_x(std::min(s.a.x(), s.b.x()) - clearance), ix1 = clamp_x(std::max(s.a.x(), s.b.x()) + clearance);
    int iy0 = clamp_y(std::min(s.a.y(), s.b.y()) - clearance), iy1 = clamp_y(std::max(s.a.y(), s.b.y()) + clearance);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix)
        if (sim::distance_to_segment(centre(iy * nx_ + ix), s) < clearance) free[iy * nx_ + ix] = 0;
  }
  for (const auto& poly : obstacles_) {
    if (poly.empty()) continue;
    double px0 = kInf, py0 = kInf, px1 = -kInf, py1 = -kInf;
    for (const auto& q : poly) {
      px0 = std::min(px0, q.x());
      py0 = std::min(py0, q.y());
      px1 = std::max(px1, q.x());
      py1 = std::max(py1, q.y());
    }
    for (int iy = clamp_y(py0); iy <= clamp_y(py1); ++iy)
      for (int ix = clamp_x(px0); ix <= clamp_x(px1); ++ix)
        if (sim::point_in_polygon(centre(iy * nx_ + ix), poly)) free[iy * nx_ + ix] = 0;
  }

  cost_.assign(free.size(), kInf);
  // Dijkstra from the goal (8-connected).
  int start = cell_of(goal);
  if (start < 0 || !free[start]) {
    // The goal hugs a wall: start from the nearest free cell in a small neighbourhood.
    start = -1;
    double best = kInf;
    int gx = clamp_x(goal.x()), gy = clamp_y(goal.y());
    for (int dy = -5; dy <= 5; ++dy)
      for (int dx = -5; dx <= 5; ++dx) {
        int x = gx + dx, y = gy + dy;
        if (x < 0 || y < 0 || x >= nx_ || y >= ny_ || !free[y * nx_ + x]) continue;
        double d = (centre(y * nx_ + x) - goal).norm();
        if (d < best) {
          best = d;
          start = y * nx_ + x;
        }
      }
  }
  if (start < 0) return;  // unreachable goal: every cost stays +inf
  start_ = start;
  OpenSet open;
  cost_[start] = (centre(start) - goal).norm();
  open.push({cost_[start], start});
  auto walkable = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < nx_ && y < ny_ && free[y * nx_ + x];
  };
  expand(open, cost_, nx_, h_, walkable, walkable);
}

RouteField::RouteField(const RouteField& base, const std::vector<Disc>& discs, sim::Vec2 c,
                       double window)
    : RouteField(base) {
  discs_.insert(discs_.end(), discs.begin(), discs.end());
  if (nx_ == 0 || discs.empty()) return;
  auto clamp_x = [&](double x) { return std::clamp(static_cast<int>((x - x0_) / h_), 0, nx_ - 1); };
  auto clamp_y = [&](double y) { return std::clamp(static_cast<int>((y - y0_) / h_), 0, ny_ - 1); };
  const int ix0 = clamp_x(c.x() - window), ix1 = clamp_x(c.x() + window);
  const int iy0 = clamp_y(c.y() - window), iy1 = clamp_y(c.y() + window);
  const int wx = ix1 - ix0 + 1, wy = iy1 - iy0 + 1;
  auto inside = [&](int x, int y) { return x >= ix0 && x <= ix1 && y >= iy0 && y <= iy1; };
  // Free cells of the window: reachable in the base field and outside every disc.
  std::vector<std::uint8_t> free(static_cast<size_t>(wx) * wy, 0);
  for (int y = iy0; y <= iy1; ++y)
    for (int x = ix0; x <= ix1; ++x) {
      int n = y * nx_ + x;
      free[(y - iy0) * wx + (x - ix0)] = std::isfinite(base.cost_[n]) ? 1 : 0;
      cost_[n] = kInf;
    }
  for (const auto& d : discs) {
    for (int y = std::max(iy0, clamp_y(d.centre.y() - d.radius)); y <= std::min(iy1, clamp_y(d.centre.y() + d.radius)); ++y)
      for (int x = std::max(ix0, clamp_x(d.centre.x() - d.radius)); x <= std::min(ix1, clamp_x(d.centre.x() + d.radius)); ++x)
        if ((centre(y * nx_ + x) - d.centre).norm() < d.radius) free[(y - iy0) * wx + (x - ix0)] = 0;
  }
  auto is_free = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return false;
    if (inside(x, y)) return free[(y - iy0) * wx + (x - ix0)] != 0;
    return std::isfinite(base.cost_[y * nx_ + x]);
  };
  OpenSet open;
  // Seeds: the ring just outside the window (base costs, fixed) and the goal's cell.
  for (int y = iy0 - 1; y <= iy1 + 1; ++y)
    for (int x = ix0 - 1; x <= ix1 + 1; ++x) {
      if (inside(x, y) || x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
      int n = y * nx_ + x;
      if (std::isfinite(cost_[n])) open.push({cost_[n], n});
    }
  if (start_ >= 0 && inside(start_ % nx_, start_ / nx_)) {
    cost_[start_] = base.cost_[start_];
    open.push({cost_[start_], start_});
  }
  // Only the window's costs change; its ring and the rest keep the base costs.
  expand(open, cost_, nx_, h_, [&](int x, int y) { return inside(x, y) && is_free(x, y); }, is_free);
}

int RouteField::cell_of(sim::Vec2 p) const {
  int ix = static_cast<int>(std::floor((p.x() - x0_) / h_));
  int iy = static_cast<int>(std::floor((p.y() - y0_) / h_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return -1;
  return iy * nx_ + ix;
}

sim::Vec2 RouteField::centre(int cell) const {
  return {x0_ + (cell % nx_ + 0.5) * h_, y0_ + (cell / nx_ + 0.5) * h_};
}

int RouteField::attach(sim::Vec2 p) const {
  int c = cell_of(p);
  if (c >= 0 && std::isfinite(cost_[c])) return c;
  // Hugging a wall (inside the clearance band): the reachable cell nearest p.
  int ix = static_cast<int>(std::floor((p.x() - x0_) / h_));
  int iy = static_cast<int>(std::floor((p.y() - y0_) / h_));
  int best = -1;
  double best_d = kInf;
  const int reach = std::max(3, static_cast<int>(std::ceil(clearance_ / h_)) + 2);
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) {
      int x = ix + dx, y = iy + dy;
      if (x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
      int n = y * nx_ + x;
      if (!std::isfinite(cost_[n])) continue;
      double d = (centre(n) - p).norm();
      if (d < best_d) {
        best_d = d;
        best = n;
      }
    }
  return best;
}

double RouteField::cost_to_go(sim::Vec2 p) const {
  if (nx_ == 0) return kInf;
  // Bilinear interpolation between the four surrounding cell centres when all are reachable.
  double fx = (p.x() - x0_) / h_ - 0.5, fy = (p.y() - y0_) / h_ - 0.5;
  int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
  if (ix >= 0 && iy >= 0 && ix + 1 < nx_ && iy + 1 < ny_) {
    double c00 = cost_[iy * nx_ + ix], c10 = cost_[iy * nx_ + ix + 1];
    double c01 = cost_[(iy + 1) * nx_ + ix], c11 = cost_[(iy + 1) * nx_ + ix + 1];
    if (std::isfinite(c00) && std::isfinite(c10) && std::isfinite(c01) && std::isfinite(c11)) {
      double u = fx - ix, v = fy - iy;
      return (1 - u) * (1 - v) * c00 + u * (1 - v) * c10 + (1 - u) * v * c01 + u * v * c11;
    }
  }
  int c = attach(p);
  if (c < 0) return kInf;
  return cost_[c] + (centre(c) - p).norm();
}

sim::Vec2 RouteField::lookahead(sim::Vec2 p, double distance) const {
  // In sight of the goal (the usual case): the straight line, exactly.
  double r = std::max(0.0, std::min(clearance_, wall_distance(p) - 0.01));
  sim::Vec2 to_goal = goal_ - p;
  if (segment_free(p, goal_, r)) {
    if (to_goal.norm() <= distance) return goal_;
    return p + distance * to_goal.normalized();
  }
  int cell = attach(p);
  if (cell < 0) {
    return to_goal.norm() <= distance ? goal_ : sim::Vec2(p + distance * to_goal.normalized());
  }
  // Descend the cost field; keep the farthest descent point still in straight sight of p.
  const int dx8[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  const int dy8[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  sim::Vec2 last_visible = centre(cell);
  // Hard by an inner corner, every straight line to the descent ahead may cut the corner, so the
  // farthest visible point stays next to p and a sub-goal there is "already reached" (the robot
  // froze at blind_corner's corner). Then the descent point kMinAhead m on is used instead:
  // its cells are free, and a planner searches round the corner to it.
  constexpr double kMinAhead = 0.6;  // m
  sim::Vec2 descent_ahead = last_visible;
  bool have_descent_ahead = false;
  auto result = [&] {
    return (last_visible - p).norm() < kMinAhead && have_descent_ahead ? descent_ahead : last_visible;
  };
  double travelled = (centre(cell) - p).norm();
  for (int guard = 0; guard < nx_ * ny_; ++guard) {
    int x = cell % nx_, y = cell / nx_;
    int next = -1;
    double best = cost_[cell];
    for (int k = 0; k < 8; ++k) {
      int u = x + dx8[k], v = y + dy8[k];
      if (u < 0 || v < 0 || u >= nx_ || v >= ny_) continue;
      int n = v * nx_ + u;
      if (cost_[n] < best) {
        best = cost_[n];
        next = n;
      }
    }
    if (next < 0) {
      // At the goal's cell. The goal itself only if p sees it, by the clearance the goal's own
      // walls leave (the first check above failed at r): elsewhere its straight line cut a
      // door jamb, every forward rollout hit it, and the oracle stood at entering_elevator's
      // door until the time limit.
      bool goal_in_sight = segment_free(p, goal_, std::max(0.0, std::min(r, wall_distance(goal_) - 0.01)));
      return goal_in_sight && travelled + (goal_ - centre(cell)).norm() <= distance ? goal_ : result();
    }
    travelled += (centre(next) - centre(cell)).norm();
    cell = next;
    if (segment_free(p, centre(cell), r)) last_visible = centre(cell);
    if (!have_descent_ahead && (centre(cell) - p).norm() >= std::min(distance, kMinAhead)) {
      descent_ahead = centre(cell);
      have_descent_ahead = true;
    }
    if (travelled >= distance) return result();
  }
  return result();
}

sim::Vec2 RouteField::direction(sim::Vec2 p) const {
  sim::Vec2 d = lookahead(p, 1.0) - p;
  if (d.norm() < 1e-6) d = goal_ - p;
  if (d.norm() < 1e-6) return {1, 0};
  return d.normalized();
}

double RouteField::wall_distance(sim::Vec2 p) const {
  double best = kInf;
  for (const auto& s : segments_) best = std::min(best, sim::distance_to_segment(p, s));
  for (const auto& poly : obstacles_)
    if (sim::point_in_polygon(p, poly)) return -best;
  return best;
}

bool RouteField::segment_free(sim::Vec2 a, sim::Vec2 b, double radius) const {
  sim::Segment path{a, b};
  for (const auto& s : segments_)
    if (segment_distance(path, s) < radius) return false;
  for (const auto& poly : obstacles_)
    if (sim::point_in_polygon(a, poly) || sim::point_in_polygon(b, poly)) return false;
  for (const auto& d : discs_) {
    if ((a - d.centre).norm() < d.radius) continue;  // leaving a disc is allowed
    if (sim::distance_to_segment(d.centre, path) < d.radius) return false;
  }
  return true;
}

RouteBlockers standing_blockers(const sim::Snapshot& snap, const std::vector<bool>& seen) {
  constexpr double kBlockerReach = 6.0;    // m, only blockers this near the robot
  constexpr double kBlockerMargin = 0.15;  // m, surface gap the people-aware route keeps
  constexpr double kPlannerMargin = 0.10;  // m, the OMPL planner's standing_margin
  RouteBlockers out;
  const sim::Vec2 here = snap.robot.pose.position();
  struct GroupSum { sim::Vec2 sum{0, 0}; int n = 0; bool standing = true; };
  std::vector<GroupSum> groups;
  for (size_t i = 0; i < snap.people.size(); ++i) {
    const auto& p = snap.people[i];
    if (!p.active || !seen[i]) continue;
    double radius = i < snap.attributes.size() ? snap.attributes[i].radius : 0.25;
    bool standing = p.velocity.norm() < kStandingSpeed;
    if (p.group >= 0) {
      if (static_cast<int>(groups.size()) <= p.group) groups.resize(p.group + 1);
      groups[p.group].sum += p.position;
      groups[p.group].n++;
      groups[p.group].standing = groups[p.group].standing && standing;
    }
    if (standing && (p.position - here).norm() < kBlockerReach) {
      out.soft.push_back({p.position, snap.robot.radius + radius + kBlockerMargin});
      out.hard.push_back({p.position, snap.robot.radius + radius + kPlannerMargin});
    }
  }
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const GroupSum& gs = groups[gi];
    if (gs.n < 2 || !gs.standing) continue;
    sim::Vec2 centre = gs.sum / gs.n;
    if ((centre - here).norm() > kBlockerReach) continue;
    double spread = 0;
    for (size_t i = 0; i < snap.people.size(); ++i)
      if (snap.people[i].active && seen[i] && snap.people[i].group == static_cast<int>(gi))
        spread += (snap.people[i].position - centre).norm() / gs.n;
    double r = spread - snap.robot.radius;  // the o-space, short of where a member stands
    if (r > 0.2) out.soft.push_back({centre, r});
  }
  return out;
}

std::unique_ptr<RouteField> people_aware_route(const RouteField& base, const RouteBlockers& blockers,
                                               sim::Vec2 robot) {
  if (blockers.soft.empty()) return nullptr;
  return std::make_unique<RouteField>(base, blockers.soft, robot, kPeopleAwareWindow);
}

}  // namespace socnav::agents
