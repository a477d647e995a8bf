#pragma once
/// @file The planning world: static occupancy, terrain, moving obstacles and the geo origin.

#include <vector>

#include "core/geometry.hpp"
#include "core/moving_obstacle.hpp"
#include "core/voxel_grid.hpp"

namespace gmaponet::core {

/// WGS84 position of the local frame's origin (the minimum corner of the grid).
struct GeoOrigin {
  double latitude_deg = 32.0275;    ///< default: Nanjing, near the paper's authors
  double longitude_deg = 118.7925;
  double altitude_m = 10.0;         ///< ellipsoidal height of the local z = 0 plane, metres

  friend bool operator==(const GeoOrigin& a, const GeoOrigin& b) {
    return a.latitude_deg == b.latitude_deg && a.longitude_deg == b.longitude_deg && a.altitude_m == b.altitude_m;
  }
};

/// Everything a planner may know about the environment.
///
/// Time model: continuous time t ≥ 0 in seconds starts when the plan starts. Discrete planners
/// (grid A* in space–time, the RL environment) advance one grid move per `timeStep()` seconds, so
/// step k happens at t = k · timeStep().
class World {
 public:
  World() = default;
  /// `terrain_m` holds one ground height per column (index y · nx + x), metres above z = 0; empty
  /// means flat ground at 0. Cells whose lower face is below the ground become occupied.
  /// Throws std::invalid_argument on a terrain of the wrong size, a bad obstacle or a non-positive step.
  World(VoxelGrid grid, std::vector<double> terrain_m = {}, std::vector<MovingObstacle> movers = {},
        GeoOrigin origin = {}, double time_step_s = 1.0);

  const VoxelGrid& grid() const { return grid_; }
  const std::vector<MovingObstacle>& movers() const { return movers_; }
  const GeoOrigin& origin() const { return origin_; }
  const std::vector<double>& terrain() const { return terrain_m_; }
  /// Duration of one discrete grid move, seconds.
  double timeStep() const { return time_step_s_; }
  bool hasMovers() const { return !movers_.empty(); }
  double cellSize() const { return grid_.cellSize(); }

  /// Ground height under column (x, y), metres above z = 0 (0 outside the grid or on flat terrain).
  double terrainHeight(int x, int y) const;
  /// Ground height under a point, metres.
  double terrainAt(const Vec3& p) const { const Cell c = grid_.cellAt(p); return terrainHeight(c.x, c.y); }

  /// Statically free (inside the grid, not an obstacle, above ground).
  bool staticFree(const Cell& c) const { return !grid_.occupied(c); }
  /// True when some moving obstacle overlaps the cell at time t.
  bool movingOccupied(const Cell& c, double t_s) const;
  /// Statically free and not overlapped by a moving obstacle at time t.
  bool freeAt(const Cell& c, double t_s) const { return staticFree(c) && !movingOccupied(c, t_s); }
  /// Free at discrete step k (t = k · timeStep()).
  bool freeAtStep(const Cell& c, int step) const { return freeAt(c, step * time_step_s_); }

  /// Exact distance from p to the nearest statically occupied cell (as a box), capped at
  /// `max_distance_m`. Cells outside the grid are not obstacles here; leaving the map is checked apart.
  double staticClearance(const Vec3& p, double max_distance_m) const;
  /// Distance from p to the nearest moving obstacle box at time t (infinity without movers).
  double movingClearance(const Vec3& p, double t_s) const;

  friend bool operator==(const World& a, const World& b) {
    return a.grid_ == b.grid_ && a.terrain_m_ == b.terrain_m_ && a.movers_ == b.movers_ && a.origin_ == b.origin_ &&
           a.time_step_s_ == b.time_step_s_;
  }

 private:
  VoxelGrid grid_;
  std::vector<double> terrain_m_;
  std::vector<MovingObstacle> movers_;
  GeoOrigin origin_;
  double time_step_s_ = 1.0;
};

}  // namespace gmaponet::core
