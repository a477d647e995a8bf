#pragma once
/// @file The one interface every planner implements — exact A*, RRT*, APF and the learned policy.

#include <map>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/trajectory.hpp"
#include "core/world.hpp"

namespace gmaponet::core {

/// Outcome of a planning query. Expected outcomes are statuses, never exceptions.
enum class PlanStatus {
  Success,       ///< a collision-free path from start to goal
  NoPath,        ///< the planner finished and proved or concluded that it has no path
  Timeout,       ///< the time or iteration budget ran out first
  InvalidStart,  ///< the start is outside the map or blocked
  InvalidGoal,   ///< the goal is outside the map or blocked
  Failed,        ///< anything else (the message says what)
};

std::string toString(PlanStatus status);

/// Start and goal cells of a query; the planner plans between their centres.
struct PlanQuery {
  Cell start;
  Cell goal;
  double start_time_s = 0.0;  ///< world time at the start (moving obstacles are evaluated from here)
};

/// One point of an anytime planner's progress: the length of the path it would return at that time.
struct ProgressSample {
  double time_ms = 0.0;   ///< wall time since the query started, milliseconds
  double length_m = 0.0;  ///< length of the best path held then, metres
};

/// What a planner returns.
struct PlanResult {
  PlanStatus status = PlanStatus::Failed;
  std::string message;
  std::vector<Vec3> waypoints_m;           ///< coarse path in the local frame, start first, goal last
  std::vector<double> times_s;             ///< arrival time per waypoint for time-aware planners, else empty
  std::vector<Cell> cells;                 ///< grid planners: the cell sequence (one per move), else empty
  double length_m = 0.0;                   ///< length of waypoints_m, metres
  double planning_ms = 0.0;                ///< wall time of the query, milliseconds
  std::map<std::string, double> counters;  ///< planner-specific: expansions, iterations, tree_size, …
  /// Anytime planners: one sample each time the path they would return got shorter, in time order
  /// (lengths strictly decreasing; the last one is the returned path's). Empty for planners that
  /// produce one path, whose first solution is the result at planning_ms.
  std::vector<ProgressSample> progress;

  explicit operator bool() const { return status == PlanStatus::Success; }
};

/// A planner is configured at construction (its settings struct) and then answers queries.
class Planner {
 public:
  virtual ~Planner() = default;
  /// Short identifier used in the CLI and in benchmark tables ("astar", "rrtstar", …).
  virtual std::string name() const = 0;
  /// Plans one query. Never throws for an expected outcome (no path, timeout, bad start or goal).
  virtual PlanResult plan(const World& world, const PlanQuery& query) = 0;
};

/// InvalidStart / InvalidGoal with a message when an end is outside the map, blocked, or covered by
/// a moving obstacle at the start time; Success otherwise. Shared by every planner.
PlanStatus checkQueryEnds(const World& world, const PlanQuery& query, std::string* message);

/// Centres of the cells, metres.
std::vector<Vec3> cellCenters(const VoxelGrid& grid, const std::vector<Cell>& cells);

/// Arrival times for an untimed path flown at constant speed from t0.
std::vector<double> constantSpeedTimes(const std::vector<Vec3>& waypoints, double speed_mps, double t0_s);

/// The planner's timing, or — for planners that do not reason about time — constant-speed timing at
/// the world's grid speed (cell size / time step) from `start_time_s`. This is the timing every
/// untimed path is checked against moving obstacles with.
std::vector<double> planTimes(const PlanResult& result, const World& world, double start_time_s = 0.0);

/// The coarse path flown exactly as planned: straight segments between the waypoints with the speeds
/// that planTimes() implies, and a hover (speed 0) wherever the planner waits. No smoothing: turn and
/// acceleration limits are not considered (the optimisation stage exists for that).
Trajectory flyAsPlanned(const PlanResult& result, const World& world, double load_kg, double start_time_s = 0.0);

/// Drops interior cells that lie on a straight line between their neighbours (same move direction),
/// keeping start, goal and every turn: the waypoint form of a grid path.
std::vector<std::size_t> turnIndices(const std::vector<Cell>& cells);

}  // namespace gmaponet::core
