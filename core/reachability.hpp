#pragma once
/// @file Yes/no reachability (breadth-first), used to guarantee that generated maps are solvable.
/// The optimal planners live in baselines/; this only answers "is there any path".

#include <unordered_map>
#include <vector>

#include "core/geometry.hpp"
#include "core/grid_moves.hpp"
#include "core/world.hpp"

namespace gmaponet::core {

/// True when goal can be reached from start through statically free cells.
bool staticallyReachable(const World& world, const Cell& start, const Cell& goal, Connectivity connectivity);

/// True when goal can be reached within `max_steps` discrete steps (t = k · timeStep()), waiting
/// allowed, avoiding moving obstacles at every step and swapping places with none (the space–time
/// rule of the time-aware A*).
bool reachableInTime(const World& world, const Cell& start, const Cell& goal, Connectivity connectivity,
                     int max_steps);

/// Cells covered by moving obstacles, computed once per time and cached: discrete searches ask the
/// same times (t0 + k · step) over and over. Not thread-safe; one per search.
class MoverTimeline {
 public:
  explicit MoverTimeline(const World& world) : world_(&world) {}
  /// Same answer as World::movingOccupied(c, t).
  bool occupied(const Cell& c, double t_s);
  const World& world() const { return *world_; }

 private:
  const std::vector<Cell>& cellsAt(double t_s);
  const World* world_;
  std::unordered_map<double, std::vector<Cell>> cache_;
};

/// Rule shared by every discrete time-aware component: the move `from` (at time t0) → `to` (at
/// t0 + timeStep()) collides when `to` or any bounding-box cell of the move is covered at the arrival
/// time, or when `to` was covered at t0 and `from` is covered at the arrival (the obstacle and the
/// vehicle swap cells). A zero move is waiting.
bool moveCollidesWithMovers(MoverTimeline& movers, const Cell& from, const Move& move, double t0_s);

}  // namespace gmaponet::core
