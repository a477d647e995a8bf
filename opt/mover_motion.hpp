#pragma once
/// @file Position and velocity of a moving obstacle at a time, for constraints that need dc/dt.

#include "core/geometry.hpp"
#include "core/moving_obstacle.hpp"

namespace gmaponet::opt {

/// Centre of a moving obstacle's box and its velocity at one time.
struct MoverState {
  core::Vec3 position_m = core::Vec3::Zero();
  core::Vec3 velocity_mps = core::Vec3::Zero();  ///< zero when parked; one-sided at polyline vertices
};

/// Same position as core::MovingObstacle::positionAt (constant speed along the polyline, ping-pong or
/// loop, with the phase; or the timetable of a Timed obstacle), plus the velocity of the leg the
/// obstacle is on.
MoverState moverState(const core::MovingObstacle& mover, double t_s);

}  // namespace gmaponet::opt
