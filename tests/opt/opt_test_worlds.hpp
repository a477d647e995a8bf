#pragma once
// Small worlds with known answers for the smoother tests.

#include <vector>

#include "core/scenario.hpp"
#include "core/world.hpp"

namespace gmaponet::test {

/// A free 3D tube of `length` × 5 × 5 cells of `cell` metres; start and goal on its axis.
inline core::Scenario straightCorridor(int length = 30, double cell = 10.0) {
  core::Scenario s;
  s.name = "corridor";
  s.world = core::World(core::VoxelGrid(length, 5, 5, cell));
  s.start = {1, 2, 2};
  s.goal = {length - 2, 2, 2};
  return s;
}

/// 16 × 12 × 6 cells of 10 m with a building, sloped terrain and a patrolling drone that crosses an
/// L-shaped coarse path: every kind of term and row of the NLP is present.
inline core::Scenario mixedWorld(bool with_mover = true) {
  core::VoxelGrid grid(16, 12, 6, 10.0);
  for (int z = 0; z < 4; ++z)
    for (int y = 3; y <= 5; ++y)
      for (int x = 6; x <= 8; ++x) grid.setOccupied({x, y, z});
  std::vector<double> terrain(16 * 12);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 16; ++x) terrain[static_cast<std::size_t>(y * 16 + x)] = 0.2 * x;
  std::vector<core::MovingObstacle> movers;
  if (with_mover) {
    core::MovingObstacle m;
    m.waypoints_m = {{115.0, 10.0, 35.0}, {115.0, 110.0, 35.0}};
    m.speed_mps = 4.0;
    m.half_extent_m = core::Vec3::Constant(3.0);
    m.phase_s = 3.0;
    movers.push_back(m);
  }
  core::Scenario s;
  s.name = "mixed";
  s.world = core::World(std::move(grid), terrain, movers, core::GeoOrigin{}, 1.0);
  s.uav.min_clearance_m = 5.0;
  s.start = {1, 1, 3};
  s.goal = {14, 10, 3};
  s.load_kg = 2.0;
  return s;
}

/// The coarse L-shaped path of mixedWorld(): east along y = 1 (south of the building), then north.
inline std::vector<core::Vec3> mixedCoarsePath() {
  return {{15.0, 15.0, 35.0}, {145.0, 15.0, 35.0}, {145.0, 105.0, 35.0}};
}

}  // namespace gmaponet::test
