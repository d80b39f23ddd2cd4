#include "eval/plots.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace socnav::eval {
namespace {

struct Rgb {
  double r, g, b;
};

// Tableau-10: distinguishable series colours.
const Rgb kPalette[] = {{0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173},
                        {0.839, 0.153, 0.157}, {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294},
                        {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498}, {0.737, 0.741, 0.133},
                        {0.090, 0.745, 0.812}};

Rgb colour(size_t i) { return kPalette[i % (sizeof kPalette / sizeof kPalette[0])]; }

cairo_status_t append_png(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

enum class Align { kLeft, kCentre, kRight };

class Canvas {
 public:
  Canvas(int w, int h) : w_(w), h_(h) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cr_ = cairo_create(surface_);
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  }
  ~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() { return cr_; }
  int width() const { return w_; }
  int height() const { return h_; }

  void colour(const Rgb& c, double alpha = 1) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha); }
  void line(double x0, double y0, double x1, double y1, double width = 1) {
    cairo_set_line_width(cr_, width);
    cairo_move_to(cr_, x0, y0);
    cairo_line_to(cr_, x1, y1);
    cairo_stroke(cr_);
  }
  void rect(double x, double y, double w, double h) {
    cairo_rectangle(cr_, x, y, w, h);
    cairo_fill(cr_);
  }
  void text(double x, double y, const std::string& s, double size, Align a = Align::kLeft,
            double angle = 0) {
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t ext;
    cairo_text_extents(cr_, s.c_str(), &ext);
    double dx = a == Align::kLeft ? 0 : (a == Align::kCentre ? -ext.width / 2 : -ext.width);
    cairo_save(cr_);
    cairo_translate(cr_, x, y);
    cairo_rotate(cr_, angle);
    cairo_move_to(cr_, dx - ext.x_bearing, 0);
    cairo_show_text(cr_, s.c_str());
    cairo_restore(cr_);
  }
  std::string png() {
    cairo_surface_flush(surface_);
    std::string out;
    cairo_surface_write_to_png_stream(surface_, append_png, &out);
    return out;
  }

 private:
  int w_, h_;
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Round tick positions covering [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  double range = hi - lo;
  if (!(range > 0)) return {lo};
  double raw = range / 5, mag = std::pow(10, std::floor(std::log10(raw)));
  double step = mag * (raw / mag < 1.5 ? 1 : raw / mag < 3.5 ? 2 : raw / mag < 7.5 ? 5 : 10);
  std::vector<double> out;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * range; t += step)
    out.push_back(std::abs(t) < 1e-12 * range ? 0.0 : t);
  return out;
}

void legend(Canvas& c, double x, double y, const std::vector<std::string>& names) {
  for (size_t i = 0; i < names.size(); ++i) {
    c.colour(colour(i));
    c.rect(x, y + 18.0 * i - 9, 12, 12);
    c.colour({0.1, 0.1, 0.1});
    c.text(x + 18, y + 18.0 * i + 2, names[i], 11);
  }
}

// Axes frame with y ticks; returns the y -> pixel mapping's parameters.
struct YAxis {
  double lo, hi, top, bottom;
  double px(double v) const { return bottom - (v - lo) / (hi - lo) * (bottom - top); }
};

YAxis draw_y_axis(Canvas& c, double left, double right, double top, double bottom, double lo,
                  double hi, const std::string& label) {
  if (!(hi > lo)) hi = lo + 1;
  YAxis ax{lo, hi, top, bottom};
  for (double t : ticks(lo, hi)) {
    double y = ax.px(t);
    c.colour({0.88, 0.88, 0.88});
    c.line(left, y, right, y);
    c.colour({0.2, 0.2, 0.2});
    c.text(left - 6, y + 4, short_number(t), 10, Align::kRight);
  }
  c.colour({0.2, 0.2, 0.2});
  c.line(left, top, left, bottom);
  c.line(left, bottom, right, bottom);
  c.text(14, (top + bottom) / 2, label, 11, Align::kCentre, -M_PI / 2);
  return ax;
}

// The y range of bar or line series over their first n points, 0 included, 5% headroom.
std::pair<double, double> value_range(const std::vector<BarSeries>& series, size_t n) {
  double lo = 0, hi = 0;
  for (const auto& s : series)
    for (size_t i = 0; i < n; ++i)
      for (double v : {s.value[i], s.lo[i], s.hi[i]})
        if (std::isfinite(v)) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
  if (hi == lo) hi = lo + 1;
  return {lo, hi + 0.05 * (hi - lo)};
}

}  // namespace

