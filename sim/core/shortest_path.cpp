#include "sim/core/shortest_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

namespace socnav::sim {
namespace {

constexpr double kTolerance = 1e-9;       // m, slack on exact clearance comparisons
constexpr double kMaxCells = 4e6;         // grid size cap
constexpr double kFinestCell = 0.02;      // m
constexpr double kCoarsestCell = 0.05;    // m (unless the cell cap forces coarser)
constexpr double kCentreToCorner = 0.71;  // > sqrt(2)/2: a diagonal move never crosses a wall
constexpr int kTightenRounds = 5;         // corner subdivision rounds
constexpr int kRelaxPasses = 30;

double segment_distance(const Segment& s, const Segment& t) {
  if (segments_intersect(s, t)) return 0.0;
  return std::min({distance_to_segment(s.a, t), distance_to_segment(s.b, t),
                   distance_to_segment(t.a, s), distance_to_segment(t.b, s)});
}

bool clear_of(const std::vector<Segment>& segments, const std::vector<std::vector<Vec2>>& obstacles,
              Vec2 a, Vec2 b, double clearance) {
  Segment ab{a, b};
  for (const auto& s : segments) {
    if (segments_intersect(ab, s)) return false;
    if (clearance > 0 && segment_distance(ab, s) < clearance - kTolerance) return false;
  }
  // No edge is crossed, so the whole segment is inside an obstacle iff `a` is.
  for (const auto& poly : obstacles)
    if (point_in_polygon(a, poly)) return false;
  return true;
}

double polyline_length(const std::vector<Vec2>& p) {
  double l = 0;
  for (size_t i = 0; i + 1 < p.size(); ++i) l += (p[i + 1] - p[i]).norm();
  return l;
}

// Turn angle at an interior vertex (rad, 0 = straight on).
double turn_angle(const Vec2& a, const Vec2& v, const Vec2& b) {
  Vec2 d1 = v - a, d2 = b - v;
  if (d1.norm() < 1e-12 || d2.norm() < 1e-12) return 0;
  double c = d1.dot(d2) / (d1.norm() * d2.norm());
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace

bool segment_clear(const StaticMap& map, Vec2 a, Vec2 b, double clearance) {
  return clear_of(map.collision_segments(), map.obstacles, a, b, clearance);
}

ClearanceGrid::ClearanceGrid(const StaticMap& map, double clearance,
                             const std::vector<Vec2>& include)
    : segments_(map.collision_segments()),
      obstacles_(map.obstacles),
      clearance_(std::max(0.0, clearance)) {
  double inf = std::numeric_limits<double>::infinity();
  double lo_x = inf, lo_y = inf, hi_x = -inf, hi_y = -inf;
  auto grow = [&](const Vec2& p) {
    lo_x = std::min(lo_x, p.x());
    lo_y = std::min(lo_y, p.y());
    hi_x = std::max(hi_x, p.x());
    hi_y = std::max(hi_y, p.y());
  };
  for (const auto& s : segments_) {
    grow(s.a);
    grow(s.b);
  }
  for (const auto& p : include) grow(p);
  if (!(lo_x <= hi_x)) grow(Vec2(0, 0));

  h_ = std::clamp(1.4 * clearance_, kFinestCell, kCoarsestCell);
  double margin = clearance_ + 3 * kCoarsestCell;
  double w = hi_x - lo_x + 2 * margin, hgt = hi_y - lo_y + 2 * margin;
  if (w * hgt / (h_ * h_) > kMaxCells) h_ = std::sqrt(w * hgt / kMaxCells);
  margin = clearance_ + 3 * h_;
  x0_ = lo_x - margin;
  y0_ = lo_y - margin;
  nx_ = static_cast<int>(std::ceil((hi_x - lo_x + 2 * margin) / h_)) + 1;
  ny_ = static_cast<int>(std::ceil((hi_y - lo_y + 2 * margin) / h_)) + 1;
}

void ClearanceGrid::rasterise() const {
  if (!free_.empty()) return;
  const double inf = std::numeric_limits<double>::infinity();
  free_.assign(static_cast<size_t>(nx_) * ny_, 1);

  const double grid_clearance = std::max(clearance_, kCentreToCorner * h_);
  auto cell_range = [&](double lo, double hi, double origin, int n) {
    int a = std::max(0, static_cast<int>(std::floor((lo - origin) / h_)));
    int b = std::min(n - 1, static_cast<int>(std::ceil((hi - origin) / h_)));
    return std::make_pair(a, b);
  };
  for (const auto& s : segments_) {
    auto [ix0, ix1] = cell_range(std::min(s.a.x(), s.b.x()) - grid_clearance,
                                 std::max(s.a.x(), s.b.x()) + grid_clearance, x0_, nx_);
    auto [iy0, iy1] = cell_range(std::min(s.a.y(), s.b.y()) - grid_clearance,
                                 std::max(s.a.y(), s.b.y()) + grid_clearance, y0_, ny_);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix)
        if (distance_to_segment(centre(index(ix, iy)), s) < grid_clearance)
          free_[index(ix, iy)] = 0;
  }
  for (const auto& poly : obstacles_) {
    if (poly.empty()) continue;
    double px0 = inf, py0 = inf, px1 = -inf, py1 = -inf;
    for (const auto& p : poly) {
      px0 = std::min(px0, p.x());
      py0 = std::min(py0, p.y());
      px1 = std::max(px1, p.x());
      py1 = std::max(py1, p.y());
    }
    auto [ix0, ix1] = cell_range(px0, px1, x0_, nx_);
    auto [iy0, iy1] = cell_range(py0, py1, y0_, ny_);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix)
        if (point_in_polygon(centre(index(ix, iy)), poly)) free_[index(ix, iy)] = 0;
  }
}

Vec2 ClearanceGrid::centre(int cell) const {
  int ix = cell % nx_, iy = cell / nx_;
  return {x0_ + (ix + 0.5) * h_, y0_ + (iy + 0.5) * h_};
}

bool ClearanceGrid::point_free(Vec2 p) const {
  for (const auto& s : segments_)
    if (distance_to_segment(p, s) < clearance_ - kTolerance || distance_to_segment(p, s) == 0)
      return false;
  for (const auto& poly : obstacles_)
    if (point_in_polygon(p, poly)) return false;
  return true;
}

bool ClearanceGrid::segment_free(Vec2 a, Vec2 b) const {
  return clear_of(segments_, obstacles_, a, b, clearance_);
}

int ClearanceGrid::attach(Vec2 p) const {
  rasterise();
  int cx = std::clamp(static_cast<int>(std::floor((p.x() - x0_) / h_)), 0, nx_ - 1);
  int cy = std::clamp(static_cast<int>(std::floor((p.y() - y0_) / h_)), 0, ny_ - 1);
  int r = 3 + static_cast<int>(std::ceil(std::max(clearance_, kCentreToCorner * h_) / h_));
  std::vector<std::pair<double, int>> candidates;
  for (int iy = std::max(0, cy - r); iy <= std::min(ny_ - 1, cy + r); ++iy)
    for (int ix = std::max(0, cx - r); ix <= std::min(nx_ - 1, cx + r); ++ix) {
      int c = index(ix, iy);
      if (free_[c]) candidates.emplace_back((centre(c) - p).squaredNorm(), c);
    }
  std::sort(candidates.begin(), candidates.end());
  for (const auto& [d2, c] : candidates)
    if (segment_free(p, centre(c))) return c;
  return -1;
}

void ClearanceGrid::compute_components() const {
  if (!component_.empty()) return;
  rasterise();
  component_.assign(free_.size(), -1);
  int label = 0;
  std::vector<int> stack;
  for (int start = 0; start < static_cast<int>(free_.size()); ++start) {
    if (!free_[start] || component_[start] >= 0) continue;
    component_[start] = label;
    stack.push_back(start);
    while (!stack.empty()) {
      int c = stack.back();
      stack.pop_back();
      int ix = c % nx_, iy = c / nx_;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int jx = ix + dx, jy = iy + dy;
          if ((dx == 0 && dy == 0) || jx < 0 || jy < 0 || jx >= nx_ || jy >= ny_) continue;
          int n = index(jx, jy);
          if (free_[n] && component_[n] < 0) {
            component_[n] = label;
            stack.push_back(n);
          }
        }
    }
    ++label;
  }
}

