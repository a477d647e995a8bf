#pragma once
/// @file Separation between vehicles that fly at the same time (a fleet's own UAVs).
///
/// Every vehicle's flight is a trajectory: positions at times, straight and at constant velocity
/// between consecutive points (a hover is two equal points). Over the time two flights share, their
/// relative position is piecewise linear, so the smallest distance on each piece between the merged
/// breakpoints is found exactly (a quadratic in time), with no sampling.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/trajectory.hpp"

namespace gmaponet::core {

/// A stretch of time during which two flights are closer than the required separation.
struct SeparationConflict {
  std::size_t a = 0;            ///< index of the first flight
  std::size_t b = 0;            ///< index of the second flight (a < b)
  double t_start_s = 0.0;       ///< when the distance first drops below the separation
  double t_end_s = 0.0;         ///< when it is back at the separation
  double min_distance_m = 0.0;  ///< smallest distance during the conflict
  double t_min_s = 0.0;         ///< when it happens
  Vec3 where_m = Vec3::Zero();  ///< midpoint of the two vehicles at t_min
};

/// What the pairwise check found.
struct SeparationReport {
  /// Smallest distance between two flights of different vehicles at the same time, metres
  /// (infinity when no two flights overlap in time).
  double min_separation_m = std::numeric_limits<double>::infinity();
  std::size_t min_a = 0;  ///< the pair and the time of min_separation_m
  std::size_t min_b = 0;
  double min_t_s = 0.0;
  std::size_t pairs_checked = 0;  ///< pairs that fly at the same time
  std::vector<SeparationConflict> conflicts;

  bool ok() const { return conflicts.empty(); }
  /// "ok" or "N conflicts, min separation X m at t = T s".
  std::string brief() const;
};

/// Checks every pair of flights whose time spans overlap, skipping pairs of the same vehicle
/// (`vehicle[i]` names the vehicle of flight i; empty: every flight is its own vehicle). A pair is
/// in conflict while its distance is below `separation_m`; touching it exactly is not a conflict.
/// Throws std::invalid_argument for a flight with fewer than one point, times that decrease or a
/// `vehicle` of the wrong size.
SeparationReport checkSeparation(const std::vector<Trajectory>& flights, double separation_m,
                                 const std::vector<int>& vehicle = {});

}  // namespace gmaponet::core
