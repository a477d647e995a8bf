#include "core/reachability.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <vector>

namespace gmaponet::core {

bool staticallyReachable(const World& world, const Cell& start, const Cell& goal, Connectivity connectivity) {
  const VoxelGrid& g = world.grid();
  if (g.occupied(start) || g.occupied(goal)) return false;
  std::vector<std::uint8_t> seen(g.cellCount(), 0);
  std::deque<Cell> queue{start};
  seen[g.index(start)] = 1;
  const auto blocked = [&](const Cell& c) { return g.occupied(c); };
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    if (c == goal) return true;
    for (const Move& m : movesFor(connectivity)) {
      if (!moveLegal(c, m, blocked)) continue;
      const Cell n{c.x + m.dx, c.y + m.dy, c.z + m.dz};
      auto& s = seen[g.index(n)];
      if (s) continue;
      s = 1;
      queue.push_back(n);
    }
  }
  return false;
}

namespace {

// Cells as one sortable key (coordinates offset so that the cells just outside the grid fit too).
std::uint64_t packCell(const Cell& c) {
  const auto u = [](int v) { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v + (1 << 20))) & 0x1fffffULL; };
  return (u(c.z) << 42) | (u(c.y) << 21) | u(c.x);
}

}  // namespace

const std::vector<Cell>& MoverTimeline::cellsAt(double t_s) { return coveredAt(t_s).cells; }

const MoverTimeline::Covered& MoverTimeline::coveredAt(double t_s) {
  auto it = cache_.find(t_s);
  if (it != cache_.end()) return it->second;
  if (cache_.size() > 65536) cache_.clear();
  scratch_.clear();
  if (boxes_) {
    boxes_(t_s, scratch_);
  } else {
    for (const auto& m : world_->movers()) scratch_.push_back({m.positionAt(t_s), m.half_extent_m});
  }
  std::vector<Cell> cells;
  const double cs = world_->cellSize();
  for (const MoverBox& b : scratch_) {
    const Vec3 lo = b.center_m - b.half_extent_m;
    const Vec3 hi = b.center_m + b.half_extent_m;
    // Cell i overlaps the open box when i·cs < hi and (i+1)·cs > lo on every axis.
    const auto first = [&](double v) { return static_cast<int>(std::floor(v / cs)); };
    const auto last = [&](double v) { return static_cast<int>(std::ceil(v / cs)) - 1; };
    for (int z = first(lo.z()); z <= last(hi.z()); ++z)
      for (int y = first(lo.y()); y <= last(hi.y()); ++y)
        for (int x = first(lo.x()); x <= last(hi.x()); ++x) {
          const Cell c{x, y, z};
          if (boxOverlapsCell(b.center_m, b.half_extent_m, c, cs)) cells.push_back(c);
        }
  }
  Covered covered;
  const VoxelGrid& g = world_->grid();
  constexpr std::size_t kBitmapCells = std::size_t{1} << 20;
  const bool bitmap = g.cellCount() <= kBitmapCells;
  if (bitmap) covered.bits.assign((g.cellCount() + 63) / 64, 0);
  for (const Cell& c : cells) {
    if (bitmap && g.inBounds(c)) {
      const std::size_t i = g.index(c);
      covered.bits[i / 64] |= std::uint64_t{1} << (i % 64);
    } else {
      covered.keys.push_back(packCell(c));
    }
  }
  std::sort(covered.keys.begin(), covered.keys.end());
  covered.cells = std::move(cells);
  return cache_.emplace(t_s, std::move(covered)).first->second;
}

bool MoverTimeline::occupied(const Cell& c, double t_s) {
  if (!active_) return false;
  const Covered& covered = coveredAt(t_s);
  const VoxelGrid& g = world_->grid();
  if (!covered.bits.empty() && g.inBounds(c)) {
    const std::size_t i = g.index(c);
    return (covered.bits[i / 64] >> (i % 64)) & 1U;
  }
  return std::binary_search(covered.keys.begin(), covered.keys.end(), packCell(c));
}

bool moveCollidesWithMovers(MoverTimeline& movers, const Cell& from, const Move& move, double t0_s) {
  if (!movers.active()) return false;
  const double t1 = t0_s + movers.world().timeStep();
  const Cell to{from.x + move.dx, from.y + move.dy, from.z + move.dz};
  if (movers.occupied(to, t1)) return true;
  for (const auto& o : move.box_offsets) {
    if (movers.occupied({from.x + o[0], from.y + o[1], from.z + o[2]}, t1)) return true;
  }
  return to != from && movers.occupied(from, t1) && movers.occupied(to, t0_s);
}

bool reachableInTime(const World& world, const Cell& start, const Cell& goal, Connectivity connectivity,
                     int max_steps) {
  const VoxelGrid& g = world.grid();
  if (g.occupied(start) || g.occupied(goal) || world.movingOccupied(start, 0.0)) return false;
  std::vector<std::uint8_t> now(g.cellCount(), 0);
  std::vector<std::uint8_t> next(g.cellCount(), 0);
  std::vector<Cell> frontier{start};
  now[g.index(start)] = 1;
  MoverTimeline timeline(world);
  const auto blocked = [&](const Cell& c) { return g.occupied(c); };
  Move wait;  // zero move: staying put
  wait.length_cells = 0.0;
  for (int k = 0; k < max_steps; ++k) {
    std::vector<Cell> upcoming;
    auto visit = [&](const Cell& from, const Move& m) {
      if (moveCollidesWithMovers(timeline, from, m, k * world.timeStep())) return;
      const Cell n{from.x + m.dx, from.y + m.dy, from.z + m.dz};
      auto& s = next[g.index(n)];
      if (s) return;
      s = 1;
      upcoming.push_back(n);
    };
    for (const Cell& c : frontier) {
      if (c == goal) return true;
      visit(c, wait);
      for (const Move& m : movesFor(connectivity)) {
        if (moveLegal(c, m, blocked)) visit(c, m);
      }
    }
    for (const Cell& c : frontier) now[g.index(c)] = 0;
    std::swap(now, next);
    frontier.swap(upcoming);
    if (frontier.empty()) return false;
  }
  for (const Cell& c : frontier) {
    if (c == goal) return true;
  }
  return false;
}

}  // namespace gmaponet::core
