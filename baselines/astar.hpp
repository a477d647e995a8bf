#pragma once
/// @file Exact A* on the grid (Hart, Nilsson & Raphael 1968): the optimal reference of every benchmark.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/grid_moves.hpp"
#include "core/planner.hpp"
#include "core/reachability.hpp"

namespace gmaponet::baselines {

/// A* options.
struct AStarSettings {
  /// Neighbourhood; empty picks 8 on 2D grids and 26 on 3D grids.
  std::optional<core::Connectivity> connectivity;
  /// Search in space–time when the world has moving obstacles: states are (cell, step), waiting is a
  /// move, and every move obeys core::moveCollidesWithMovers. Without movers this is plain A*.
  bool time_aware = true;
  /// Cost of hovering one step, in cells of length. The default, 1, prices a wait like a straight move
  /// (hovering costs the vehicle the same time). Near-zero costs make waiting almost free, and then
  /// every waiting variant of every state with f below the optimum is expanded: the search grows by
  /// up to the horizon (e.g. 1.2 M expansions instead of 1.5 k on paper-flight at 1e-6).
  double wait_cost_cells = 1.0;
  /// Space–time horizon in steps (0: 4 · (nx + ny + nz) + 32).
  int max_steps = 0;
  /// Stop with Timeout after this many expansions (0: no limit).
  std::uint64_t max_expansions = 0;
  /// Stop with Timeout after this wall time, milliseconds (0: no limit).
  double time_budget_ms = 0.0;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Exact A* with admissible, consistent heuristics (Manhattan, octile, 3D octile, 18-neighbour).
/// Lengths are exact: on Moving AI benchmarks it reproduces the published optima (tests/baselines).
/// Not thread-safe: the object keeps its search memory between queries for speed.
class AStar : public core::Planner {
 public:
  explicit AStar(AStarSettings settings = {});
  ~AStar() override;
  AStar(AStar&&) noexcept;
  AStar& operator=(AStar&&) noexcept;

  std::string name() const override { return "astar"; }
  core::PlanResult plan(const core::World& world, const core::PlanQuery& query) override;
  /// The same search against the movers of `movers` instead of the world's own (whose movers are
  /// then ignored; the world gives the static grid and the time step): space–time when time_aware and
  /// `movers` is active. The closed-loop simulator's hindsight optimum runs it on realised tracks.
  core::PlanResult plan(const core::World& world, const core::PlanQuery& query, core::MoverTimeline& movers);
  const AStarSettings& settings() const { return settings_; }

 private:
  struct Memory;
  AStarSettings settings_;
  std::unique_ptr<Memory> memory_;
};

}  // namespace gmaponet::baselines
