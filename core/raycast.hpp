#pragma once
/// @file Exact traversal of the grid cells a straight segment passes through (Amanatides & Woo, 1987).

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/geometry.hpp"
#include "core/voxel_grid.hpp"

namespace gmaponet::core {

/// Calls `visit(cell)` for every cell whose interior the segment a → b passes through, in order,
/// stopping early when `visit` returns false. Where the segment crosses an edge or a corner exactly,
/// the cells that it only touches are not visited (the Moving AI diagonal rule then decides).
/// Returns false when `visit` stopped the walk.
template <typename Visit>
bool forEachCellOnSegment(const VoxelGrid& grid, const Vec3& a, const Vec3& b, Visit&& visit) {
  const double cs = grid.cellSize();
  const Vec3 ua = a / cs;
  const Vec3 ub = b / cs;
  const Vec3 d = ub - ua;
  int cell[3] = {static_cast<int>(std::floor(ua.x())), static_cast<int>(std::floor(ua.y())),
                 static_cast<int>(std::floor(ua.z()))};
  int step[3];
  double t_max[3];
  double t_delta[3];
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (d[k] > 0.0) {
      step[k] = 1;
      t_delta[k] = 1.0 / d[k];
      t_max[k] = (cell[k] + 1 - ua[k]) * t_delta[k];
    } else if (d[k] < 0.0) {
      step[k] = -1;
      t_delta[k] = -1.0 / d[k];
      t_max[k] = (ua[k] - cell[k]) * t_delta[k];
    } else {
      step[k] = 0;
      t_delta[k] = kInf;
      t_max[k] = kInf;
    }
  }
  const long budget = std::labs(static_cast<long>(std::floor(ub.x())) - cell[0]) +
                      std::labs(static_cast<long>(std::floor(ub.y())) - cell[1]) +
                      std::labs(static_cast<long>(std::floor(ub.z())) - cell[2]) + 4;
  constexpr double kTie = 1e-9;
  if (!visit(Cell{cell[0], cell[1], cell[2]})) return false;
  for (long i = 0; i < budget; ++i) {
    const double t = std::min({t_max[0], t_max[1], t_max[2]});
    if (t >= 1.0 - kTie) break;
    for (int k = 0; k < 3; ++k) {
      if (t_max[k] - t <= kTie) {
        cell[k] += step[k];
        t_max[k] += t_delta[k];
      }
    }
    if (!visit(Cell{cell[0], cell[1], cell[2]})) return false;
  }
  return true;
}

/// True when no statically occupied or out-of-grid cell lies on the segment.
inline bool segmentFree(const VoxelGrid& grid, const Vec3& a, const Vec3& b) {
  return forEachCellOnSegment(grid, a, b, [&](const Cell& c) { return !grid.occupied(c); });
}

}  // namespace gmaponet::core
