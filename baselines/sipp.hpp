#pragma once
/// @file Windowed safe-interval path planning among predicted moving obstacles: SIPP (Phillips &
/// Likhachev 2011, "SIPP: Safe Interval Path Planning for Dynamic Environments") searched over a
/// window of W steps (windowed / cooperative A*, Silver 2005), with an exact static distance beyond
/// it and a real-time heuristic update (RTAA*, Koenig & Likhachev 2006) when it stops early.
///
/// States are (cell, safe interval): a maximal run of steps 0 … W during which the cell is free of
/// the occupancy (a core::MoverTimeline, time k · timeStep()). Every step beyond W counts as free:
/// the window is where the movers are searched, the remainder is priced by the heuristic, which must
/// be consistent and admissible on the static map (the exact static distance to the goal, say). A
/// transition waits in the cell, then makes one grid move whose arrival lies in a safe interval of
/// the target, under the rule of core::moveCollidesWithMovers (bounding-box cells free at arrival, no
/// swap), at the earliest departure that allows it. Costs are those of exact space–time A*
/// (baselines::AStar): a move costs its length in cells, a step of hovering `wait_cost_cells`.
/// Because a later arrival in the same interval can be cheaper when moves and waits cost
/// differently, each state keeps its Pareto set of (arrival, cost) labels: a label is dropped only
/// when another arrives no later and costs no more after waiting out the difference. So the search
/// is exact: with the window covering the flight it returns the space–time optimum.
///
/// The search ends at the first label popped at the goal, or at the window's edge (arrival ≥ W: its
/// cost to go is the heuristic's), or when the expansion cap or the time budget runs out; then it
/// returns the path to the best open label (lowest f) and raises the learned heuristic of every
/// expanded cell to f* − g (RTAA*), so that repeated searches from a trap do not livelock.

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "core/geometry.hpp"
#include "core/grid_moves.hpp"
#include "core/planner.hpp"
#include "core/reachability.hpp"
#include "core/voxel_grid.hpp"

namespace gmaponet::baselines {

/// SIPP options.
struct SippSettings {
  std::optional<core::Connectivity> connectivity;  ///< empty: 8 in 2D, 26 in 3D
  int window_steps = 16;                           ///< W: steps searched against the occupancy (≥ 1)
  std::uint64_t max_expansions = 20000;            ///< expansion cap per search (≥ 1)
  double time_budget_ms = 0.0;                     ///< thread CPU time per search (0: none)
  double wait_cost_cells = 1.0;                    ///< cost of one step of hovering (≥ 0)

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// How a search ended.
enum class SippEnd {
  Goal,        ///< reached the goal within the window
  WindowEdge,  ///< reached the window's edge; the rest is the heuristic's
  Partial,     ///< the cap or the budget ran out: the path to the best open label
  NoPath,      ///< nothing is reachable
};

/// One search.
struct SippResult {
  SippEnd end = SippEnd::NoPath;
  std::vector<core::Cell> cells;  ///< one cell per step from the start (a repeat is a hover)
  double cost = 0.0;              ///< of `cells`, in cells (moves by length, hovers by wait cost)
  double f = 0.0;                 ///< cost + heuristic at the last cell
  std::uint64_t expansions = 0;
  /// Expanded cells and their lowest cost, for the heuristic update (Partial and WindowEdge only).
  std::vector<std::pair<std::size_t, double>> expanded;
};

/// The search. Not thread-safe: keeps its memory between queries.
class Sipp {
 public:
  explicit Sipp(SippSettings settings = {});
  const SippSettings& settings() const { return settings_; }

  /// Searches from `start` at step 0 to `goal` on `grid` (the static map) against `occupancy`
  /// (time step of its world). `heuristic(c)`: a lower bound of the static cost from c to the goal
  /// (∞: unreachable).
  SippResult plan(const core::VoxelGrid& grid, core::MoverTimeline& occupancy, const core::Cell& start,
                  const core::Cell& goal, const std::function<double(const core::Cell&)>& heuristic);

 private:
  struct Label {
    std::size_t cell;
    int arrival;
    int interval_end;  ///< last free step of its interval (kOpen: free to the window's end and beyond)
    double g;
    double f;
    std::int64_t parent;
  };
  void markOccupancy(const core::VoxelGrid& grid, core::MoverTimeline& occupancy);
  bool occupiedAt(std::size_t cell, int t) const;
  /// The safe intervals of a cell that meet [from, to], as (first, last) steps.
  void intervals(std::size_t cell, int from, int to, std::vector<std::pair<int, int>>& out) const;

  SippSettings settings_;
  int words_ = 0;
  std::vector<std::uint64_t> bits_;  ///< per cell, W + 1 bits: occupied at step t
  std::vector<std::size_t> touched_;
  std::vector<Label> labels_;
};

}  // namespace gmaponet::baselines
