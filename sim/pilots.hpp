#pragma once
/// @file The planners of the closed loop. Their names are given in the one planner registry
/// (pipeline/planner_factory.hpp), which builds them with the functions at the end of this file.
///
/// - `gmaponet`, `gmaponet_shield`: the learned policy decides one move per step from its
///   observation of the predicted world (rl::Policy::decide; its lookahead features read the
///   predictions); the shield vetoes moves the predictions say collide (rl::RolloutOptions). Its
///   geodesic field is computed at the first step and again when the known map changes, inside the
///   step's time.
/// - `astar_replan`: exact space–time A* (baselines::AStar, hovering allowed) from the current cell
///   against the predicted movers, every step or only when the held plan conflicts with the current
///   predictions (ReplanTrigger); its wall-time budget is the per-step budget.
/// - `astar_static`: A* on the known static map only, replanned when there is no plan or the known
///   map blocks it; before every move a safety check against the predictions: a move that would
///   collide becomes a hover, or, when hovering would collide too, the safe move that gets closest
///   to the goal, followed by a new static plan from there.
/// - `sipp`: windowed safe-interval path planning (baselines::Sipp) against the prediction's
///   occupancy, over `sipp_window_steps` steps, with the exact static distance field (the policy's,
///   rl::GeodesicField) beyond the window and an RTAA* heuristic update; 40 % of the per-step budget
///   (thread CPU) and an expansion cap bound each search; the held plan is reused while it reaches
///   the goal or half a window and meets nothing the occupancy predicts.
/// - `apf`: the artificial potential field (baselines::ApfPlanner) from the current cell against
///   the predictions, every step (reactive) or on conflict; its path is flown as grid moves.
/// - `rrtstar`: OMPL RRT* (baselines::OmplPlanner) against the predictions with a per-step budget,
///   every step or on conflict; its path is flown as grid moves.
///
/// The continuous planners (APF, RRT*) check the vehicle as a point, the loop judges its cell: they
/// see every predicted box grown by half a cell, so that a cell centre outside a grown box is a cell
/// the box does not overlap (less where that would cover the UAV's own cell now, so that they can
/// still plan the way out). Their paths become grid moves along the cells the path enters
/// (gridMovesAlong). The timing of those moves is the grid's (one move per step; a diagonal covers more
/// than a cell), not the constant speed the planners checked the movers with, so the first move is
/// checked once more with the loop's cell rule against the predictions: when it collides and hovering
/// does not, the UAV hovers (a veto). Without that check, in a first measurement (16×16×6, 20 movers,
/// 10 maps), 5 of APF's 7 and 3 of RRT*'s 5 collisions were moves the predictions already said collide.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/grid_moves.hpp"
#include "core/reachability.hpp"
#include "sim/pilot.hpp"

namespace gmaponet::sim {

/// When a replanning pilot runs its planner.
enum class ReplanTrigger {
  EveryStep,   ///< at every step
  OnConflict,  ///< when there is no plan, or the held plan collides with the current predictions
};

/// "every", "conflict".
std::string toString(ReplanTrigger trigger);
/// Parses "every" / "conflict"; throws std::invalid_argument otherwise.
ReplanTrigger parseReplanTrigger(const std::string& text);

/// Options of the pilots, as `gmaponet fly` exposes them.
struct PilotOptions {
  std::optional<core::Connectivity> connectivity;   ///< the UAV's moves; empty: 8 in 2D, 26 in 3D
  std::string policy_dir;                           ///< learned pilots: the trained policy's folder (empty: the shipped one)
  ReplanTrigger replan = ReplanTrigger::EveryStep;  ///< astar_replan, apf, rrtstar
  /// RRT*'s wall-time budget per step when the flight has no per-step budget, ms (with one, RRT*
  /// gets 80 % of it, leaving the rest for turning its path into moves).
  double sampling_budget_ms = 20.0;
  /// RRT*'s iteration cap per step (0: none); with it and no time budget binding, RRT* is
  /// deterministic (tests).
  std::uint64_t sampling_max_iterations = 0;
  int sipp_window_steps = 16;                ///< sipp: the window W, steps (≥ 1)
  std::uint64_t sipp_max_expansions = 20000;  ///< sipp: expansion cap per search (≥ 1)

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// The pilots, each built from the options (the registry in pipeline/planner_factory.hpp gives them
/// their names). Each throws core::InputError("command line", "--policy", …) for a learned pilot
/// without a policy, and the policy loader's error for a bad one.
std::unique_ptr<Pilot> makePolicyPilot(const PilotOptions& options, bool shield);  ///< gmaponet[_shield]
std::unique_ptr<Pilot> makeAStarReplanPilot(const PilotOptions& options);          ///< astar_replan
std::unique_ptr<Pilot> makeStaticAStarPilot(const PilotOptions& options);          ///< astar_static
std::unique_ptr<Pilot> makeSippPilot(const PilotOptions& options);                 ///< sipp
std::unique_ptr<Pilot> makeApfPilot(const PilotOptions& options);                  ///< apf
std::unique_ptr<Pilot> makeRrtStarPilot(const PilotOptions& options);              ///< rrtstar

/// The move from `from` to the adjacent (or equal: hovering) cell `to` under the connectivity, or
/// null when no single move connects them.
const core::Move* moveBetween(const core::Cell& from, const core::Cell& to, core::Connectivity connectivity);

/// True when `move` from `from` stays on `grid` and is legal there (core::moveLegal): the static
/// half of moveClear.
bool moveStaticallyLegal(const core::VoxelGrid& grid, const core::Cell& from, const core::Move& move);

/// True when `move` from `from` at time t0 stays on `grid`, is legal there (core::moveLegal) and
/// meets no mover of `movers` (core::moveCollidesWithMovers).
bool moveClear(const core::VoxelGrid& grid, core::MoverTimeline& movers, const core::Cell& from,
               const core::Move& move, double t0_s);

/// Hovering (a zero move) first, then every move of the connectivity.
const std::vector<core::Move>& movesWithWait(core::Connectivity connectivity);

/// True when flying `plan` (one cell per step from time 0) breaks the known static map's move rule
/// or collides with a mover of `movers` by core::moveCollidesWithMovers, or when a step of it is not
/// a single move.
bool planConflicts(const core::World& world, core::MoverTimeline& movers, const std::vector<core::Cell>& plan,
                   core::Connectivity connectivity);

/// Grid moves along a continuous path that starts in `start`: through the cells the path enters (sampled
/// every tenth of a cell of arc), from each cell the farthest of the next three it can reach by one
/// legal move of the connectivity on `grid` (so a staircase of face steps becomes a diagonal), through
/// a free face neighbour where none is; ending in the cell of the path's end, or where no legal move
/// continues it.
std::vector<core::Cell> gridMovesAlong(const core::VoxelGrid& grid, const std::vector<core::Vec3>& path,
                                       const core::Cell& start, core::Connectivity connectivity);

}  // namespace gmaponet::sim
