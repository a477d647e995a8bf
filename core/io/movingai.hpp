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
  int bucket = 0;        ///< 2D: the difficulty bucket; 3D: 0
  std::string map_name;  ///< file name of the map, without folders ("den312d.map")
  Cell start;
  Cell goal;
  double optimal_length = 0;  ///< optimal path length (8- or 26-connected, no corner cutting)
  int line = 0;               ///< line number in the scenario file
  int map_width = 0;          ///< 2D: the map width the line declares; 3D: 0 (not declared)
  int map_height = 0;         ///< 2D: the map height the line declares; 3D: 0
};

/// A 2D `.map` as a one-layer grid with 1 m cells. Throws InputError naming the file and line; the
/// declared size is checked against the resource limits (core/resource_limits.hpp) and the grid is
/// only allocated once every row has been read.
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

/// The same readers on text already in memory; `source` names it in errors (the file readers call these).
VoxelGrid parseMovingAiMap(const std::string& text, const std::string& source);
VoxelGrid parseMovingAi3dMap(const std::string& text, const std::string& source);
std::vector<MovingAiProblem> parseMovingAiScen(const std::string& text, const std::string& source);
std::vector<MovingAiProblem> parseMovingAi3dScen(const std::string& text, const std::string& source);

/// Checks one problem of scenario file `scen_source` against the map it names: a 2D line's declared
/// width and height must be the map's, start and goal inside the map and free. Throws InputError
/// naming the scenario file and the line.
void checkProblemOnMap(const MovingAiProblem& problem, const VoxelGrid& map, const std::string& scen_source);

/// Writes a grid in `.map` form (one layer) or `.3dmap` form; used by tests and by `export`.
std::string formatMovingAiMap(const VoxelGrid& grid);
std::string formatMovingAi3dMap(const VoxelGrid& grid);

}  // namespace gmaponet::core::io
