#include "render/topdown.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgproc.hpp>

namespace socnav::render {
namespace {

cv::Scalar bgr(int r, int g, int b) { return cv::Scalar(b, g, r); }
cv::Scalar bgr(const sim::Rgb& c) { return bgr(c.r, c.g, c.b); }

cv::Scalar surface_colour(sim::Surface s) {
  switch (s) {
    case sim::Surface::kSidewalk: return bgr(196, 194, 188);
    case sim::Surface::kRoad: return bgr(92, 94, 98);
    case sim::Surface::kGrass: return bgr(112, 150, 80);
    case sim::Surface::kIndoor: return bgr(214, 206, 190);
    case sim::Surface::kCrosswalk: return bgr(150, 150, 150);
  }
  return bgr(196, 194, 188);
}

// World (m) -> image (px, 1/16 px fixed point for anti-aliased drawing).
class View {
 public:
  View(const sim::Vec2& centre, double extent, int size)
      : centre_(centre), scale_(size / extent), half_(size / 2.0) {}
  cv::Point px(const sim::Vec2& p) const {
    return {static_cast<int>(std::lround((half_ + (p.x() - centre_.x()) * scale_) * kSub)),
            static_cast<int>(std::lround((half_ - (p.y() - centre_.y()) * scale_) * kSub))};
  }
  int len(double metres) const { return static_cast<int>(std::lround(metres * scale_ * kSub)); }
  static constexpr int kShift = 4, kSub = 1 << kShift;

 private:
  sim::Vec2 centre_;
  double scale_, half_;
};

void line(cv::Mat& img, const View& v, const sim::Vec2& a, const sim::Vec2& b, cv::Scalar c,
          int thickness) {
  cv::line(img, v.px(a), v.px(b), c, thickness, cv::LINE_AA, View::kShift);
}

void circle(cv::Mat& img, const View& v, const sim::Vec2& p, double r, cv::Scalar c, int thickness) {
  cv::circle(img, v.px(p), std::max(v.len(r), 1), c, thickness, cv::LINE_AA, View::kShift);
}

void polygon(cv::Mat& img, const View& v, const std::vector<sim::Vec2>& poly, cv::Scalar c) {
  std::vector<cv::Point> pts;
  for (const auto& p : poly) pts.push_back(v.px(p));
  const cv::Point* data = pts.data();
  int n = static_cast<int>(pts.size());
  cv::fillPoly(img, &data, &n, 1, c, cv::LINE_AA, View::kShift);
}

// Greedy word wrap to lines of at most `width` px.
std::vector<std::string> wrap(const std::string& text, double font_scale, int width) {
  std::vector<std::string> lines;
  std::string current, word;
  auto fits = [&](const std::string& s) {
    int base = 0;
    return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, font_scale, 1, &base).width <= width;
  };
  auto flush_word = [&] {
    if (word.empty()) return;
    std::string candidate = current.empty() ? word : current + " " + word;
    if (fits(candidate) || current.empty()) {
      current = candidate;
    } else {
      lines.push_back(current);
      current = word;
    }
    word.clear();
  };
  for (char ch : text) {
    if (ch == ' ' || ch == '\n') flush_word();
    else word += ch;
  }
  flush_word();
  if (!current.empty()) lines.push_back(current);
  return lines;
}

}  // namespace

