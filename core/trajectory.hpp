#pragma once
/// @file A time-parameterised flight: waypoints flown in straight segments at constant speed.

#include <vector>

#include "core/geometry.hpp"

namespace gmaponet::core {

/// Waypoints p_0 … p_N with one speed per segment; the vehicle flies p_i → p_{i+1} in a straight
/// line at `speeds_mps[i]`, so times_s[i+1] = times_s[i] + |p_{i+1} − p_i| / speeds_mps[i].
/// A segment with speed 0 joins two equal points: the vehicle hovers there for times_s[i+1] − times_s[i]
/// (space–time planners wait for moving obstacles this way).
struct Trajectory {
  std::vector<Vec3> positions_m;   ///< local frame, metres (N + 1 points)
  std::vector<double> speeds_mps;  ///< N segment speeds, m/s
  std::vector<double> times_s;     ///< N + 1 arrival times, seconds since the plan started
  double load_kg = 0.0;            ///< payload carried on this flight, kg

  /// Flies `points` at one constant speed, starting at `start_time_s`.
  static Trajectory constantSpeed(std::vector<Vec3> points, double speed_mps, double load_kg = 0.0,
                                  double start_time_s = 0.0);

  std::size_t segmentCount() const { return positions_m.size() < 2 ? 0 : positions_m.size() - 1; }
  double segmentLength(std::size_t i) const { return (positions_m[i + 1] - positions_m[i]).norm(); }
  double length() const { return polylineLength(positions_m); }
  /// Time from the first to the last waypoint, seconds.
  double duration() const { return times_s.empty() ? 0.0 : times_s.back() - times_s.front(); }
  /// Recomputes times_s from the positions and speeds, keeping times_s[0] (0 when empty) and the
  /// duration of every hover.
  void retime();
  /// True when segment i is a hover (speed 0, zero length).
  bool isHover(std::size_t i) const { return speeds_mps[i] == 0.0; }
  /// Position at time t, clamped to the ends.
  Vec3 positionAt(double t_s) const;
  /// Throws std::invalid_argument when the sizes disagree, a moving segment's speed is not > 0, a
  /// hover moves, or times decrease.
  void validateShape() const;
};

}  // namespace gmaponet::core
