#include "core/voxel_grid.hpp"

#include <algorithm>
#include <atomic>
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

std::uint64_t VoxelGrid::nextRevision() {
  static std::atomic<std::uint64_t> counter{1};  // 0 is never drawn: a cache that holds no grid can use it
  return counter.fetch_add(1, std::memory_order_relaxed);
}

VoxelGrid::VoxelGrid(const VoxelGrid& other)
    : nx_(other.nx_), ny_(other.ny_), nz_(other.nz_), cell_size_m_(other.cell_size_m_), occupancy_(other.occupancy_) {}

VoxelGrid::VoxelGrid(VoxelGrid&& other) noexcept
    : nx_(other.nx_),
      ny_(other.ny_),
      nz_(other.nz_),
      cell_size_m_(other.cell_size_m_),
      occupancy_(std::move(other.occupancy_)),
      revision_(other.revision_) {
  other.occupancy_.clear();
  other.revision_ = nextRevision();
}

VoxelGrid& VoxelGrid::operator=(const VoxelGrid& other) {
  if (this == &other) return *this;
  nx_ = other.nx_;
  ny_ = other.ny_;
  nz_ = other.nz_;
  cell_size_m_ = other.cell_size_m_;
  occupancy_ = other.occupancy_;
  revision_ = nextRevision();
  return *this;
}

VoxelGrid& VoxelGrid::operator=(VoxelGrid&& other) noexcept {
  if (this == &other) return *this;
  nx_ = other.nx_;
  ny_ = other.ny_;
  nz_ = other.nz_;
  cell_size_m_ = other.cell_size_m_;
  occupancy_ = std::move(other.occupancy_);
  revision_ = other.revision_;
  other.occupancy_.clear();
  other.revision_ = nextRevision();
  return *this;
}

Cell VoxelGrid::cellOf(std::size_t index) const {
  const auto sx = static_cast<std::size_t>(nx_);
  const auto sxy = sx * static_cast<std::size_t>(ny_);
  return {static_cast<int>(index % sx), static_cast<int>((index % sxy) / sx), static_cast<int>(index / sxy)};
}

void VoxelGrid::setOccupied(const Cell& c, bool occupied) {
  if (!inBounds(c)) throw std::out_of_range("cell outside the grid");
  occupancy_[index(c)] = occupied ? 1 : 0;
  revision_ = nextRevision();
}

std::size_t VoxelGrid::occupiedCount() const {
  return static_cast<std::size_t>(std::count(occupancy_.begin(), occupancy_.end(), std::uint8_t{1}));
}

Cell VoxelGrid::cellAt(const Vec3& p) const {
  return {static_cast<int>(std::floor(p.x() / cell_size_m_)), static_cast<int>(std::floor(p.y() / cell_size_m_)),
          static_cast<int>(std::floor(p.z() / cell_size_m_))};
}

}  // namespace gmaponet::core
