#pragma once
/// @file What the policy sees: an egocentric window of grid cells (the nodes of the graph the
/// encoders attend over) plus a few global features, so that one policy runs on maps of any size.

#include <array>
#include <cstdint>
#include <vector>

#include "core/geometry.hpp"
#include "core/grid_moves.hpp"
#include "core/reachability.hpp"
#include "rl/geodesic.hpp"

namespace gmaponet::rl {

/// Size of the egocentric window, in cells from the agent.
struct ObservationSettings {
  int radius_xy = 1;  ///< the window spans 2·radius_xy + 1 cells along x and y
  int radius_z = 1;   ///< and 2·radius_z + 1 layers along z (3D maps only)

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Per-node features, in this order (kNodeFeatures floats per window cell).
enum NodeFeature : int {
  kBlocked = 0,  ///< 1 for a static obstacle or a cell outside the map
  kOutside,      ///< 1 outside the map (such nodes are also masked out of attention)
  kMoverNow,     ///< 1 when a moving obstacle overlaps the cell at the current step
  kMoverNext,    ///< 1 when one overlaps it at the next step (the step a move arrives)
  kAgent,        ///< 1 at the agent's cell (the window centre)
  kGoal,         ///< 1 at the goal cell
  kOffsetX,      ///< position relative to the agent, divided by the window radius (3 floats)
  kOffsetY,
  kOffsetZ,
  kGoalDirX,  ///< unit vector from the cell to the goal (0 at the goal) (3 floats)
  kGoalDirY,
  kGoalDirZ,
  kGoalDistance,    ///< straight-line distance from the cell to the goal: log(1 + d) / log(65), d in cells
  kGeodesicDelta,   ///< (geodesic distance of the cell − that of the agent) / 2, clipped to [−2, 2]
  kNoGeodesic,      ///< 1 when the cell has no geodesic distance (blocked, outside, cut off from the goal)
  kGeodesicExcess,  ///< detour through the cell: d(cell) + h(agent, cell) − d(agent) in cells, clipped to [−1, 1];
                    ///< h the obstacle-free move distance; 0 on a shortest static path; the agent's own
                    ///< cell carries the cost of hovering (one cell)
  kOnShortestPath,  ///< 1 when the excess is 0 (a cell other than the agent's on a shortest static path)
  kMoveCollides,    ///< 1 on a cell the agent can move to (its own cell: hovering) when that move
                    ///< collides with a moving obstacle (core::moveCollidesWithMovers): one-step lookahead
  kMoverNext2,      ///< 1 when a moving obstacle overlaps the cell two steps ahead
  kNodeFeatures
};

/// Global features of a state (kGlobalFeatures floats).
enum GlobalFeature : int {
  kGeodesicNear = 0,  ///< exp(−d / 20), d the agent's geodesic distance to the goal in cells
  kGeodesicLog,       ///< log(1 + d) / log(65)
  kStepFraction,      ///< steps taken / step limit
  kGlobalDirX,        ///< unit vector from the agent to the goal: the global goal direction (3 floats)
  kGlobalDirY,
  kGlobalDirZ,
  kGlobalDistance,  ///< log(1 + straight-line distance) / log(65)
  kGlobalFeatures
};

/// The window as a graph: node offsets, grid adjacency with self-loops, and the node each action
/// moves to. Fixed for a connectivity and window size, so encoders build their masks once.
class WindowSpec {
 public:
  WindowSpec(core::Connectivity connectivity, const ObservationSettings& settings, bool hover);

  int nodeCount() const { return static_cast<int>(offsets_.size()); }
  int centerNode() const { return center_; }
  int actionCount() const { return static_cast<int>(action_nodes_.size()); }
  /// Offset of node i from the agent, cells.
  const std::array<int, 3>& offset(int node) const { return offsets_[static_cast<std::size_t>(node)]; }
  /// Row-major N × N: 1 when nodes i and j are grid neighbours under the connectivity, or i == j.
  const std::vector<std::uint8_t>& adjacency() const { return adjacency_; }
  /// Node each action arrives at (the centre for hovering).
  const std::vector<int>& actionNodes() const { return action_nodes_; }
  /// Move of action a; hovering is the zero move.
  const core::Move& actionMove(int action) const { return actions_[static_cast<std::size_t>(action)]; }
  bool hover() const { return hover_; }
  core::Connectivity connectivity() const { return connectivity_; }
  int radiusXy() const { return radius_xy_; }
  int radiusZ() const { return radius_z_; }

 private:
  core::Connectivity connectivity_;
  bool hover_;
  int radius_xy_;
  int radius_z_;
  int center_ = 0;
  std::vector<std::array<int, 3>> offsets_;
  std::vector<std::uint8_t> adjacency_;
  std::vector<int> action_nodes_;
  std::vector<core::Move> actions_;
};

/// Where one observation goes: caller-owned arrays of nodeCount() · kNodeFeatures, nodeCount(),
/// kGlobalFeatures and actionCount() elements.
struct ObservationView {
  float* nodes = nullptr;
  float* node_valid = nullptr;  ///< 1 inside the map, 0 outside (attention mask)
  float* global = nullptr;
  std::uint8_t* action_mask = nullptr;  ///< 1 when the action is statically legal (or masking is off)
};

/// Fills one observation. `step` counts from the episode start (t = t0 + step · timeStep()).
/// With `mask_static`, moves into static obstacles, out of the map or across blocked box cells are
/// masked; moving obstacles are never masked: avoiding them is what the policy has to learn.
void buildObservation(const WindowSpec& window, const core::World& world, const GeodesicField& field,
                      core::MoverTimeline& movers, const core::Cell& agent, const core::Cell& goal, int step,
                      double start_time_s, int max_steps, bool mask_static, const ObservationView& out);

}  // namespace gmaponet::rl
