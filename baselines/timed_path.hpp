#pragma once
/// @file Exact checks of a path flown at constant speed (static cells and moving boxes), and
/// shortening that keeps a valid path valid. Shared by the continuous baselines (OMPL, APF).
///
/// Time model (core::planTimes, the one `gmaponet bench` and `gmaponet plan` validate untimed paths
/// with): the vehicle leaves the first waypoint at t0 and flies every segment at the constant speed
/// v = cellSize / timeStep (the world's grid speed), so the time at a point is
/// t0 + (arc length travelled) / v. A segment is free when every cell it passes through is free
/// (core::forEachCellOnSegment, the validator's own walk) and no moving obstacle's box, closed and
/// grown by a margin of 1e-6 cell sizes, contains the vehicle at any instant of the segment. The
/// moving check is exact, not sampled: on each interval where a mover's centre moves along one
/// straight piece of its polyline, the vehicle–box offset is linear in time and a slab test decides.

#include <cstdint>
#include <optional>
#include <vector>

#include "core/geometry.hpp"
#include "core/world.hpp"

namespace gmaponet::baselines {

/// First contact of a timed segment with a moving obstacle.
struct MoverHit {
  std::size_t mover = 0;  ///< index into World::movers()
  double t_s = 0.0;       ///< world time of the first contact, seconds
};

/// Where a timed path first meets a moving obstacle.
struct MoverConflict {
  std::size_t segment = 0;  ///< index of the segment (waypoint i → i + 1)
  std::size_t mover = 0;    ///< index into World::movers()
  double t_s = 0.0;         ///< world time of the first contact, seconds
};

/// Segment and path checks against one world. Cheap to construct; keeps a reference to the world.
class TimedPathChecker {
 public:
  /// `avoid_movers` false ignores moving obstacles (static checks only).
  explicit TimedPathChecker(const core::World& world, bool avoid_movers = true);

  const core::World& world() const { return *world_; }
  /// Constant flight speed v = cellSize / timeStep, m/s.
  double speed() const { return speed_mps_; }
  /// True when moving obstacles are checked (the world has some and they are not ignored).
  bool checksMovers() const { return check_movers_; }

  /// Every cell the segment passes through is inside the grid and statically free.
  bool staticFree(const core::Vec3& a, const core::Vec3& b) const;
  /// Flown from `a` at world time `t_a` at speed(), the segment meets no moving obstacle.
  /// Returns the earliest contact (mover and time), or nothing.
  std::optional<MoverHit> moverHit(const core::Vec3& a, const core::Vec3& b, double t_a) const;
  /// staticFree and no mover hit.
  bool segmentFree(const core::Vec3& a, const core::Vec3& b, double t_a) const;

  /// Arrival time at every waypoint when the path is flown at speed() from t0.
  std::vector<double> times(const std::vector<core::Vec3>& path, double t0_s) const;
  /// First segment, from index `from` on, that meets a mover; `t_from_s` is the time at waypoint
  /// `from`. Static occupancy is not looked at.
  std::optional<MoverConflict> firstMoverConflict(const std::vector<core::Vec3>& path, double t_from_s,
                                                  std::size_t from = 0) const;
  /// Static and moving check of the whole path from t0.
  bool pathFree(const std::vector<core::Vec3>& path, double t0_s) const;

 private:
  const core::World* world_;
  double speed_mps_;
  bool check_movers_;
  double margin_m_;
};

/// Greedy line-of-sight pruning: from each kept waypoint, jumps to a far later waypoint it can fly
/// to directly (galloping search: the jump doubles until it is blocked, then bisection between the
/// last free and the first blocked one) while the rest of the path, now reached earlier, still
/// meets no mover. A path valid under `checker` stays valid and never gets longer.
std::vector<core::Vec3> pruneWaypoints(const TimedPathChecker& checker, const std::vector<core::Vec3>& path,
                                       double t0_s);

/// Random shortcuts (as OMPL's PathSimplifier::shortcutPath, but time-aware and with its own seeded
/// generator): picks two points on the path by arc length and replaces what lies between them by
/// the straight segment when that segment is free and the rest of the path still meets no mover.
/// Same seed, same result. A valid path stays valid and never gets longer.
std::vector<core::Vec3> shortcutPath(const TimedPathChecker& checker, const std::vector<core::Vec3>& path,
                                     double t0_s, int attempts, std::uint64_t seed);

}  // namespace gmaponet::baselines
