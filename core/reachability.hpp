#pragma once
/// @file Yes/no reachability (breadth-first), used to guarantee that generated maps are solvable.
/// The optimal planners live in baselines/; this only answers "is there any path".

#include <cstdint>
#include <functional>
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

/// The box one moving obstacle covers at an instant.
struct MoverBox {
  Vec3 center_m;       ///< local frame, metres
  Vec3 half_extent_m;  ///< half size along x, y, z, metres
};

/// Appends the box of every moving obstacle at time t to `out`: any account of where the movers
/// are (the realised tracks of a simulation, say) other than the world's own polylines.
using MoverBoxesAt = std::function<void(double t_s, std::vector<MoverBox>& out)>;

/// Cells covered by moving obstacles, computed once per time and cached: discrete searches ask the
/// same times (t0 + k · step) over and over. Not thread-safe; one per search.
class MoverTimeline {
 public:
  /// The world's own moving obstacles.
  explicit MoverTimeline(const World& world) : world_(&world), active_(world.hasMovers()) {}
  /// Movers from `boxes` instead of the world's (whose movers are then ignored); the world gives the
  /// grid and the time step. `active` false: nothing moves.
  MoverTimeline(const World& world, MoverBoxesAt boxes, bool active)
      : world_(&world), boxes_(std::move(boxes)), active_(active) {}
  /// True when a moving obstacle overlaps the open cube of cell c at time t (core::boxOverlapsCell);
  /// for the world's own movers the same answer as World::movingOccupied(c, t).
  bool occupied(const Cell& c, double t_s);
  /// Every cell a moving obstacle overlaps at time t (computed once per time; the reference stays
  /// valid until the cache is cleared, after 65536 distinct times).
  const std::vector<Cell>& cellsAt(double t_s);
  /// False when nothing moves: then no move collides.
  bool active() const { return active_; }
  const World& world() const { return *world_; }

 private:
  struct Covered {
    std::vector<Cell> cells;  ///< in the order the boxes gave them
    /// Grids up to 2^20 cells: one bit per cell (occupied() reads one bit), and the covered cells
    /// outside the grid as sorted keys; larger grids: every covered cell as a sorted key.
    std::vector<std::uint64_t> bits;
    std::vector<std::uint64_t> keys;
  };
  const Covered& coveredAt(double t_s);
  const World* world_;
  MoverBoxesAt boxes_;
  bool active_;
  std::vector<MoverBox> scratch_;
  std::unordered_map<double, Covered> cache_;
};

/// Rule shared by every discrete time-aware component: the move `from` (at time t0) → `to` (at
/// t0 + timeStep()) collides when `to` or any bounding-box cell of the move is covered at the arrival
/// time, or when `to` was covered at t0 and `from` is covered at the arrival (the obstacle and the
/// vehicle swap cells). A zero move is waiting.
bool moveCollidesWithMovers(MoverTimeline& movers, const Cell& from, const Move& move, double t0_s);

}  // namespace gmaponet::core
