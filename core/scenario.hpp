#pragma once
/// @file A planning problem: the world, start and goal, the vehicle and its load.

#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/uav.hpp"
#include "core/world.hpp"

namespace gmaponet::core {

/// One planning problem as the CLI and the experiments see it.
struct Scenario {
  std::string name;
  World world;
  Cell start;
  Cell goal;
  UavParams uav;
  double load_kg = 0.0;  ///< payload carried from start to goal, kg

  friend bool operator==(const Scenario& a, const Scenario& b);
};

/// Marks every cell whose centre lies outside the altitude band of eq 33 as occupied, so that grid
/// planners respect the band too. `terrain_m` as in World (empty = flat ground at 0).
void blockOutsideAltitudeBand(VoxelGrid& grid, const std::vector<double>& terrain_m, const UavParams& uav);

}  // namespace gmaponet::core
