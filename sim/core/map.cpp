#include "sim/core/map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace socnav::sim {

const char* to_string(Surface s) {
  switch (s) {
    case Surface::kSidewalk: return "sidewalk";
    case Surface::kRoad: return "road";
    case Surface::kGrass: return "grass";
    case Surface::kIndoor: return "indoor";
    case Surface::kCrosswalk: return "crosswalk";
  }
  return "sidewalk";
}

std::vector<Segment> StaticMap::collision_segments() const {
  std::vector<Segment> out;
  for (const auto& w : walls) out.push_back(w.segment);
  for (const auto& poly : obstacles) {
    for (size_t i = 0; i < poly.size(); ++i) out.push_back({poly[i], poly[(i + 1) % poly.size()]});
  }
  return out;
}

std::array<double, 4> StaticMap::bounds() const {
  double inf = std::numeric_limits<double>::infinity();
  std::array<double, 4> b{inf, inf, -inf, -inf};
  auto grow = [&](const Vec2& p) {
    b[0] = std::min(b[0], p.x());
    b[1] = std::min(b[1], p.y());
    b[2] = std::max(b[2], p.x());
    b[3] = std::max(b[3], p.y());
  };
  for (const auto& s : collision_segments()) {
    grow(s.a);
    grow(s.b);
  }
  for (const auto& r : regions)
    for (const auto& p : r.polygon) grow(p);
  return b;
}

double distance_to_segment(const Vec2& p, const Segment& s) {
  Vec2 d = s.b - s.a;
  double len2 = d.squaredNorm();
  double t = len2 > 0 ? std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (s.a + t * d)).norm();
}

static double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

bool segments_intersect(const Segment& s1, const Segment& s2) {
  Vec2 r = s1.b - s1.a, s = s2.b - s2.a;
  double denom = cross(r, s);
  Vec2 qp = s2.a - s1.a;
  if (std::abs(denom) < 1e-12) {
    if (std::abs(cross(qp, r)) > 1e-12) return false;  // parallel, apart
    double rr = r.squaredNorm();
    if (rr < 1e-24) return (s1.a - s2.a).norm() < 1e-9;
    double t0 = qp.dot(r) / rr, t1 = t0 + s.dot(r) / rr;
    return std::max(t0, t1) >= 0 && std::min(t0, t1) <= 1;  // collinear overlap
  }
  double t = cross(qp, s) / denom, u = cross(qp, r) / denom;
  return t >= 0 && t <= 1 && u >= 0 && u <= 1;
}

bool point_in_polygon(const Vec2& p, const std::vector<Vec2>& poly) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 &a = poly[i], &b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

double distance_to_map(const Vec2& p, const StaticMap& map) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : map.collision_segments()) best = std::min(best, distance_to_segment(p, s));
  return best;
}

bool inside_obstacle(const Vec2& p, const StaticMap& map) {
  for (const auto& poly : map.obstacles)
    if (point_in_polygon(p, poly)) return true;
  return false;
}

bool line_of_sight(const Vec2& a, const Vec2& b, const StaticMap& map) {
  Segment ray{a, b};
  for (const auto& s : map.collision_segments())
    if (segments_intersect(ray, s)) return false;
  return true;
}

}  // namespace socnav::sim
