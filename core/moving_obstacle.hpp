#pragma once
/// @file Time-parameterised obstacles: an axis-aligned box that travels along a polyline.

#include <vector>

#include "core/geometry.hpp"

namespace gmaponet::core {

/// How a moving obstacle follows its polyline.
enum class MotionMode {
  PingPong,  ///< w0 → … → wN → … → w0 → … (back and forth), at constant speed
  Loop,      ///< w0 → … → wN → w0 → … (closed patrol), at constant speed
  /// Once, on a timetable: at waypoint i at time times_s[i], straight between (a trajectory of
  /// another vehicle: speeds vary, equal consecutive points are a hover); before the first time it
  /// holds the first point, after the last time the last point.
  Timed,
};

/// An axis-aligned box whose centre moves along a piecewise-linear path: at constant speed forever
/// (PingPong, Loop), or on a timetable (Timed). Time t = 0 is the start of the plan; `phase_s`
/// shifts where on its cycle a cyclic obstacle is at t = 0.
struct MovingObstacle {
  std::vector<Vec3> waypoints_m;  ///< polyline of the box centre, local frame, metres (≥ 1 point)
  /// Constant speed along the polyline, m/s (0 = parked at w0). Timed: the largest speed of the
  /// timetable (a bound that planners and the smoother use for the motion between two samples).
  double speed_mps = 0.0;
  MotionMode mode = MotionMode::PingPong;
  Vec3 half_extent_m = Vec3::Constant(0.45);  ///< half size of the box along x, y, z, metres
  double phase_s = 0.0;                       ///< time offset along the cycle, seconds (not used by Timed)
  std::vector<double> times_s;                ///< Timed: time at each waypoint, non-decreasing; else empty

  /// A Timed obstacle that follows `times_s` through `waypoints_m` (speed_mps set to the largest
  /// speed). Throws std::invalid_argument like validate().
  static MovingObstacle timed(std::vector<Vec3> waypoints_m, std::vector<double> times_s, const Vec3& half_extent_m);

  /// Throws std::invalid_argument on an empty path, negative speed or non-positive extents, and for
  /// Timed on times that are not one per waypoint, not finite, decreasing, or faster than speed_mps.
  void validate() const;
  /// Length of one full cycle of the motion, metres (Timed: the polyline's length).
  double cycleLength() const;
  /// Centre of the box at time t, local frame, metres.
  Vec3 positionAt(double t_s) const;
  /// Velocity of the box centre at time t, m/s (one-sided at the waypoints: that of the piece that
  /// starts there; zero when parked or holding).
  Vec3 velocityAt(double t_s) const;
  /// Times in (t0, t1) at which the centre changes direction or speed (ascending): between two
  /// consecutive ones, and t0 and t1, the centre moves along one straight piece at one velocity.
  std::vector<double> breakTimes(double t0_s, double t1_s) const;
  /// True when p lies strictly inside the box at time t, grown by `inflate_m` on every side.
  bool contains(const Vec3& p, double t_s, double inflate_m = 0.0) const;
  /// Distance from p to the box at time t (0 inside), metres.
  double distance(const Vec3& p, double t_s) const;
  /// True when the box at time t overlaps the open cube of cell `c` (cell side `cell_size_m`).
  bool overlapsCell(const Cell& c, double cell_size_m, double t_s) const;

  friend bool operator==(const MovingObstacle& a, const MovingObstacle& b) {
    return a.waypoints_m == b.waypoints_m && a.speed_mps == b.speed_mps && a.mode == b.mode &&
           a.half_extent_m == b.half_extent_m && a.phase_s == b.phase_s && a.times_s == b.times_s;
  }
};

/// True when the open box (centre, half extents) overlaps the open cube of cell `c` (cell side
/// `cell_size_m`): the occupancy rule of every discrete component, whatever says where a box is.
bool boxOverlapsCell(const Vec3& center_m, const Vec3& half_extent_m, const Cell& c, double cell_size_m);

}  // namespace gmaponet::core
