#include "agents/planning/path_smoothing.h"

#include <algorithm>
#include <cmath>

namespace socnav::agents {
namespace {

double angle_of(const sim::Vec2& v) { return std::atan2(v.y(), v.x()); }

void add_line(std::vector<sim::Pose2>& out, const sim::Vec2& a, const sim::Vec2& b, double step) {
  sim::Vec2 d = b - a;
  double len = d.norm();
  if (len < 1e-9) return;
  double heading = angle_of(d);
  int n = std::max(1, static_cast<int>(std::ceil(len / step)));
  for (int i = 1; i <= n; ++i) {
    sim::Vec2 p = a + d * (static_cast<double>(i) / n);
    out.push_back({p.x(), p.y(), heading});
  }
}

}  // namespace

std::vector<sim::Vec2> shortcut_path(const std::vector<sim::Vec2>& pts, const SegmentCheck& ok,
                                     const SegmentCost& cost) {
  if (pts.size() <= 2) return pts;
  std::vector<double> along(pts.size(), 0.0);  // cost of the original path up to each point
  for (size_t i = 1; i < pts.size(); ++i) along[i] = along[i - 1] + cost(pts[i - 1], pts[i]);
  std::vector<sim::Vec2> out{pts.front()};
  size_t i = 0;
  while (i + 1 < pts.size()) {
    size_t next = i + 1;
    for (size_t j = pts.size() - 1; j > i + 1; --j) {
      if (ok(pts[i], pts[j]) && cost(pts[i], pts[j]) <= along[j] - along[i] + 1e-9) {
        next = j;
        break;
      }
    }
    out.push_back(pts[next]);
    i = next;
  }
  return out;
}

std::vector<sim::Pose2> fillet_path(const std::vector<sim::Vec2>& pts, double radius, double step,
                                    const PointCheck& ok, double start_heading,
                                    double max_start_turn) {
  std::vector<sim::Pose2> out;
  if (pts.empty()) return out;
  out.push_back({pts[0].x(), pts[0].y(), start_heading});
  if (pts.size() == 1) return out;
  double first = angle_of(pts[1] - pts[0]);
  if (std::abs(sim::wrap_angle(first - start_heading)) > max_start_turn)
    out.push_back({pts[0].x(), pts[0].y(), first});  // turn on the spot first

  sim::Vec2 cursor = pts[0];  // where the straight part of the current segment starts
  for (size_t k = 1; k + 1 < pts.size(); ++k) {
    const sim::Vec2 &a = pts[k - 1], &b = pts[k], &c = pts[k + 1];
    sim::Vec2 u1 = (b - a).normalized(), u2 = (c - b).normalized();
    double cross = u1.x() * u2.y() - u1.y() * u2.x();
    double phi = std::abs(sim::wrap_angle(angle_of(u2) - angle_of(u1)));
    bool rounded = false;
    if (phi > 1e-3 && phi < M_PI - 1e-3) {
      double room = 0.5 * std::min((b - a).norm(), (c - b).norm());
      if (k == 1) room = std::min((b - cursor).norm(), 0.5 * (c - b).norm());
      double tan_half = std::tan(0.5 * phi);
      double rho = std::min(radius, room / tan_half);
      for (int attempt = 0; attempt < 3 && rho > 1e-3; ++attempt, rho *= 0.5) {
        double d = rho * tan_half;
        sim::Vec2 t1 = b - d * u1, t2 = b + d * u2;
        double side = cross > 0 ? 1.0 : -1.0;  // +1 turning left
        sim::Vec2 n1(-u1.y() * side, u1.x() * side);
        sim::Vec2 centre = t1 + rho * n1;
        double a0 = angle_of(t1 - centre);
        int n = std::max(2, static_cast<int>(std::ceil(rho * phi / step)));
        std::vector<sim::Pose2> arc;
        bool valid = true;
        for (int i = 0; i <= n && valid; ++i) {
          double ang = a0 + side * phi * i / n;
          sim::Vec2 p = centre + rho * sim::Vec2(std::cos(ang), std::sin(ang));
          valid = ok(p);
          arc.push_back({p.x(), p.y(), sim::wrap_angle(angle_of(u1) + side * phi * i / n)});
        }
        if (!valid) continue;
        add_line(out, cursor, t1, step);
        out.insert(out.end(), arc.begin() + 1, arc.end());
        cursor = t2;
        rounded = true;
        break;
      }
    }
    if (!rounded) {
      add_line(out, cursor, b, step);
      if (phi > 1e-3) out.push_back({b.x(), b.y(), angle_of(u2)});  // turn on the spot
      cursor = b;
    }
  }
  add_line(out, cursor, pts.back(), step);
  return out;
}

}  // namespace socnav::agents