std::string series_colour_hex(size_t i) {
  Rgb c = colour(i);
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(c.r * 255 + 0.5),
                static_cast<int>(c.g * 255 + 0.5), static_cast<int>(c.b * 255 + 0.5));
  return buf;
}

std::string bar_chart_png(const std::string& title, const std::string& y_label,
                          const std::vector<std::string>& categories,
                          const std::vector<BarSeries>& series) {
  const double per_category = std::max(40.0, 14.0 * series.size() + 16);
  const int w = static_cast<int>(std::max(520.0, 90 + per_category * categories.size() + 170));
  const int h = 380;
  Canvas c(w, h);
  const double left = 64, right = w - 170, top = 36, bottom = h - 120;
  const auto [lo, hi] = value_range(series, categories.size());
  c.colour({0.1, 0.1, 0.1});
  c.text(left, 22, title, 14);
  YAxis ax = draw_y_axis(c, left, right, top, bottom, lo, hi, y_label);
  const double slot = (right - left) / std::max<size_t>(1, categories.size());
  const double bar = std::min(22.0, (slot - 10) / std::max<size_t>(1, series.size()));
  for (size_t i = 0; i < categories.size(); ++i) {
    double x0 = left + slot * i + (slot - bar * series.size()) / 2;
    for (size_t s = 0; s < series.size(); ++s) {
      double v = series[s].value[i];
      if (!std::isfinite(v)) continue;
      double x = x0 + bar * s;
      c.colour(colour(s));
      double y0 = ax.px(0), y1 = ax.px(v);
      c.rect(x + 1, std::min(y0, y1), bar - 2, std::abs(y1 - y0));
      if (std::isfinite(series[s].lo[i]) && std::isfinite(series[s].hi[i])) {
        double xm = x + bar / 2;
        c.colour({0.1, 0.1, 0.1});
        c.line(xm, ax.px(series[s].lo[i]), xm, ax.px(series[s].hi[i]), 1.2);
        c.line(xm - 3, ax.px(series[s].lo[i]), xm + 3, ax.px(series[s].lo[i]), 1.2);
        c.line(xm - 3, ax.px(series[s].hi[i]), xm + 3, ax.px(series[s].hi[i]), 1.2);
      }
    }
    c.colour({0.2, 0.2, 0.2});
    c.text(left + slot * (i + 0.5) + 4, bottom + 10, categories[i], 10, Align::kRight, -M_PI / 3);
  }
  std::vector<std::string> names;
  for (const auto& s : series) names.push_back(s.name);
  legend(c, right + 16, top + 10, names);
  return c.png();
}

std::string line_chart_png(const std::string& title, const std::string& x_label,
                           const std::string& y_label, const std::vector<double>& xs,
                           const std::vector<BarSeries>& series) {
  const int w = 600, h = 340;
  Canvas c(w, h);
  const double left = 64, right = w - 170, top = 36, bottom = h - 56;
  const auto [lo, hi] = value_range(series, xs.size());
  c.colour({0.1, 0.1, 0.1});
  c.text(left, 22, title, 14);
  YAxis ax = draw_y_axis(c, left, right, top, bottom, lo, hi, y_label);
  const double x_lo = xs.empty() ? 0 : xs.front(), x_hi = xs.empty() ? 1 : xs.back();
  const double pad = 12;
  auto px = [&](double x) {
    return x_hi > x_lo ? left + pad + (x - x_lo) / (x_hi - x_lo) * (right - left - 2 * pad)
                       : (left + right) / 2;
  };
  c.colour({0.2, 0.2, 0.2});
  for (double x : xs) {
    c.line(px(x), bottom, px(x), bottom + 4);
    c.text(px(x), bottom + 16, short_number(x), 10, Align::kCentre);
  }
  c.text((left + right) / 2, bottom + 36, x_label, 11, Align::kCentre);
  for (size_t s = 0; s < series.size(); ++s) {
    // A small sideways shift per series keeps overlapping error bars apart.
    const double shift = (static_cast<double>(s) - 0.5 * (series.size() - 1)) * 3.0;
    for (size_t i = 0; i < xs.size(); ++i) {
      const double v = series[s].value[i];
      if (!std::isfinite(v)) continue;
      const double x = px(xs[i]) + shift;
      c.colour(colour(s));
      if (i + 1 < xs.size() && std::isfinite(series[s].value[i + 1]))
        c.line(x, ax.px(v), px(xs[i + 1]) + shift, ax.px(series[s].value[i + 1]), 2.0);
      c.rect(x - 3, ax.px(v) - 3, 6, 6);
      if (std::isfinite(series[s].lo[i]) && std::isfinite(series[s].hi[i]))
        c.line(x, ax.px(series[s].lo[i]), x, ax.px(series[s].hi[i]), 1.0);
    }
  }
  std::vector<std::string> names;
  for (const auto& s : series) names.push_back(s.name);
  legend(c, right + 16, top + 10, names);
  return c.png();
}

