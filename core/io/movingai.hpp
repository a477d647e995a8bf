#pragma once
/// @file Moving AI Lab benchmark files: 2D `.map` / `.scen` and 3D `.3dmap` / `.3dscen`
/// (Sturtevant 2012; Brewer & Sturtevant 2018). Formats in data/README.md.

#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/voxel_grid.hpp"

namespace gmaponet::core::io {

/// One benchmark problem: a start, a goal and the published optimal length (in cells).
struct MovingAiProblem {
  int bucket = 0;             ///< 2D: the difficulty bucket; 3D: 0
  std::string map_name;       ///< file name of the map, without folders ("den312d.map")
  Cell start;
  Cell goal;
  double optimal_length = 0;  ///< optimal path length (8- or 26-connected, no corner cutting)
  int line = 0;               ///< line number in the scenario file
};

/// A 2D `.map` as a one-layer grid with 1 m cells. Throws InputError naming the file and line.
VoxelGrid readMovingAiMap(const std::string& path);
/// A `.3dmap` (list of blocked voxels) as a grid with 1 m cells.
VoxelGrid readMovingAi3dMap(const std::string& path);
/// Either of the two, chosen by the file extension.
VoxelGrid readMovingAiAnyMap(const std::string& path);

/// Problems of a `.scen` file.
std::vector<MovingAiProblem> readMovingAiScen(const std::string& path);
/// Problems of a `.3dscen` file.
std::vector<MovingAiProblem> readMovingAi3dScen(const std::string& path);
/// Either of the two, chosen by the file extension.
std::vector<MovingAiProblem> readMovingAiAnyScen(const std::string& path);

/// Writes a grid in `.map` form (one layer) or `.3dmap` form; used by tests and by `export`.
std::string formatMovingAiMap(const VoxelGrid& grid);
std::string formatMovingAi3dMap(const VoxelGrid& grid);

}  // namespace gmaponet::core::io
