#pragma once
/// @file The hindsight optimum of a flight: exact space–time A* (hovering allowed, a hover costing
/// one cell) from the start at time 0, with the whole static map and the movers' realised tracks —
/// everything no planner in the loop could know. The reference of the length and time ratios.

#include <vector>

#include "core/grid_moves.hpp"
#include "core/planner.hpp"
#include "sim/flight.hpp"
#include "traffic/traffic.hpp"

namespace gmaponet::sim {

/// The best flight in hindsight.
struct HindsightOptimum {
  core::PlanStatus status = core::PlanStatus::Failed;  ///< Success, or NoPath when none exists within the step limit
  std::vector<core::Cell> cells;                       ///< one cell per step, start first
  double length_m = 0.0;                               ///< geometric length (hovers add none)
  int steps = 0;                                       ///< flight time in steps
};

/// baselines::AStar (time-aware, the given connectivity, horizon `max_steps`) on the mission's
/// static map against traffic.timeline(): the movers exactly as they really moved.
HindsightOptimum hindsightOptimum(const Mission& mission, const traffic::Traffic& traffic,
                                  core::Connectivity connectivity, int max_steps);

}  // namespace gmaponet::sim
