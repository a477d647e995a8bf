/// @file The world as OMPL sees it (baselines/ompl_grid_view.hpp): cell validity, the exact motion
/// validator, and the blocking, reachability and openness queries of the replanning loop.

#include "baselines/ompl_grid_view.hpp"

#include <algorithm>
#include <optional>
#include <vector>

#include "core/raycast.hpp"

namespace gmaponet::baselines::detail {

using core::Cell;
using core::Vec3;

bool CellValidityChecker::isValid(const ob::State* state) const {
  return !view_.cellBlocked(view_.grid->cellAt(view_.point(state)));
}

bool CellMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  ++*checks_;
  const bool ok = core::forEachCellOnSegment(*view_.grid, view_.point(s1), view_.point(s2),
                                             [&](const Cell& c) { return !view_.cellBlocked(c); });
  ok ? ++valid_ : ++invalid_;
  return ok;
}

bool CellMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                      std::pair<ob::State*, double>& last_valid) const {
  ++*checks_;
  const Vec3 a = view_.point(s1);
  const Vec3 b = view_.point(s2);
  std::optional<Cell> hit;
  core::forEachCellOnSegment(*view_.grid, a, b, [&](const Cell& c) {
    if (!view_.cellBlocked(c)) return true;
    hit = c;
    return false;
  });
  if (!hit) {
    ++valid_;
    return true;
  }
  ++invalid_;
  // The segment's parameter where it enters the first blocked cell (slab entry into its box).
  const double cs = view_.grid->cellSize();
  const Vec3 lo(hit->x * cs, hit->y * cs, hit->z * cs);
  double enter = 0.0;
  for (unsigned int k = 0; k < view_.dim; ++k) {
    const double d = b[k] - a[k];
    if (d == 0.0) continue;
    enter = std::max(enter, std::min((lo[k] - a[k]) / d, (lo[k] + cs - a[k]) / d));
  }
  last_valid.second = std::clamp(enter - 1e-9, 0.0, 1.0);
  if (last_valid.first != nullptr) {
    si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
  }
  return false;
}

void blockAround(const core::World& world, const core::MovingObstacle& m, double t_s, double window_s,
                 const Cell& keep_a, const Cell& keep_b, std::unordered_set<std::size_t>& blocked) {
  const core::VoxelGrid& grid = world.grid();
  const double cs = grid.cellSize();
  const double dt = m.speed_mps > 0.0 ? std::min(std::max(window_s, 1e-9), 0.25 * cs / m.speed_mps) : window_s + 1.0;
  const Vec3 grow = m.half_extent_m + Vec3::Constant(0.5 * m.speed_mps * dt);
  for (double t = t_s - window_s; t <= t_s + window_s + 0.5 * dt; t += dt) {
    const Vec3 c = m.positionAt(t);
    const Cell lo = grid.cellAt(c - grow);
    const Cell hi = grid.cellAt(c + grow);
    for (int z = std::max(0, lo.z); z <= std::min(grid.nz() - 1, hi.z); ++z) {
      for (int y = std::max(0, lo.y); y <= std::min(grid.ny() - 1, hi.y); ++y) {
        for (int x = std::max(0, lo.x); x <= std::min(grid.nx() - 1, hi.x); ++x) {
          const Cell cell{x, y, z};
          if (cell == keep_a || cell == keep_b) continue;
          blocked.insert(grid.index(cell));
        }
      }
    }
  }
}

double openness(const core::VoxelGrid& grid, const Cell& c, int half) {
  const int hz = grid.is2D() ? 0 : half;
  std::size_t free = 0;
  std::size_t total = 0;
  for (int z = c.z - hz; z <= c.z + hz; ++z) {
    for (int y = c.y - half; y <= c.y + half; ++y) {
      for (int x = c.x - half; x <= c.x + half; ++x) {
        ++total;
        const Cell n{x, y, z};
        if (grid.inBounds(n) && !grid.occupied(n)) ++free;
      }
    }
  }
  return static_cast<double>(free) / static_cast<double>(total);
}

bool faceConnected(const core::VoxelGrid& grid, const std::unordered_set<std::size_t>& blocked, const Cell& start,
                   const Cell& goal) {
  constexpr std::size_t kMaxSearchCells = std::size_t{1} << 23;
  if (grid.cellCount() > kMaxSearchCells) return true;
  std::vector<std::uint8_t> seen(grid.cellCount(), 0);
  std::vector<Cell> frontier{start};
  seen[grid.index(start)] = 1;
  const int offsets[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (!frontier.empty()) {
    const Cell c = frontier.back();
    frontier.pop_back();
    if (c == goal) return true;
    for (const auto& o : offsets) {
      const Cell n{c.x + o[0], c.y + o[1], c.z + o[2]};
      if (grid.occupied(n)) continue;
      const std::size_t i = grid.index(n);
      if (seen[i] || blocked.count(i) != 0) continue;
      seen[i] = 1;
      frontier.push_back(n);
    }
  }
  return false;
}

}  // namespace gmaponet::baselines::detail
