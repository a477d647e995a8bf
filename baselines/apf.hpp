#pragma once
/// @file Artificial potential field planner (Khatib 1986) with local-minimum escapes.
///
/// Potentials, with distances measured in cells so that the defaults fit any cell size:
/// - attractive (quadratic near the goal, conic far from it): with d the distance to the goal,
///   U_att = ½ ζ d² for d ≤ d*, and ζ d* d − ½ ζ d*² beyond, so the pull is ζ d near the goal and
///   has the constant magnitude ζ d* far from it;
/// - repulsive (Khatib): with ρ the distance to the nearest static obstacle (occupied cells as
///   boxes, and the map's boundary, since cells outside the grid count as occupied),
///   U_rep = ½ η (1/ρ − 1/ρ0)² for ρ ≤ ρ0, 0 beyond; ρ and its direction come from an exact local
///   search of the cells within ρ0 (no distance-field precomputation, so maps of any size cost
///   nothing up front);
/// - each moving obstacle adds the same Khatib term for the distance to its box at its current
///   position, i.e. at the time t0 + travelled distance / v (v = cellSize / timeStep, the time
///   model of baselines/timed_path.hpp), with its own influence distance.
///
/// Motion: continuous, in fixed steps of step_cells along −∇U (2D maps keep z at the layer's
/// centre). A step is taken only when the exact segment check passes (every cell it crosses is
/// free, and no mover box touches the vehicle during the step at its constant-speed times); when
/// it fails the step is halved up to three times. So a returned path never passes through an
/// obstacle and never meets a mover when flown at v. Within one step of the goal, a free straight
/// segment to the goal ends the search.
///
/// Local minima: the search is stuck when the best distance to the goal has not improved by a
/// tenth of a step for stall_iterations steps, or when no step can be taken. The escape is
/// (Barraquand & Latombe's randomized potential planner) a random walk of walk_steps seeded
/// random-direction steps, each checked like any other, after which descent resumes; with
/// RandomWalkThenWavefront, after random_walks walks that did not get closer than the best distance
/// so far, a wavefront (breadth-first search over free cells with the grid's legal moves, at most
/// wavefront_max_cells cells) finds the nearest cell that is a cell closer to the goal than the best
/// distance so far, and the vehicle flies the cell centres to it (each segment checked, at its
/// time). Every wavefront escape lowers the best distance by at least one cell, so escapes
/// terminate. Results: NoPath when the wavefront finds no closer cell in the reachable region
/// (or the escapes are exhausted, or escape is None), Timeout when max_iterations or
/// time_budget_ms run out.
///
/// The trace (one waypoint per step) is then shortened by line-of-sight pruning that keeps it valid
/// (baselines::pruneWaypoints), unless prune is off. Deterministic: the random walks draw from a
/// generator seeded with `seed` at every query; the time budget is only a safety net.

#include <cstdint>
#include <optional>
#include <string>

#include "core/grid_moves.hpp"
#include "core/planner.hpp"

namespace gmaponet::baselines {

/// How the APF leaves a local minimum.
enum class ApfEscape {
  None,                     ///< NoPath at the first local minimum
  RandomWalk,               ///< random walks only
  RandomWalkThenWavefront,  ///< random walks, then a bounded wavefront to a cell nearer the goal
};

/// APF options. Distances are in cells of the world's grid.
struct ApfSettings {
  double attractive_gain = 1.0;          ///< ζ, per cell
  double conic_radius_cells = 3.0;       ///< d*: quadratic attraction inside, conic beyond
  double repulsive_gain = 1.0;           ///< η, cells³
  double influence_cells = 1.5;          ///< ρ0 of static obstacles and the map boundary
  double mover_influence_cells = 2.0;    ///< ρ0 of moving obstacles
  double step_cells = 0.25;              ///< length of one step
  /// Step limit, all steps counted (descent, walks, wavefront); 0: 50 · (nx + ny + nz) / step_cells.
  std::uint64_t max_iterations = 0;
  double time_budget_ms = 1000.0;        ///< wall-time limit, milliseconds (> 0)
  int stall_iterations = 40;             ///< steps without progress that make a local minimum
  ApfEscape escape = ApfEscape::RandomWalkThenWavefront;
  int random_walks = 3;                  ///< walks per local minimum before the wavefront
  int walk_steps = 20;                   ///< steps of one random walk
  int max_escapes = 500;                 ///< escapes per query before NoPath
  std::uint64_t wavefront_max_cells = 200000;  ///< cells one wavefront may visit
  /// Wavefront moves; empty: 8 in 2D, 26 in 3D (legal moves as in A*: free bounding box).
  std::optional<core::Connectivity> connectivity;
  bool prune = true;                     ///< line-of-sight pruning of the trace
  bool avoid_movers = true;              ///< false: moving obstacles neither repel nor are checked
  std::uint64_t seed = 1;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Potential-field planner over the grid world.
class ApfPlanner : public core::Planner {
 public:
  /// Throws std::invalid_argument on invalid settings.
  explicit ApfPlanner(ApfSettings settings = {});

  std::string name() const override { return "apf"; }
  /// Counters: iterations (steps tried), escapes, random_walks, wavefronts, trace_points,
  /// raw_length_m (the trace before pruning).
  core::PlanResult plan(const core::World& world, const core::PlanQuery& query) override;
  const ApfSettings& settings() const { return settings_; }

 private:
  ApfSettings settings_;
};

}  // namespace gmaponet::baselines