std::string histogram_png(const std::string& title, const std::string& x_label,
                          const std::vector<HistogramSeries>& series) {
  const int w = 560, h = 320;
  Canvas c(w, h);
  const double left = 64, right = w - 160, top = 36, bottom = h - 50;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : series)
    for (double v : s.values)
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  c.colour({0.1, 0.1, 0.1});
  c.text(left, 22, title, 14);
  if (!std::isfinite(lo)) {
    c.text(left, (top + bottom) / 2, "no defined values", 12);
    return c.png();
  }
  if (hi == lo) {
    lo -= 0.5;
    hi += 0.5;
  }
  const int bins = 20;
  std::vector<std::vector<double>> counts(series.size(), std::vector<double>(bins, 0));
  double peak = 1;
  for (size_t s = 0; s < series.size(); ++s) {
    for (double v : series[s].values) {
      if (!std::isfinite(v)) continue;
      int b = std::min(bins - 1, static_cast<int>((v - lo) / (hi - lo) * bins));
      counts[s][b] += 1;
      peak = std::max(peak, counts[s][b]);
    }
  }
  YAxis ax = draw_y_axis(c, left, right, top, bottom, 0, peak * 1.05, "episodes");
  auto xpx = [&](double v) { return left + (v - lo) / (hi - lo) * (right - left); };
  for (double t : ticks(lo, hi)) {
    c.colour({0.2, 0.2, 0.2});
    c.line(xpx(t), bottom, xpx(t), bottom + 4);
    c.text(xpx(t), bottom + 16, short_number(t), 10, Align::kCentre);
  }
  c.text((left + right) / 2, h - 12, x_label, 11, Align::kCentre);
  for (size_t s = 0; s < series.size(); ++s) {
    cairo_t* cr = c.cr();
    cairo_move_to(cr, xpx(lo), ax.px(0));
    for (int b = 0; b < bins; ++b) {
      double x0 = xpx(lo + (hi - lo) * b / bins), x1 = xpx(lo + (hi - lo) * (b + 1) / bins);
      cairo_line_to(cr, x0, ax.px(counts[s][b]));
      cairo_line_to(cr, x1, ax.px(counts[s][b]));
    }
    cairo_line_to(cr, xpx(hi), ax.px(0));
    cairo_close_path(cr);
    c.colour(colour(s), 0.25);
    cairo_fill_preserve(cr);
    c.colour(colour(s));
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  }
  std::vector<std::string> names;
  for (const auto& s : series) names.push_back(s.name);
  legend(c, right + 16, top + 10, names);
  return c.png();
}

std::string heatmap_png(const std::string& title, const std::vector<std::string>& rows,
                        const std::vector<std::string>& cols,
                        const std::vector<std::vector<double>>& values, double vmin, double vmax) {
  const double cell_w = 64, cell_h = 26, left = 220, top = 44;
  const int w = static_cast<int>(left + cell_w * cols.size() + 20);
  const int h = static_cast<int>(top + cell_h * rows.size() + 110);
  Canvas c(std::max(w, 360), h);
  c.colour({0.1, 0.1, 0.1});
  c.text(10, 22, title, 14);
  for (size_t r = 0; r < rows.size(); ++r) {
    c.colour({0.2, 0.2, 0.2});
    c.text(left - 8, top + cell_h * (r + 0.65), rows[r], 10, Align::kRight);
    for (size_t k = 0; k < cols.size(); ++k) {
      double v = r < values.size() && k < values[r].size() ? values[r][k] : NAN;
      double x = left + cell_w * k, y = top + cell_h * r;
      if (!std::isfinite(v)) {
        c.colour({0.85, 0.85, 0.85});
        c.rect(x, y, cell_w - 1, cell_h - 1);
        continue;
      }
      // Sequential map: viridis' ends and middle (purple -> teal -> yellow), linear between.
      double f = std::clamp((v - vmin) / (vmax - vmin), 0.0, 1.0);
      const Rgb lo{0.267, 0.005, 0.329}, mid{0.128, 0.567, 0.551}, hi{0.993, 0.906, 0.144};
      const Rgb& a = f < 0.5 ? lo : mid;
      const Rgb& z = f < 0.5 ? mid : hi;
      double g = f < 0.5 ? 2 * f : 2 * f - 1;
      Rgb col{a.r + g * (z.r - a.r), a.g + g * (z.g - a.g), a.b + g * (z.b - a.b)};
      c.colour(col);
      c.rect(x, y, cell_w - 1, cell_h - 1);
      c.colour(f > 0.55 ? Rgb{0, 0, 0} : Rgb{1, 1, 1});
      c.text(x + cell_w / 2, y + cell_h * 0.65, short_number(v), 10, Align::kCentre);
    }
  }
  for (size_t k = 0; k < cols.size(); ++k) {
    c.colour({0.2, 0.2, 0.2});
    c.text(left + cell_w * (k + 0.5), top + cell_h * rows.size() + 10, cols[k], 10, Align::kRight,
           -M_PI / 3);
  }
  return c.png();
}

