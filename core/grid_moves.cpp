#include "core/grid_moves.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace gmaponet::core {

namespace {

std::vector<Move> buildMoves(Connectivity connectivity) {
  const bool planar = isPlanar(connectivity);
  const int max_axes = connectivity == Connectivity::Four || connectivity == Connectivity::Six ? 1
                       : connectivity == Connectivity::Eighteen || connectivity == Connectivity::Eight ? 2
                                                                                                         : 3;
  std::vector<Move> moves;
  for (int dz = planar ? 0 : -1; dz <= (planar ? 0 : 1); ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int axes = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (axes == 0 || axes > max_axes) continue;
        Move m;
        m.dx = dx;
        m.dy = dy;
        m.dz = dz;
        m.length_cells = std::sqrt(static_cast<double>(axes));
        // Every cell of the bounding box except the start (0,0,0) and the end (dx,dy,dz).
        for (int oz = std::min(0, dz); oz <= std::max(0, dz); ++oz) {
          for (int oy = std::min(0, dy); oy <= std::max(0, dy); ++oy) {
            for (int ox = std::min(0, dx); ox <= std::max(0, dx); ++ox) {
              const bool start = ox == 0 && oy == 0 && oz == 0;
              const bool end = ox == dx && oy == dy && oz == dz;
              if (!start && !end) m.box_offsets.push_back({ox, oy, oz});
              if (!start) m.required_mask |= 1u << neighbourhoodBit(ox, oy, oz);
            }
          }
        }
        moves.push_back(std::move(m));
      }
    }
  }
  return moves;
}

}  // namespace

const std::vector<Move>& movesFor(Connectivity connectivity) {
  static const std::vector<Move> four = buildMoves(Connectivity::Four);
  static const std::vector<Move> eight = buildMoves(Connectivity::Eight);
  static const std::vector<Move> six = buildMoves(Connectivity::Six);
  static const std::vector<Move> eighteen = buildMoves(Connectivity::Eighteen);
  static const std::vector<Move> twenty_six = buildMoves(Connectivity::TwentySix);
  switch (connectivity) {
    case Connectivity::Four: return four;
    case Connectivity::Eight: return eight;
    case Connectivity::Six: return six;
    case Connectivity::Eighteen: return eighteen;
    case Connectivity::TwentySix: return twenty_six;
  }
  return twenty_six;
}

std::uint32_t neighbourhoodFreeMask(const VoxelGrid& grid, const Cell& c) {
  std::uint32_t mask = 0;
  const int z0 = grid.is2D() ? 0 : -1;
  const int z1 = grid.is2D() ? 0 : 1;
  const bool interior = c.x >= 1 && c.y >= 1 && c.x + 1 < grid.nx() && c.y + 1 < grid.ny() &&
                        (grid.is2D() ? c.z == 0 : c.z >= 1 && c.z + 1 < grid.nz());
  if (interior) {
    const std::size_t center = grid.index(c);
    const auto sx = static_cast<std::ptrdiff_t>(1);
    const auto sy = static_cast<std::ptrdiff_t>(grid.nx());
    const auto sz = static_cast<std::ptrdiff_t>(grid.nx()) * grid.ny();
    for (int dz = z0; dz <= z1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto i = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(center) + dx * sx + dy * sy + dz * sz);
          if (!grid.occupiedIndex(i)) mask |= 1u << neighbourhoodBit(dx, dy, dz);
        }
    return mask;
  }
  for (int dz = z0; dz <= z1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!grid.occupied({c.x + dx, c.y + dy, c.z + dz})) mask |= 1u << neighbourhoodBit(dx, dy, dz);
      }
  return mask;
}

Connectivity parseConnectivity(const std::string& text) {
  if (text == "4") return Connectivity::Four;
  if (text == "8") return Connectivity::Eight;
  if (text == "6") return Connectivity::Six;
  if (text == "18") return Connectivity::Eighteen;
  if (text == "26") return Connectivity::TwentySix;
  throw std::invalid_argument("connectivity must be 4, 8 (2D) or 6, 18, 26 (3D), got '" + text + "'");
}

std::string toString(Connectivity connectivity) {
  switch (connectivity) {
    case Connectivity::Four: return "4";
    case Connectivity::Eight: return "8";
    case Connectivity::Six: return "6";
    case Connectivity::Eighteen: return "18";
    case Connectivity::TwentySix: return "26";
  }
  return "?";
}

bool isPlanar(Connectivity connectivity) {
  return connectivity == Connectivity::Four || connectivity == Connectivity::Eight;
}

Connectivity defaultConnectivity(const VoxelGrid& grid) {
  return grid.is2D() ? Connectivity::Eight : Connectivity::TwentySix;
}

double gridHeuristic(Connectivity connectivity, const Cell& a, const Cell& b) {
  int d[3] = {std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)};
  std::sort(d, d + 3, [](int l, int r) { return l > r; });  // d[0] >= d[1] >= d[2]
  constexpr double kSqrt2 = 1.4142135623730951;
  constexpr double kSqrt3 = 1.7320508075688772;
  switch (connectivity) {
    case Connectivity::Four:
    case Connectivity::Six: return d[0] + d[1] + d[2];
    case Connectivity::Eight:
    case Connectivity::TwentySix: return kSqrt3 * d[2] + kSqrt2 * (d[1] - d[2]) + (d[0] - d[1]);
    case Connectivity::Eighteen: {
      // Each 2-axis move (cost √2) covers two units of the L1 distance on two different axes.
      const int l1 = d[0] + d[1] + d[2];
      const int diagonals = std::min(l1 / 2, d[1] + d[2]);
      return kSqrt2 * diagonals + (l1 - 2 * diagonals);
    }
  }
  return 0.0;
}

}  // namespace gmaponet::core