bool ClearanceGrid::reachable(Vec2 from, Vec2 to) const {
  if (!point_free(from) || !point_free(to)) return false;
  if (segment_free(from, to)) return true;
  int a = attach(from), b = attach(to);
  if (a < 0 || b < 0) return false;
  compute_components();
  return component_[a] == component_[b];
}

std::vector<int> ClearanceGrid::astar(int start, int goal) const {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> g(free_.size(), inf);
  std::vector<int> parent(free_.size(), -1);
  std::vector<std::uint8_t> closed(free_.size(), 0);
  const int gx = goal % nx_, gy = goal / nx_;
  auto heuristic = [&](int c) {  // octile distance, consistent on the 8-connected grid
    double dx = std::abs(c % nx_ - gx), dy = std::abs(c / nx_ - gy);
    return h_ * (std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy));
  };
  using Entry = std::pair<double, int>;  // (f, cell); ties broken by cell index: deterministic
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  g[start] = 0;
  open.emplace(heuristic(start), start);
  while (!open.empty()) {
    int c = open.top().second;
    open.pop();
    if (closed[c]) continue;
    closed[c] = 1;
    if (c == goal) break;
    int ix = c % nx_, iy = c / nx_;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        int jx = ix + dx, jy = iy + dy;
        if ((dx == 0 && dy == 0) || jx < 0 || jy < 0 || jx >= nx_ || jy >= ny_) continue;
        int n = index(jx, jy);
        if (!free_[n] || closed[n]) continue;
        double cost = g[c] + h_ * ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
        if (cost < g[n]) {
          g[n] = cost;
          parent[n] = c;
          open.emplace(cost + heuristic(n), n);
        }
      }
  }
  if (!closed[goal]) return {};
  std::vector<int> cells;
  for (int c = goal; c != -1; c = parent[c]) cells.push_back(c);
  std::reverse(cells.begin(), cells.end());
  return cells;
}

