#pragma once
/// @file OctoMap binary trees (`.bt`, Hornung et al. 2013) to and from the planning grid.

#include <string>

#include "core/geometry.hpp"
#include "core/voxel_grid.hpp"

namespace gmaponet::core::io {

/// An OctoMap voxelised onto a planning grid.
struct OctomapGrid {
  VoxelGrid grid;                    ///< occupancy at the chosen resolution
  Vec3 min_corner_m = Vec3::Zero();  ///< position of the grid's (0,0,0) corner in the map frame, metres
  double source_resolution_m = 0.0;  ///< leaf size of the file, metres
  std::size_t source_nodes = 0;      ///< nodes in the file
};

/// Reads a `.bt` file and voxelises it: a planning cell is occupied when any occupied leaf overlaps it
/// (conservative), unknown space counts as free. The grid spans the tree's bounding box, with its
/// corner snapped down to a multiple of the resolution. `resolution_m` ≤ 0 keeps the file's resolution.
/// Throws InputError naming the file and the header line or data problem.
OctomapGrid readOctomap(const std::string& path, double resolution_m = 0.0);
/// The same on the bytes of a `.bt` already in memory; `source` names them in errors.
OctomapGrid parseOctomap(const std::string& bytes, const std::string& source, double resolution_m = 0.0);

/// Writes the grid as a `.bt` at the grid's resolution: occupied cells as occupied leaves, free cells
/// as free leaves (so that the extent survives), pruned. Atomic (temporary file + rename).
void writeOctomap(const VoxelGrid& grid, const Vec3& min_corner_m, const std::string& path);

}  // namespace gmaponet::core::io
