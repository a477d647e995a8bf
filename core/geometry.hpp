#pragma once
/// @file Basic geometric types shared by every folder.
///
/// Frames: the local planning frame is metric ENU (x east, y north, z up) with its origin at the
/// minimum corner of the planning grid. Grid cells are addressed by integer (x, y, z) indices; for
/// Moving AI 2D maps x is the column and y the row, as in the benchmark files.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <ostream>
#include <vector>

#include <Eigen/Core>

namespace gmaponet::core {

/// A point or vector in the local planning frame, metres.
using Vec3 = Eigen::Vector3d;

/// Integer index of a grid cell.
struct Cell {
  int x = 0;
  int y = 0;
  int z = 0;

  friend bool operator==(const Cell& a, const Cell& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
  friend bool operator!=(const Cell& a, const Cell& b) { return !(a == b); }
  friend bool operator<(const Cell& a, const Cell& b) {
    if (a.z != b.z) return a.z < b.z;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
  }
  friend std::ostream& operator<<(std::ostream& os, const Cell& c) {
    return os << '(' << c.x << ',' << c.y << ',' << c.z << ')';
  }
};

/// Hash for unordered containers of cells.
struct CellHash {
  std::size_t operator()(const Cell& c) const noexcept {
    auto h = static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x));
    h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint32_t>(c.y);
    h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint32_t>(c.z);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

/// Sum of the Euclidean lengths of consecutive segments, metres.
double polylineLength(const std::vector<Vec3>& points);

}  // namespace gmaponet::core