std::vector<Vec2> ClearanceGrid::tighten(std::vector<Vec2> p) const {
  // 1. Shortcuts: from each anchor, walk forward while the straight segment stays clear.
  std::vector<Vec2> out{p.front()};
  for (size_t i = 0; i + 1 < p.size();) {
    size_t j = i + 1;
    while (j + 1 < p.size() && segment_free(p[i], p[j + 1])) ++j;
    out.push_back(p[j]);
    i = j;
  }
  p = std::move(out);

  auto relax = [&] {
    for (int pass = 0; pass < kRelaxPasses; ++pass) {
      double moved = 0;
      for (size_t i = 1; i + 1 < p.size(); ++i) {
        const Vec2 a = p[i - 1], b = p[i + 1], v = p[i];
        // Move v toward its projection on a-b: |a-v| + |v-b| decreases monotonically on the way.
        Vec2 ab = b - a;
        double t =
            ab.squaredNorm() > 0 ? std::clamp((v - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
        Vec2 target = a + t * ab;
        if ((target - v).norm() < 1e-7) continue;
        auto ok = [&](double s) {
          Vec2 q = v + s * (target - v);
          return segment_free(a, q) && segment_free(q, b);
        };
        double lo = 0, hi = 1;
        if (ok(1)) {
          lo = 1;
        } else {
          for (int k = 0; k < 12; ++k) {
            double mid = 0.5 * (lo + hi);
            (ok(mid) ? lo : hi) = mid;
          }
        }
        if (lo > 0) {
          Vec2 q = v + lo * (target - v);
          moved = std::max(moved, (q - v).norm());
          p[i] = q;
        }
      }
      if (moved < 1e-6) break;
    }
  };
  auto prune = [&] {
    std::vector<Vec2> kept{p.front()};
    for (size_t i = 1; i + 1 < p.size(); ++i) {
      if (!segment_free(kept.back(), p[i + 1])) kept.push_back(p[i]);
    }
    kept.push_back(p.back());
    p = std::move(kept);
  };

  relax();
  prune();
  // 2. Corner subdivision: split the segments at every bend so the path can wrap the inflated
  //    corner (a circular arc) with more, shorter chords; relax again.
  for (int round = 0; round < kTightenRounds; ++round) {
    std::vector<Vec2> split{p.front()};
    for (size_t i = 0; i + 1 < p.size(); ++i) {
      bool bend_a = i > 0 && turn_angle(p[i - 1], p[i], p[i + 1]) > 1e-3;
      bool bend_b = i + 2 < p.size() && turn_angle(p[i], p[i + 1], p[i + 2]) > 1e-3;
      if ((bend_a || bend_b) && (p[i + 1] - p[i]).norm() > 1e-3)
        split.push_back(0.5 * (p[i] + p[i + 1]));
      split.push_back(p[i + 1]);
    }
    p = std::move(split);
    relax();
  }
  prune();
  return p;
}

std::vector<Vec2> ClearanceGrid::path(Vec2 from, Vec2 to) const {
  if (!point_free(from) || !point_free(to)) return {};
  if (segment_free(from, to)) return {from, to};
  int a = attach(from), b = attach(to);
  if (a < 0 || b < 0) return {};
  compute_components();
  if (component_[a] != component_[b]) return {};
  std::vector<int> cells = astar(a, b);
  if (cells.empty()) return {};
  std::vector<Vec2> points{from};
  for (int c : cells) points.push_back(centre(c));
  points.push_back(to);
  return tighten(std::move(points));
}

std::vector<Vec2> shortest_path(const StaticMap& map, Vec2 from, Vec2 to, double clearance) {
  clearance = std::max(0.0, clearance);
  auto segments = map.collision_segments();
  auto point_ok = [&](const Vec2& p) {
    for (const auto& s : segments)
      if (distance_to_segment(p, s) < clearance - kTolerance || distance_to_segment(p, s) == 0)
        return false;
    return !inside_obstacle(p, map);
  };
  if (!point_ok(from) || !point_ok(to)) return {};
  if (clear_of(segments, map.obstacles, from, to, clearance)) return {from, to};
  return ClearanceGrid(map, clearance, {from, to}).path(from, to);
}

double shortest_path_length(const StaticMap& map, Vec2 from, Vec2 to, double clearance) {
  auto p = shortest_path(map, from, to, clearance);
  if (p.empty()) return std::numeric_limits<double>::infinity();
  return polyline_length(p);
}

}  // namespace socnav::sim
