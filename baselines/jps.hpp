#pragma once
/// @file Jump point search on 2D 8-connected grids (Harabor & Grastien 2011, "Online Graph Pruning
/// for Pathfinding on Grid Maps", AAAI; the no-corner-cutting rules of Harabor & Grastien 2014,
/// "Improving Jump Point Search", ICAPS): exact, the same lengths as baselines::AStar.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/grid_moves.hpp"
#include "core/planner.hpp"

namespace gmaponet::baselines {

/// Jump point search options.
struct JpsSettings {
  /// Neighbourhood; empty or Eight (the only one jump point search prunes here).
  std::optional<core::Connectivity> connectivity;
  /// Worlds with moving obstacles: false refuses them (PlanStatus::Failed: this is a static
  /// planner), true plans on the static grid as if nothing moved.
  bool ignore_movers = false;
  /// Stop with Timeout after this many expansions (0: no limit).
  std::uint64_t max_expansions = 0;
  /// Stop with Timeout after this wall time, milliseconds (0: no limit).
  double time_budget_ms = 0.0;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Jump point search (Harabor & Grastien 2011) under the grid's move rule (core::moveLegal: a
/// diagonal move needs both cells beside it free, Moving AI's "no corner cutting"), with the pruning
/// and forced-neighbour rules of that setting (Harabor & Grastien 2014): a diagonal step has no forced
/// neighbour; a straight step in direction d stops at a cell whose side cell s is free while the cell
/// behind it (s − d) is blocked, and from there also tries s and the diagonal d + s. A* runs on the
/// jump points with the octile heuristic, so lengths are exactly A*'s (tests/baselines/jps_test.cpp
/// checks them against baselines::AStar on every Moving AI problem of the repository and on random
/// grids). The object keeps a bit-packed copy of the grid (rows and, transposed, columns, with the
/// cells that have a forced neighbour per direction) and, per cell and straight direction, where the
/// straight jump from it ends; both are rebuilt only when a query's grid differs from the last one.
/// A straight jump is then one table look-up (and a goal check), a diagonal step two. Grids with a
/// side of 32767 cells or more have no table and scan the bit lines, 64 cells per step.
///
/// 2D 8-connected grids only. A 3D grid, another connectivity or a world with moving obstacles
/// (unless ignore_movers) is refused with PlanStatus::Failed and a message: the 26-connected
/// generalisation needs its own canonical ordering and forced-neighbour rules under the 3D
/// bounding-box rule, which this class does not implement (docs/plan.md).
/// Not thread-safe: the object keeps its search memory and the packed grid between queries.
class Jps : public core::Planner {
 public:
  explicit Jps(JpsSettings settings = {});
  ~Jps() override;
  Jps(Jps&&) noexcept;
  Jps& operator=(Jps&&) noexcept;

  std::string name() const override { return "jps"; }
  core::PlanResult plan(const core::World& world, const core::PlanQuery& query) override;
  const JpsSettings& settings() const { return settings_; }

 private:
  struct Memory;
  JpsSettings settings_;
  std::unique_ptr<Memory> memory_;
};

}  // namespace gmaponet::baselines
