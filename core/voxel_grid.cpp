#include "core/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gmaponet::core {

VoxelGrid::VoxelGrid(int nx, int ny, int nz, double cell_size_m)
    : nx_(nx), ny_(ny), nz_(nz), cell_size_m_(cell_size_m) {
  if (nx <= 0 || ny <= 0 || nz <= 0) {
    throw std::invalid_argument("grid size must be positive, got " + std::to_string(nx) + "x" +
                                std::to_string(ny) + "x" + std::to_string(nz));
  }
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m)) {
    throw std::invalid_argument("cell size must be > 0 m, got " + std::to_string(cell_size_m));
  }
  occupancy_.assign(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz), 0);
}

Cell VoxelGrid::cellOf(std::size_t index) const {
  const auto sx = static_cast<std::size_t>(nx_);
  const auto sxy = sx * static_cast<std::size_t>(ny_);
  return {static_cast<int>(index % sx), static_cast<int>((index % sxy) / sx), static_cast<int>(index / sxy)};
}

void VoxelGrid::setOccupied(const Cell& c, bool occupied) {
  if (!inBounds(c)) throw std::out_of_range("cell outside the grid");
  occupancy_[index(c)] = occupied ? 1 : 0;
}

std::size_t VoxelGrid::occupiedCount() const {
  return static_cast<std::size_t>(std::count(occupancy_.begin(), occupancy_.end(), std::uint8_t{1}));
}

Cell VoxelGrid::cellAt(const Vec3& p) const {
  return {static_cast<int>(std::floor(p.x() / cell_size_m_)), static_cast<int>(std::floor(p.y() / cell_size_m_)),
          static_cast<int>(std::floor(p.z() / cell_size_m_))};
}

}  // namespace gmaponet::core
