#pragma once
// Report plots drawn with Cairo (Debian libcairo2-dev) into PNG bytes: grouped bar charts with
// error bars, histograms, heatmaps and top-down trajectory plots. Deterministic for the same
// input (Cairo's rasteriser is; no timestamps are written into the PNGs).
#include <string>
#include <vector>

#include "sim/core/types.h"

namespace socnav::eval {

// One bar per (category, series) with an error bar [lo, hi]; NaN values are left out.
struct BarSeries {
  std::string name;
  std::vector<double> value, lo, hi;  // (n_categories)
};
std::string bar_chart_png(const std::string& title, const std::string& y_label,
                          const std::vector<std::string>& categories,
                          const std::vector<BarSeries>& series);

// One line per series over numeric x values (xs ascending), with error bars [lo, hi]; NaN
// points are left out and break the line.
std::string line_chart_png(const std::string& title, const std::string& x_label,
                           const std::string& y_label, const std::vector<double>& xs,
                           const std::vector<BarSeries>& series);

// Overlaid step histograms, one per series, on shared bins.
struct HistogramSeries {
  std::string name;
  std::vector<double> values;
};
std::string histogram_png(const std::string& title, const std::string& x_label,
                          const std::vector<HistogramSeries>& series);

// values[row][col] in [vmin, vmax]; NaN cells are grey and unlabelled.
std::string heatmap_png(const std::string& title, const std::vector<std::string>& rows,
                        const std::vector<std::string>& cols,
                        const std::vector<std::vector<double>>& values, double vmin, double vmax);

// A top-down view: walls, the goal disc, people paths (grey), robot paths (one colour each).
struct Path {
  std::string name;
  std::vector<sim::Vec2> points;
};
struct TopDown {
  std::string title;
  std::vector<std::pair<sim::Vec2, sim::Vec2>> walls;
  sim::Vec2 start{0, 0}, goal{0, 0};
  double goal_radius = 0.3;
  std::vector<Path> robots;
  std::vector<Path> people;
};
std::string trajectory_png(const TopDown& plot);

// The colour of series i in every plot (also used for legends in the HTML).
std::string series_colour_hex(size_t i);

std::string base64(const std::string& bytes);

}  // namespace socnav::eval
