#pragma once
/// @file Time-parameterised obstacles: an axis-aligned box that travels along a polyline.

#include <vector>

#include "core/geometry.hpp"

namespace gmaponet::core {

/// How a moving obstacle repeats its polyline.
enum class MotionMode {
  PingPong,  ///< w0 → … → wN → … → w0 → … (back and forth)
  Loop,      ///< w0 → … → wN → w0 → … (closed patrol)
};

/// An axis-aligned box whose centre moves at constant speed along a piecewise-linear path, forever.
/// Time t = 0 is the start of the plan; `phase_s` shifts where on its cycle the obstacle is at t = 0.
struct MovingObstacle {
  std::vector<Vec3> waypoints_m;        ///< polyline of the box centre, local frame, metres (≥ 1 point)
  double speed_mps = 0.0;               ///< constant speed along the polyline, m/s (0 = parked at w0)
  MotionMode mode = MotionMode::PingPong;
  Vec3 half_extent_m = Vec3::Constant(0.45);  ///< half size of the box along x, y, z, metres
  double phase_s = 0.0;                 ///< time offset along the cycle, seconds

  /// Throws std::invalid_argument on an empty path, negative speed or non-positive extents.
  void validate() const;
  /// Length of one full cycle of the motion, metres.
  double cycleLength() const;
  /// Centre of the box at time t, local frame, metres.
  Vec3 positionAt(double t_s) const;
  /// True when p lies strictly inside the box at time t, grown by `inflate_m` on every side.
  bool contains(const Vec3& p, double t_s, double inflate_m = 0.0) const;
  /// Distance from p to the box at time t (0 inside), metres.
  double distance(const Vec3& p, double t_s) const;
  /// True when the box at time t overlaps the open cube of cell `c` (cell side `cell_size_m`).
  bool overlapsCell(const Cell& c, double cell_size_m, double t_s) const;

  friend bool operator==(const MovingObstacle& a, const MovingObstacle& b) {
    return a.waypoints_m == b.waypoints_m && a.speed_mps == b.speed_mps && a.mode == b.mode &&
           a.half_extent_m == b.half_extent_m && a.phase_s == b.phase_s;
  }
};

}  // namespace gmaponet::core
