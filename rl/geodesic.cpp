#include "rl/geodesic.hpp"

#include <functional>
#include <queue>
#include <utility>

namespace gmaponet::rl {

GeodesicField::GeodesicField(const core::VoxelGrid& grid, const core::Cell& goal, core::Connectivity connectivity)
    : nx_(grid.nx()), ny_(grid.ny()), nz_(grid.nz()), goal_(goal), distance_(grid.cellCount(), kUnreachable) {
  if (grid.occupied(goal)) return;
  const auto& moves = core::movesFor(connectivity);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  distance_[grid.index(goal)] = 0.0;
  open.push({0.0, grid.index(goal)});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > distance_[i]) continue;  // stale entry
    const core::Cell c = grid.cellOf(i);
    const std::uint32_t free_mask = core::neighbourhoodFreeMask(grid, c);
    for (const core::Move& m : moves) {
      if ((free_mask & m.required_mask) != m.required_mask) continue;
      const std::size_t n = grid.index({c.x + m.dx, c.y + m.dy, c.z + m.dz});
      const double nd = d + m.length_cells;
      if (nd < distance_[n]) {
        distance_[n] = nd;
        open.push({nd, n});
      }
    }
  }
}

}  // namespace gmaponet::rl
