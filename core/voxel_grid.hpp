#pragma once
/// @file Static occupancy on a regular grid (2D maps are grids with one layer).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/geometry.hpp"

namespace gmaponet::core {

/// Dense occupancy grid of nx × ny × nz cubic cells of side `cellSize()` metres.
/// Cell (x, y, z) spans [x, x+1) × [y, y+1) × [z, z+1) cell sizes in the local frame.
/// Cells outside the grid count as occupied (the Moving AI convention).
class VoxelGrid {
 public:
  VoxelGrid() = default;
  /// Throws std::invalid_argument when a dimension is not positive or the cell size is not > 0.
  VoxelGrid(int nx, int ny, int nz, double cell_size_m);
  /// A copy holds the same cells under a fresh revision(); a move keeps the revision, and the grid
  /// moved from gets a fresh one.
  VoxelGrid(const VoxelGrid& other);
  VoxelGrid(VoxelGrid&& other) noexcept;
  VoxelGrid& operator=(const VoxelGrid& other);
  VoxelGrid& operator=(VoxelGrid&& other) noexcept;
  ~VoxelGrid() = default;

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  /// Side of one cell, metres.
  double cellSize() const { return cell_size_m_; }
  std::size_t cellCount() const { return occupancy_.size(); }
  bool is2D() const { return nz_ == 1; }

  bool inBounds(const Cell& c) const {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < nx_ && c.y < ny_ && c.z < nz_;
  }
  std::size_t index(const Cell& c) const {
    return (static_cast<std::size_t>(c.z) * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(c.y)) *
               static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(c.x);
  }
  Cell cellOf(std::size_t index) const;

  /// True when the cell is blocked or outside the grid.
  bool occupied(const Cell& c) const { return !inBounds(c) || occupancy_[index(c)] != 0; }
  bool occupiedIndex(std::size_t i) const { return occupancy_[i] != 0; }
  /// The occupancy bytes in index() order (non-zero: blocked), cellCount() of them: for planners
  /// that keep a derived copy of the grid and must tell whether a grid is the one they hold.
  const std::uint8_t* occupancyData() const { return occupancy_.data(); }
  /// Changes revision().
  void setOccupied(const Cell& c, bool occupied = true);
  /// Names this grid's cells as they are now: a value from one process-wide counter, drawn afresh at
  /// every construction, copy and setOccupied(), so an unchanged revision means unchanged cells
  /// (equal grids may still have different revisions). Lets a planner that keeps a derived copy of
  /// the grid recognise it in constant time before it compares the bytes of occupancyData().
  std::uint64_t revision() const { return revision_; }
  std::size_t occupiedCount() const;

  /// Centre of a cell in the local frame, metres.
  Vec3 center(const Cell& c) const {
    return {(c.x + 0.5) * cell_size_m_, (c.y + 0.5) * cell_size_m_, (c.z + 0.5) * cell_size_m_};
  }
  /// Cell containing a point (may be out of bounds).
  Cell cellAt(const Vec3& p) const;
  /// Extent of the grid, metres.
  Vec3 extent() const { return {nx_ * cell_size_m_, ny_ * cell_size_m_, nz_ * cell_size_m_}; }

  friend bool operator==(const VoxelGrid& a, const VoxelGrid& b) {
    return a.nx_ == b.nx_ && a.ny_ == b.ny_ && a.nz_ == b.nz_ && a.cell_size_m_ == b.cell_size_m_ &&
           a.occupancy_ == b.occupancy_;
  }

 private:
  int nx_ = 0;
  int ny_ = 0;
  int nz_ = 0;
  double cell_size_m_ = 1.0;
  std::vector<std::uint8_t> occupancy_;
  std::uint64_t revision_ = nextRevision();  ///< see revision()

  static std::uint64_t nextRevision();
};

}  // namespace gmaponet::core
