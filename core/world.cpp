#include "core/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace gmaponet::core {

World::World(VoxelGrid grid, std::vector<double> terrain_m, std::vector<MovingObstacle> movers, GeoOrigin origin,
             double time_step_s)
    : grid_(std::move(grid)),
      terrain_m_(std::move(terrain_m)),
      movers_(std::move(movers)),
      origin_(origin),
      time_step_s_(time_step_s) {
  if (!(time_step_s_ > 0.0) || !std::isfinite(time_step_s_)) throw std::invalid_argument("time step must be > 0 s");
  const auto columns = static_cast<std::size_t>(grid_.nx()) * static_cast<std::size_t>(grid_.ny());
  if (!terrain_m_.empty() && terrain_m_.size() != columns) {
    throw std::invalid_argument("terrain has " + std::to_string(terrain_m_.size()) + " heights, the grid has " +
                                std::to_string(columns) + " columns");
  }
  for (const auto& m : movers_) m.validate();
  if (terrain_m_.empty()) return;
  const double cs = grid_.cellSize();
  for (int y = 0; y < grid_.ny(); ++y) {
    for (int x = 0; x < grid_.nx(); ++x) {
      const double h = terrain_m_[static_cast<std::size_t>(y) * grid_.nx() + x];
      if (!std::isfinite(h)) throw std::invalid_argument("terrain height must be finite");
      for (int z = 0; z < grid_.nz() && z * cs < h; ++z) grid_.setOccupied({x, y, z});
    }
  }
}

double World::terrainHeight(int x, int y) const {
  if (terrain_m_.empty() || x < 0 || y < 0 || x >= grid_.nx() || y >= grid_.ny()) return 0.0;
  return terrain_m_[static_cast<std::size_t>(y) * grid_.nx() + x];
}

bool World::movingOccupied(const Cell& c, double t_s) const {
  const double cs = grid_.cellSize();
  return std::any_of(movers_.begin(), movers_.end(), [&](const MovingObstacle& m) { return m.overlapsCell(c, cs, t_s); });
}

double World::staticClearance(const Vec3& p, double max_distance_m) const {
  const double cs = grid_.cellSize();
  const int r = static_cast<int>(std::ceil(max_distance_m / cs));
  const Cell c0 = grid_.cellAt(p);
  double best2 = max_distance_m * max_distance_m;
  for (int z = std::max(0, c0.z - r); z <= std::min(grid_.nz() - 1, c0.z + r); ++z) {
    for (int y = std::max(0, c0.y - r); y <= std::min(grid_.ny() - 1, c0.y + r); ++y) {
      for (int x = std::max(0, c0.x - r); x <= std::min(grid_.nx() - 1, c0.x + r); ++x) {
        if (!grid_.occupied({x, y, z})) continue;
        const Vec3 lo(x * cs, y * cs, z * cs);
        const Vec3 d = (lo - p).cwiseMax(p - (lo + Vec3::Constant(cs))).cwiseMax(0.0);
        best2 = std::min(best2, d.squaredNorm());
      }
    }
  }
  return std::sqrt(best2);
}

double World::movingClearance(const Vec3& p, double t_s) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& m : movers_) best = std::min(best, m.distance(p, t_s));
  return best;
}

}  // namespace gmaponet::core
