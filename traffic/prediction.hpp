#pragma once
/// @file The one prediction model every planner in the loop gets: constant-velocity extrapolation
/// of each known mover from its current state, as a world whose clock starts now.

#include <vector>

#include "core/voxel_grid.hpp"
#include "core/world.hpp"
#include "traffic/sensing.hpp"

namespace gmaponet::traffic {

/// The world a planner sees at a step: the known static map, and every known mover as a box moving
/// on from its current position at its current velocity, in a straight line, for `horizon_steps`
/// steps (a core::MovingObstacle on a two-point polyline, so every planner reads it through the
/// usual interfaces). Time 0 of the returned world is the current step. A mover with zero velocity
/// is predicted to stay where it is.
core::World predictedWorld(const core::VoxelGrid& known, const std::vector<MoverEstimate>& movers, double time_step_s,
                           int horizon_steps, const core::GeoOrigin& origin = {});

}  // namespace gmaponet::traffic
