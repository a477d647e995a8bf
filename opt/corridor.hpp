#pragma once
/// @file Convex free corridors around a coarse path: one axis-aligned box per segment.
///
/// Why boxes: the world's obstacles are grid cells, so the largest free boxes have faces on cell
/// planes (offset by the safety radius) and are found by growing a seed one cell layer at a time.
/// A segment whose two end points lie in one box lies in it entirely (boxes are convex), so
/// "every waypoint and every segment keeps the safety radius" becomes the simple bounds
/// p_i ∈ box_{i−1} ∩ box_i — an intersection of boxes is a box. The NLP then has no obstacle
/// constraint rows at all, only nearby obstacles shape it, and its size grows linearly with the path.
/// The price is conservatism: the corridor only allows what the grown boxes contain (the
/// `growth_cells` setting trades freedom against build time), and the safety radius is applied
/// along the axes (an L∞ margin), which implies the validator's Euclidean clearance.

#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/uav.hpp"
#include "core/world.hpp"

namespace gmaponet::opt {

/// Closed axis-aligned box in the local frame, metres.
struct Box {
  core::Vec3 lo = core::Vec3::Zero();
  core::Vec3 hi = core::Vec3::Zero();

  bool empty() const { return (lo.array() > hi.array()).any(); }
  bool contains(const core::Vec3& p, double tol = 0.0) const {
    return (p.array() >= lo.array() - tol).all() && (p.array() <= hi.array() + tol).all();
  }
  Box intersect(const Box& o) const { return {lo.cwiseMax(o.lo), hi.cwiseMin(o.hi)}; }
};

/// Corridor options.
struct CorridorSettings {
  double safety_radius_m = 2.0;  ///< every point of a box keeps at least this (L∞) distance from obstacles
  int growth_cells = 2;          ///< a box grows at most this many cell layers beyond its seed on every side
  bool altitude_band = true;     ///< 3D worlds: cut each box to the eq 33 band over the terrain under it
};

/// The corridor, or why none exists.
struct Corridor {
  std::vector<Box> boxes;      ///< one per segment of the path
  bool ok = false;
  std::size_t failed_segment = 0;
  std::string message;         ///< where and why the corridor could not be built
};

/// Builds one free box per segment of `path_m` (consecutive points must differ). Each box contains
/// its segment — or, when the segment itself comes closer than the radius to an obstacle (sampling
/// planners cut corners), the inset cells of its two ends, if those cells are free — keeps
/// `safety_radius_m` from every statically occupied cell (cells outside the grid
/// do not count, but boxes stay inside the map) and, on 3D worlds with `altitude_band`, lies inside
/// the eq 33 band [max terrain + min clearance, min(min terrain + relative max, absolute max)] over the
/// terrain columns it covers. 2D worlds have no altitude: their boxes are flat at the path's height.
/// Fails (ok = false, with the segment and a message) when neither seed is free (the segment's end
/// cells touch an obstacle, or cells are not wider than twice the radius), or when the band leaves
/// no height inside a box.
Corridor buildCorridor(const core::World& world, const core::UavParams& uav, const std::vector<core::Vec3>& path_m,
                       const CorridorSettings& settings);

/// Adds waypoints to segments that have neither seed of buildCorridor (typically a sampling
/// planner's diagonal that passes an obstacle's corner closer than the radius): one in the middle of
/// the stretch of the segment inside every cell it crosses, so that consecutive waypoints lie in
/// face-adjacent free cells. `times_s` (empty or one per point) is interpolated alongside.
std::vector<core::Vec3> refineForCorridor(const core::World& world, const core::UavParams& uav,
                                          const std::vector<core::Vec3>& path_m, const CorridorSettings& settings,
                                          std::vector<double>* times_s);

/// Splits every segment of `path_m` into equal pieces no longer than `max_length_m`, dropping
/// repeated points. With `times_s` (one per point), the times are interpolated along each piece;
/// a repeated point keeps the later time (a planner's wait is absorbed by the legs around it).
/// Returns the points and, when times were given, their times in `times_out`.
std::vector<core::Vec3> resamplePath(const std::vector<core::Vec3>& path_m, double max_length_m,
                                     const std::vector<double>& times_s = {}, std::vector<double>* times_out = nullptr);

}  // namespace gmaponet::opt
