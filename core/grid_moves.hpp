#pragma once
/// @file Discrete moves on the grid and the rule that makes them legal.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/voxel_grid.hpp"

namespace gmaponet::core {

/// Neighbourhood of a grid move. 2D connectivities keep z fixed.
enum class Connectivity { Four, Eight, Six, Eighteen, TwentySix };

/// One move: the offset, its length in cells (1, √2 or √3) and the cells besides the target that
/// must be free. A move is legal only when every cell of the bounding box of its start and end is
/// free: in 2D this is the Moving AI "no corner cutting" rule, in 3D the rule of the 3D benchmarks.
struct Move {
  int dx = 0;
  int dy = 0;
  int dz = 0;
  double length_cells = 1.0;
  std::vector<std::array<int, 3>> box_offsets;  ///< bounding-box cells other than start and end
  std::uint32_t required_mask = 0;  ///< bits of neighbourhoodFreeMask() that must be set (box and end)
};

/// Bit of the 3×3×3 neighbourhood for the offset (dx, dy, dz) ∈ {−1, 0, 1}³.
constexpr int neighbourhoodBit(int dx, int dy, int dz) { return (dz + 1) * 9 + (dy + 1) * 3 + (dx + 1); }

/// One bit per cell of the 3×3×3 neighbourhood of `c` (only the z = c.z layer on 2D grids), set when
/// the cell is inside the grid and free. With Move::required_mask this tests every move of a cell
/// with one memory pass instead of one per move.
std::uint32_t neighbourhoodFreeMask(const VoxelGrid& grid, const Cell& c);

/// The moves of a connectivity, in a fixed order.
const std::vector<Move>& movesFor(Connectivity connectivity);
/// Parses "4", "8", "6", "18", "26"; throws std::invalid_argument otherwise.
Connectivity parseConnectivity(const std::string& text);
std::string toString(Connectivity connectivity);
/// True for Four and Eight.
bool isPlanar(Connectivity connectivity);
/// The usual connectivity for a grid: 8 in 2D, 26 in 3D.
Connectivity defaultConnectivity(const VoxelGrid& grid);

/// True when `move` from `from` ends inside the grid, on a free cell, and its bounding box is free.
/// `blocked(cell)` decides occupancy, so the same rule serves static and space–time checks.
template <typename Blocked>
bool moveLegal(const Cell& from, const Move& move, Blocked&& blocked) {
  const Cell to{from.x + move.dx, from.y + move.dy, from.z + move.dz};
  if (blocked(to)) return false;
  for (const auto& o : move.box_offsets) {
    if (blocked(Cell{from.x + o[0], from.y + o[1], from.z + o[2]})) return false;
  }
  return true;
}

/// Admissible, consistent cost-to-go in cells for the connectivity (Manhattan, octile, 3D octile).
double gridHeuristic(Connectivity connectivity, const Cell& a, const Cell& b);

}  // namespace gmaponet::core