Image render_topdown(const sim::Snapshot& snap, const scenarios::Scenario& scenario,
                          const TopDownOverlay& overlay, const TopDownOptions& options) {
  const int size = options.size;
  const sim::StaticMap& map = scenario.map;
  cv::Mat img(size, size, CV_8UC3, surface_colour(map.default_surface));
  const View v(snap.robot.pose.position(), options.extent, size);

  // Metre grid, faint, so distances can be read off.
  {
    const sim::Vec2 c = snap.robot.pose.position();
    const double half = options.extent / 2 + 1;
    for (double g = std::floor(c.x() - half); g <= c.x() + half; g += 1.0)
      line(img, v, {g, c.y() - half}, {g, c.y() + half}, bgr(170, 170, 170), 1);
    for (double g = std::floor(c.y() - half); g <= c.y() + half; g += 1.0)
      line(img, v, {c.x() - half, g}, {c.x() + half, g}, bgr(170, 170, 170), 1);
  }
  for (const auto& r : map.regions) polygon(img, v, r.polygon, surface_colour(r.surface));
  for (const auto& o : map.obstacles) polygon(img, v, o, bgr(110, 104, 98));
  for (const auto& w : map.walls)
    line(img, v, w.segment.a, w.segment.b, bgr(40, 40, 44), std::max(2, v.len(w.thickness) / View::kSub));
  for (const auto& d : map.doors) line(img, v, d.segment.a, d.segment.b, bgr(150, 100, 60), 3);

  // Goal.
  const sim::Vec2 goal = scenario.robot.goal;
  circle(img, v, goal, scenario.robot.goal_radius, bgr(30, 160, 60), 2);
  line(img, v, goal + sim::Vec2(-0.2, -0.2), goal + sim::Vec2(0.2, 0.2), bgr(30, 160, 60), 2);
  line(img, v, goal + sim::Vec2(-0.2, 0.2), goal + sim::Vec2(0.2, -0.2), bgr(30, 160, 60), 2);

  // Groups: members joined to their centroid.
  std::map<int, std::vector<sim::Vec2>> groups;
  for (const auto& p : snap.people)
    if (p.active && p.group >= 0) groups[p.group].push_back(p.position);
  for (const auto& [id, members] : groups) {
    if (members.size() < 2) continue;
    sim::Vec2 c(0, 0);
    for (const auto& m : members) c += m;
    c /= static_cast<double>(members.size());
    for (const auto& m : members) line(img, v, c, m, bgr(150, 60, 150), 2);
    circle(img, v, c, 0.12, bgr(150, 60, 150), -1);
  }

  // People: personal and intimate circles, body in shirt colour, heading tick.
  const sim::PersonAttributes fallback;
  for (size_t i = 0; i < snap.people.size(); ++i) {
    const auto& p = snap.people[i];
    if (!p.active) continue;
    const auto& a = i < snap.attributes.size() ? snap.attributes[i] : fallback;
    circle(img, v, p.position, options.personal_space, bgr(230, 150, 60), 1);
    circle(img, v, p.position, options.intimate_space, bgr(220, 70, 50), 1);
    circle(img, v, p.position, a.radius, bgr(a.shirt), -1);
    circle(img, v, p.position, a.radius, bgr(20, 20, 20), 1);
    sim::Vec2 dir(std::cos(p.heading), std::sin(p.heading));
    line(img, v, p.position, p.position + (a.radius + 0.3) * dir, bgr(20, 20, 20), 2);
  }

  // Robot: camera field of view, planned trajectory, body and heading.
  const sim::Pose2& rp = snap.robot.pose;
  const double half_fov = scenario.robot.camera.hfov / 2;
  const double reach = options.extent;  // beyond the view
  for (double side : {-1.0, 1.0}) {
    double a = rp.theta + side * half_fov;
    line(img, v, rp.position(), rp.position() + reach * sim::Vec2(std::cos(a), std::sin(a)),
         bgr(60, 120, 220), 1);
  }
  for (size_t i = 1; i < overlay.plan.size(); ++i)
    line(img, v, overlay.plan[i - 1].position(), overlay.plan[i].position(), bgr(30, 90, 230), 2);
  if (!overlay.plan.empty()) circle(img, v, overlay.plan.back().position(), 0.08, bgr(30, 90, 230), -1);
  circle(img, v, rp.position(), snap.robot.radius, bgr(250, 250, 250), -1);
  circle(img, v, rp.position(), snap.robot.radius, bgr(30, 90, 230), 2);
  line(img, v, rp.position(),
       rp.position() + snap.robot.radius * sim::Vec2(std::cos(rp.theta), std::sin(rp.theta)),
       bgr(30, 90, 230), 2);

  // Time, top left; the answer, bottom, on a dark band.
  char stamp[64];
  std::snprintf(stamp, sizeof stamp, "t = %.2f s", snap.t);
  cv::putText(img, stamp, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, bgr(20, 20, 20), 1, cv::LINE_AA);
  if (!overlay.text.empty()) {
    const double font = 0.42;
    auto lines = wrap(overlay.text, font, size - 12);
    const int line_h = 16, band = static_cast<int>(lines.size()) * line_h + 8;
    cv::Mat roi = img(cv::Rect(0, std::max(0, size - band), size, std::min(band, size)));
    roi.convertTo(roi, -1, 0.3, 0);
    for (size_t i = 0; i < lines.size(); ++i)
      cv::putText(img, lines[i], {6, size - band + 4 + line_h * static_cast<int>(i + 1) - 4},
                  cv::FONT_HERSHEY_SIMPLEX, font, bgr(245, 245, 245), 1, cv::LINE_AA);
  }

  cv::Mat rgb;
  cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);
  Image out;
  out.width = size;
  out.height = size;
  out.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  return out;
}

}  // namespace socnav::render
