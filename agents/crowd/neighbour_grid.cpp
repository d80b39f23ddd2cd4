#include "agents/crowd/neighbour_grid.h"

namespace socnav::agents {

void NeighbourGrid::build(const std::vector<CrowdAgent>& agents, double cell_size) {
  double max_x = -1e300, max_y = -1e300;
  min_x_ = min_y_ = 1e300;
  count_ = 0;
  for (const auto& a : agents) {
    if (!a.active) continue;
    min_x_ = std::min(min_x_, a.position.x());
    min_y_ = std::min(min_y_, a.position.y());
    max_x = std::max(max_x, a.position.x());
    max_y = std::max(max_y, a.position.y());
    ++count_;
  }
  if (count_ == 0) return;
  cell_ = std::max(cell_size, 1e-3);
  // Bound the number of cells by the number of agents: a sparse crowd over a huge area gets
  // bigger cells instead of a huge empty array.
  const double max_cells = 4.0 * static_cast<double>(count_) + 64.0;
  while (((max_x - min_x_) / cell_ + 1) * ((max_y - min_y_) / cell_ + 1) > max_cells) cell_ *= 2;
  nx_ = static_cast<int>((max_x - min_x_) / cell_) + 1;
  ny_ = static_cast<int>((max_y - min_y_) / cell_) + 1;
  start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
  cell_of_.assign(agents.size(), -1);
  for (size_t i = 0; i < agents.size(); ++i) {
    if (!agents[i].active) continue;
    int c = cell_y(agents[i].position.y()) * nx_ + cell_x(agents[i].position.x());
    cell_of_[i] = c;
    ++start_[c + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  items_.assign(count_, 0);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < agents.size(); ++i) {
    if (cell_of_[i] >= 0) items_[fill[cell_of_[i]]++] = static_cast<int>(i);
  }
}

}  // namespace socnav::agents
