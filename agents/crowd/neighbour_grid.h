#pragma once
// A uniform grid over agent positions for neighbour queries (cost ~ neighbours, not all pairs).
// Rebuilt every step from one snapshot; visiting order is fixed (cell by cell, then agent
// index), so results never depend on anything but the snapshot.
#include <algorithm>
#include <cmath>
#include <vector>

#include "agents/crowd/crowd_model.h"

namespace socnav::agents {

class NeighbourGrid {
 public:
  // Indexes every active agent; cell_size (m) is usually the query range.
  void build(const std::vector<CrowdAgent>& agents, double cell_size);

  // Calls f(j) for every indexed agent j whose centre may lie within `range` of p (the caller
  // tests the exact distance). Agents come cell by cell, in index order inside a cell.
  template <class F>
  void for_each_near(const sim::Vec2& p, double range, F&& f) const {
    if (count_ == 0) return;
    int x0 = cell_x(p.x() - range), x1 = cell_x(p.x() + range);
    int y0 = cell_y(p.y() - range), y1 = cell_y(p.y() + range);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        int c = y * nx_ + x;
        for (int k = start_[c]; k < start_[c + 1]; ++k) f(static_cast<size_t>(items_[k]));
      }
    }
  }

 private:
  int cell_x(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - min_x_) / cell_)), 0, nx_ - 1);
  }
  int cell_y(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - min_y_) / cell_)), 0, ny_ - 1);
  }

  double min_x_ = 0, min_y_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
  size_t count_ = 0;
  std::vector<int> start_;  // (nx*ny + 1) offsets into items_
  std::vector<int> items_;  // agent indices sorted by cell
  std::vector<int> cell_of_;
};

}  // namespace socnav::agents
