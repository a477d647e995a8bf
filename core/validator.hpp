#pragma once
/// @file Independent re-check of paths and trajectories against the world and the UAV limits.
///
/// The validator trusts nothing a planner or solver says about its own output: it walks every
/// segment exactly through the grid (static obstacles, leaving the map), samples it densely in time
/// (moving obstacles at the sampled time, clearance, altitude) and re-derives the dynamics.

#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/trajectory.hpp"
#include "core/uav.hpp"
#include "core/world.hpp"

namespace gmaponet::core {

/// What a violation is about.
enum class ViolationKind {
  OutOfBounds,       ///< the path leaves the grid
  StaticCollision,   ///< a segment passes through an occupied cell
  MovingCollision,   ///< a sample is inside a moving obstacle (grown by the safety radius) at its time
  Clearance,         ///< closer than the safety radius to a static obstacle
  AltitudeLow,       ///< below terrain + minimum clearance (eq 33)
  AltitudeHigh,      ///< above the relative or absolute ceiling (eq 33)
  SpeedLow,          ///< below v_min (eq 35)
  SpeedHigh,         ///< above v_max (eq 35)
  Thrust,            ///< the load and speed need more than F_max (eq 34)
  FlightTime,        ///< longer than T_max (eq 36)
  TurnAngle,         ///< heading change above the limit
  Acceleration,      ///< speed change above the acceleration limit
  Timing,            ///< times disagree with lengths and speeds, or the shape is inconsistent
};

std::string toString(ViolationKind kind);

/// One violation: where, what, the measured value and the limit it broke.
struct Violation {
  ViolationKind kind = ViolationKind::Timing;
  std::size_t segment = 0;  ///< index of the segment (or waypoint for per-waypoint checks)
  double t_s = 0.0;         ///< time of the first offending sample (0 when untimed)
  Vec3 where_m = Vec3::Zero();
  double value = 0.0;       ///< measured value in the unit of the limit
  double limit = 0.0;
  std::string what;         ///< one human-readable sentence
};

/// Validator options.
struct ValidatorSettings {
  double sample_spacing_m = 0.0;  ///< ≤ 0: a quarter of the cell size
  double safety_radius_m = 0.0;   ///< required distance to obstacles; trajectories use the UAV's value
  double clearance_cap_m = 0.0;   ///< clearance is searched up to this distance (≤ 0: two cell sizes)
  bool check_altitude = true;     ///< eq 33 band (skipped on 2D worlds, which have no altitude)
  double tolerance = 1e-6;        ///< slack on every numeric limit
};

/// Everything the validator found.
struct ValidationReport {
  std::vector<Violation> violations;
  double min_static_clearance_m = 0.0;  ///< smallest static clearance seen (capped)
  double min_moving_clearance_m = 0.0;  ///< smallest distance to a moving obstacle (infinity without)
  std::size_t samples = 0;
  bool ok() const { return violations.empty(); }
  /// Count of violations of one kind.
  std::size_t count(ViolationKind kind) const;
  /// "ok" or a one-line list of the kinds found.
  std::string brief() const;
};

/// Geometry-only check of a coarse path. `times_s` (empty or one per waypoint) enables the moving
/// obstacle check at the interpolated time.
ValidationReport validatePath(const World& world, const std::vector<Vec3>& waypoints_m,
                              const std::vector<double>& times_s = {}, const ValidatorSettings& settings = {});

/// Full check of a trajectory: geometry, moving obstacles, altitude band (eq 33), thrust (eq 34),
/// speed (eq 35), flight time (eq 36), turn angle and acceleration. The safety radius is the UAV's.
ValidationReport validateTrajectory(const World& world, const Trajectory& trajectory, const UavParams& uav,
                                    ValidatorSettings settings = {});

}  // namespace gmaponet::core
