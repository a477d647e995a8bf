#pragma once
/// @file Distance to the goal along the static grid: the observation's sense of direction and the
/// potential Φ of the reward shaping.

#include <limits>
#include <vector>

#include "core/geometry.hpp"
#include "core/grid_moves.hpp"
#include "core/voxel_grid.hpp"

namespace gmaponet::rl {

/// Shortest static path length from every cell to one goal, in cells, over the moves of a
/// connectivity with the bounding-box legality rule of core::moveLegal (the rule of exact A*).
/// Moves are symmetric, so one Dijkstra search from the goal gives every cell's distance to it.
/// Moving obstacles are ignored on purpose: they are observed directly, and a field that changed
/// every step would cost a search per step.
class GeodesicField {
 public:
  static constexpr double kUnreachable = std::numeric_limits<double>::infinity();

  GeodesicField() = default;
  GeodesicField(const core::VoxelGrid& grid, const core::Cell& goal, core::Connectivity connectivity);

  /// Distance to the goal in cells; kUnreachable outside the grid, on obstacles and in components
  /// that do not contain the goal.
  double at(const core::Cell& c) const {
    if (c.x < 0 || c.y < 0 || c.z < 0 || c.x >= nx_ || c.y >= ny_ || c.z >= nz_) return kUnreachable;
    return distance_[(static_cast<std::size_t>(c.z) * ny_ + c.y) * nx_ + c.x];
  }
  const core::Cell& goal() const { return goal_; }

 private:
  int nx_ = 0;
  int ny_ = 0;
  int nz_ = 0;
  core::Cell goal_;
  std::vector<double> distance_;
};

}  // namespace gmaponet::rl