std::string trajectory_png(const TopDown& p) {
  double x0 = std::min(p.start.x(), p.goal.x()), x1 = std::max(p.start.x(), p.goal.x());
  double y0 = std::min(p.start.y(), p.goal.y()), y1 = std::max(p.start.y(), p.goal.y());
  auto grow = [&](const sim::Vec2& v) {
    x0 = std::min(x0, v.x());
    x1 = std::max(x1, v.x());
    y0 = std::min(y0, v.y());
    y1 = std::max(y1, v.y());
  };
  for (const auto& [a, b] : p.walls) {
    grow(a);
    grow(b);
  }
  for (const auto* set : {&p.robots, &p.people})
    for (const auto& path : *set)
      for (const auto& v : path.points) grow(v);
  double span = std::max({x1 - x0, y1 - y0, 1.0});
  x0 -= 0.05 * span;
  x1 += 0.05 * span;
  y0 -= 0.05 * span;
  y1 += 0.05 * span;
  const double plot_w = 440, legend_w = 210;
  double scale = plot_w / std::max(x1 - x0, 1e-6);
  double plot_h = std::clamp((y1 - y0) * scale, 120.0, 440.0);
  scale = std::min(scale, plot_h / std::max(y1 - y0, 1e-6));
  Canvas c(static_cast<int>(plot_w + legend_w + 20), static_cast<int>(plot_h + 50));
  auto px = [&](const sim::Vec2& v) {
    return std::pair<double, double>{10 + (v.x() - x0) * scale, 36 + (y1 - v.y()) * scale};
  };
  c.colour({0.1, 0.1, 0.1});
  c.text(10, 22, p.title, 13);
  cairo_t* cr = c.cr();
  // Goal disc and start marker.
  auto [gx, gy] = px(p.goal);
  c.colour({0.17, 0.63, 0.17}, 0.3);
  cairo_arc(cr, gx, gy, std::max(3.0, p.goal_radius * scale), 0, 2 * M_PI);
  cairo_fill(cr);
  auto [sx, sy] = px(p.start);
  c.colour({0.1, 0.1, 0.1});
  cairo_rectangle(cr, sx - 4, sy - 4, 8, 8);
  cairo_stroke(cr);
  for (const auto& [a, b] : p.walls) {
    auto [ax, ay] = px(a);
    auto [bx, by] = px(b);
    c.colour({0.15, 0.15, 0.15});
    c.line(ax, ay, bx, by, 2.5);
  }
  auto stroke_path = [&](const Path& path, const Rgb& col, double alpha, double width) {
    if (path.points.empty()) return;
    c.colour(col, alpha);
    cairo_set_line_width(cr, width);
    auto [fx, fy] = px(path.points.front());
    cairo_move_to(cr, fx, fy);
    for (const auto& v : path.points) {
      auto [x, y] = px(v);
      cairo_line_to(cr, x, y);
    }
    cairo_stroke(cr);
    auto [ex, ey] = px(path.points.back());
    cairo_arc(cr, ex, ey, 2.5, 0, 2 * M_PI);
    cairo_fill(cr);
  };
  for (const auto& person : p.people) stroke_path(person, {0.45, 0.45, 0.45}, 0.55, 1.2);
  for (size_t i = 0; i < p.robots.size(); ++i) stroke_path(p.robots[i], colour(i), 0.95, 2.2);
  std::vector<std::string> names;
  for (const auto& r : p.robots) names.push_back(r.name);
  legend(c, plot_w + 30, 50, names);
  if (!p.people.empty()) {
    c.colour({0.45, 0.45, 0.45});
    c.text(plot_w + 30, 50 + 18.0 * names.size() + 2, "people", 11);
  }
  return c.png();
}

std::string base64(const std::string& bytes) {
  static const char* kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                 (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                 static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace socnav::eval
